//! Goal: the flaw model of facet strengths (docs/theory.md#flaw-model)
//! puts its flaws in the specimen, not in the mesh, and gives the specimen
//! the Weibull strength law it was derived from.
//!
//! Setup: the paper's specimen 1.5 x 0.5 x 2.5 mm with the scene's
//! defaults (m = 11, sigma_0 = 440 MPa at V0 = 1.875 mm^3, sigma_i = 1.25
//! sigma_0 = 550 MPa, K_IC = sqrt(E G1c/(1 - nu^2)) from Table 1), full
//! cohesive insertion on the Table 2 Case 1 and Case 2 meshes.
//!
//! Expected and tolerances:
//! - `flaw_field_is_mesh_independent`: the same seed gives the same flaw
//!   list (exactly) on both meshes and through the run's set-up; every flaw
//!   touches at least one facet on each mesh; every facet a flaw cuts has a
//!   point within the sampling resolution (its longest edge / 64) of the
//!   flaw's disc, found by sampling the triangle on a 64 x 64 barycentric
//!   grid (independent of the library's exact test); a facet given to a
//!   flaw that cuts none has its centroid within the flaw radius plus two
//!   facet reaches of the centre; each facet's strength is the smallest
//!   failure stress of its flaws along its normal (exact), sigma_i
//!   otherwise.
//! - `specimen_strength_is_truncated_weibull`: Monte Carlo over 10 000
//!   seeds per box (no solver: the flaw process and the failure rule under
//!   uniform tension along z), for the specimen (V = 1.875 mm^3) and a
//!   0.5 mm cube (V = 0.125 mm^3, where the truncation at sigma_i holds
//!   about 46 % of the mass). The weakest-flaw strength's empirical CDF
//!   against `1 - exp(-(V/V0)(s/sigma_0)^m)` truncated at sigma_i: the
//!   Kolmogorov-Smirnov distance below 1.95/sqrt(n) = 0.0195 (the
//!   asymptotic 0.1 % critical value of the KS statistic; conservative for
//!   the atom at sigma_i); the mean within 4 standard errors of the
//!   truncated law's mean (integral of 1 - F, Simpson on 20 000
//!   intervals); the fraction at sigma_i within 4 binomial standard errors
//!   of `exp(-(V/V0)(sigma_i/sigma_0)^m)`.
//! - `bad_flaw_input_fails_naming_field`: impossible `[flaws]` values,
//!   unknown fields and a `[flaws]` section without `strength_model =
//!   "flaws"` are refused, naming the field (or the line); the default
//!   scene's TOML does not mention the flaw model (existing scenes write
//!   the same bytes; its TOML is checked in `cli/src/scene/toml_file.rs`)
//!   and its facet strengths are still Eq. (8)'s.

use std::path::Path;

use hfdem::flaws::{Contact, Flaw, FlawParams, facet_strengths, generate, specimen_strength};
use hfdem::insertion::{CohesiveMesh, Region, insert};
use hfdem::mesh::{box_mesh, paper_case};
use hfdem::scene::{Scene, StrengthModel};

fn flaw_scene(seed: u64) -> Scene {
    Scene {
        seed,
        strength_model: StrengthModel::Flaws,
        ..Scene::default()
    }
}

fn case_mesh(case: u8) -> CohesiveMesh {
    let m = box_mesh(&paper_case(case, 1).unwrap()).unwrap();
    insert(&m, &Region::All).unwrap()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn triangle(c: &CohesiveMesh, i: usize) -> [[f64; 3]; 3] {
    c.cohesive[i].nodes_a.map(|v| c.nodes[v as usize])
}

fn centroid(p: &[[f64; 3]; 3]) -> [f64; 3] {
    [0, 1, 2].map(|a| (p[0][a] + p[1][a] + p[2][a]) / 3.0)
}

fn reach(p: &[[f64; 3]; 3]) -> f64 {
    let g = centroid(p);
    p.iter().map(|q| norm(sub(*q, g))).fold(0.0, f64::max)
}

/// Whether some point of a 64 x 64 barycentric sampling of the triangle
/// lies within `tol` of the flaw's plane and within `radius + tol` of its
/// centre in that plane, with `tol` the triangle's longest edge / 64.
fn sampled_on_disc(p: &[[f64; 3]; 3], f: &Flaw) -> bool {
    const N: usize = 64;
    let edge = (0..3)
        .map(|i| norm(sub(p[(i + 1) % 3], p[i])))
        .fold(0.0, f64::max);
    let tol = edge / N as f64;
    for i in 0..=N {
        for j in 0..=N - i {
            let (u, v) = (i as f64 / N as f64, j as f64 / N as f64);
            let x = [0, 1, 2].map(|a| p[0][a] + u * (p[1][a] - p[0][a]) + v * (p[2][a] - p[0][a]));
            let r = sub(x, f.centre);
            let h = dot(r, f.normal);
            let in_plane = (dot(r, r) - h * h).max(0.0).sqrt();
            if h.abs() <= tol && in_plane <= f.radius + tol {
                return true;
            }
        }
    }
    false
}

#[test]
fn flaw_field_is_mesh_independent() {
    let scene = flaw_scene(7);
    let params = scene.flaw_params().validated().unwrap();
    let s = scene.specimen;
    let size = [s.lx, s.ly, s.lz];
    let meshes = [case_mesh(1), case_mesh(2)];
    let mut lists = Vec::new();
    for c in &meshes {
        // The mesh fills the specimen box the flaws are drawn in.
        for a in 0..3 {
            let lo = c.nodes.iter().map(|q| q[a]).fold(f64::INFINITY, f64::min);
            let hi = c.nodes.iter().map(|q| q[a]).fold(f64::NEG_INFINITY, f64::max);
            assert!(
                lo.abs() < 1e-12 && (hi - size[a]).abs() < 1e-12,
                "axis {a}: {lo} {hi}"
            );
        }
        let fs = facet_strengths(&params, size, scene.seed, c);
        assert_eq!(fs.flaws, generate(&params, size, scene.seed));
        // The run's set-up uses these strengths (none above the law's cap).
        let (_, run) = hfdem::run::facet_strengths(&scene, c, &[]).unwrap();
        assert_eq!(run.strength, fs.strength);
        assert_eq!(run.capped, 0);

        let reach_max = (0..c.cohesive.len())
            .map(|i| reach(&triangle(c, i)))
            .fold(0.0, f64::max);
        let mut want = vec![params.intrinsic_strength; c.cohesive.len()];
        let mut touched = vec![0usize; fs.flaws.len()];
        let mut cut = 0;
        for t in &fs.touches {
            let f = &fs.flaws[t.flaw as usize];
            let p = triangle(c, t.facet as usize);
            touched[t.flaw as usize] += 1;
            match t.contact {
                Contact::Cut => {
                    cut += 1;
                    assert!(
                        sampled_on_disc(&p, f),
                        "flaw {} facet {} is not on the disc",
                        t.flaw,
                        t.facet
                    );
                }
                Contact::Nearest => {
                    let d = norm(sub(centroid(&p), f.centre));
                    assert!(d <= f.radius + 2.0 * reach_max, "flaw {}: {d} mm away", t.flaw);
                    assert!(
                        fs.touches
                            .iter()
                            .all(|u| u.flaw != t.flaw || u.contact == Contact::Nearest),
                        "flaw {} both cuts and is given a nearest facet",
                        t.flaw
                    );
                }
            }
            let w = &mut want[t.facet as usize];
            *w = w.min(f.failure_stress(&params, c.cohesive[t.facet as usize].normal));
        }
        assert!(touched.iter().all(|&k| k > 0), "a flaw weakens no facet");
        assert_eq!(fs.strength, want);
        let weak = fs
            .strength
            .iter()
            .filter(|&&x| x < params.intrinsic_strength)
            .count();
        println!(
            "{} facets: {} flaws, {} contacts ({} cut), {} facets below sigma_i, weakest facet {:.1} MPa, \
             weakest flaw along z {:.1} MPa",
            c.cohesive.len(),
            fs.flaws.len(),
            fs.touches.len(),
            cut,
            weak,
            fs.strength.iter().cloned().fold(f64::INFINITY, f64::min),
            specimen_strength(&params, &fs.flaws, [0.0, 0.0, 1.0])
        );
        lists.push(fs.flaws);
    }
    assert_eq!(lists[0], lists[1]);
    assert!(!lists[0].is_empty());
    // Another seed is another specimen.
    assert_ne!(generate(&params, size, 8), lists[0]);
}

/// Mean of `min(W, sigma_i)`: the integral of `1 - F` over `[0, sigma_i]`
/// (Simpson, 20 000 intervals).
fn truncated_mean(p: &FlawParams, volume: f64) -> f64 {
    let n = 20_000;
    let h = p.intrinsic_strength / n as f64;
    let g = |s: f64| 1.0 - p.specimen_cdf(volume, s.min(p.intrinsic_strength * (1.0 - 1e-15)));
    let mut sum = g(0.0) + g(p.intrinsic_strength);
    for k in 1..n {
        sum += g(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[test]
fn specimen_strength_is_truncated_weibull() {
    let params = flaw_scene(1).flaw_params().validated().unwrap();
    let n = 10_000usize;
    let z = [0.0, 0.0, 1.0];
    for size in [[1.5, 0.5, 2.5], [0.5, 0.5, 0.5]] {
        let volume = size[0] * size[1] * size[2];
        let mut s: Vec<f64> = (0..n as u64)
            .map(|seed| specimen_strength(&params, &generate(&params, size, seed), z))
            .collect();
        s.sort_by(f64::total_cmp);
        // Kolmogorov-Smirnov distance: both sides of every step of the
        // empirical CDF (ties at sigma_i are one step).
        let mut ks = 0.0f64;
        let mut i = 0;
        while i < n {
            let mut j = i;
            while j + 1 < n && s[j + 1] == s[i] {
                j += 1;
            }
            let f = params.specimen_cdf(volume, s[i]);
            let below = if s[i] >= params.intrinsic_strength {
                params.specimen_cdf(volume, s[i] * (1.0 - 1e-15))
            } else {
                f
            };
            ks = ks.max((below - i as f64 / n as f64).abs());
            ks = ks.max((f - (j + 1) as f64 / n as f64).abs());
            i = j + 1;
        }
        let bound = 1.95 / (n as f64).sqrt();
        let mean = s.iter().sum::<f64>() / n as f64;
        let sd = (s.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        let se = sd / (n as f64).sqrt();
        let want = truncated_mean(&params, volume);
        let atom = s.iter().filter(|&&x| x >= params.intrinsic_strength).count() as f64 / n as f64;
        let p_atom = 1.0 - params.specimen_cdf(volume, params.intrinsic_strength * (1.0 - 1e-15));
        let se_atom = (p_atom * (1.0 - p_atom) / n as f64).sqrt().max(1.0 / n as f64);
        println!(
            "V = {volume} mm^3, n = {n}: KS {ks:.4} (bound {bound:.4}), mean {mean:.2} MPa against \
             {want:.2} (se {se:.2}), at sigma_i {atom:.4} against {p_atom:.4}"
        );
        assert!(ks < bound, "KS {ks} >= {bound}");
        assert!((mean - want).abs() < 4.0 * se, "mean {mean} vs {want} (se {se})");
        assert!((atom - p_atom).abs() < 4.0 * se_atom, "{atom} vs {p_atom}");
    }
}

#[test]
fn bad_flaw_input_fails_naming_field() {
    let path = Path::new("s.toml");
    let cases = [
        (
            "strength_model = \"flaws\"\n[flaws]\nref_volume = 0.0\n",
            "flaws.ref_volume",
        ),
        (
            "strength_model = \"flaws\"\n[flaws]\nref_volume = inf\n",
            "flaws.ref_volume",
        ),
        (
            "strength_model = \"flaws\"\n[flaws]\nintrinsic_ratio = -1.0\n",
            "flaws.intrinsic_ratio",
        ),
        (
            "strength_model = \"flaws\"\n[flaws]\nintrinsic_ratio = nan\n",
            "flaws.intrinsic_ratio",
        ),
        // 40^11 (2m+1) V/V0: about 1e19 flaws.
        (
            "strength_model = \"flaws\"\n[flaws]\nintrinsic_ratio = 40.0\n",
            "flaws.intrinsic_ratio",
        ),
        ("[flaws]\nintrinsic_ratio = 1.5\n", "flaws"),
        ("strength_model = \"flaws\"\n[flaws]\nradius = 1.0\n", "s.toml:3"),
        ("strength_model = \"flaw\"\n", "s.toml:1"),
    ];
    for (text, field) in cases {
        let msg = Scene::from_toml(text, path).unwrap_err().to_string();
        assert!(msg.contains(field), "{text}: {msg}");
    }
    let ok = Scene::from_toml(
        "strength_model = \"flaws\"\n[flaws]\nintrinsic_ratio = 1.5\nref_volume = 1.0\n",
        path,
    )
    .unwrap();
    assert_eq!(ok.strength_model, StrengthModel::Flaws);
    let json = serde_json::to_string(&ok).unwrap();
    assert_eq!(serde_json::from_str::<Scene>(&json).unwrap(), ok);
    // Existing scenes: nothing new written (summary.json holds the
    // scene), Eq. (8) strengths unchanged.
    let default = serde_json::to_string(&Scene::default()).unwrap();
    assert!(
        !default.contains("strength_model") && !default.contains("flaws"),
        "{default}"
    );
    let c = case_mesh(1);
    let w = hfdem_kernel::Weibull::new(Scene::default().weibull.params()).unwrap();
    let (_, eq8) = hfdem::run::facet_strengths(&Scene::default(), &c, &[]).unwrap();
    assert_eq!(
        eq8.strength,
        hfdem::strength::assign_strengths(&c, &w, 1).unwrap()
    );
}
