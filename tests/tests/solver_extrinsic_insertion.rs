//! Goal: extrinsic cohesive insertion (`hfdem::solver::extrinsic`,
//! docs/theory.md#extrinsic-law, section Insertion) inserts a candidate
//! facet in the step its traction reaches its strength and in no other,
//! follows the effective-traction ellipse in mixed mode, splits the nodes
//! without creating or losing mass or momentum, refuses the printed
//! Eq. (2) softening by name, and adds no compliance before the peak.
//!
//! Geometry:
//! - insertion timing: plate 0.2 x 0.2 x 0.1 mm, structured tets h = 0.05
//!   mm, candidates only on the mid-plane z = 0.05 mm (`Region::Slab`
//!   +- 1e-6 mm), uniform strength 440 MPa, Table 1 law, nodal rule;
//! - mixed mode: a unit normal n = (1, 2, 3)/sqrt(14) and its tangent, and
//!   a structured cube 0.2 mm (h = 0.05 mm, every interior facet a
//!   candidate) under a uniform strain, laws of beta = tau_0/sigma_0 = 0.5,
//!   1 and 1.5;
//! - scene checks: the default scene (paper specimen 1.5 x 0.5 x 2.5 mm,
//!   Case 1 mesh, Weibull strengths, seed 1).
//!
//! Boundary conditions: the solver's (bottom u_z = 0 with two pins, top
//! v_z = v0 prescribed): v0 = 100 mm/s for the plate and the scene runs,
//! v0 = 1000 mm/s for the block on top of its random velocities; the
//! mixed-mode model is not stepped, its displacements are set to the
//! affine field u = H x.
//!
//! Expected:
//! - at every step, the candidates `Extrinsic::step` inserts are exactly
//!   those an independent check (tet stresses from `solid::strain` and
//!   `solid::stress`, the mean-stress traction, `ExtrinsicLaw::inserts`)
//!   finds due, none of them was due the step before, and the traction at
//!   insertion is within 1 % of the strength, and at the first insertion
//!   the volume-mean sigma_zz and the nominal stress (top reaction / area)
//!   of the step before are within 2 % of it;
//! - `facet_traction` returns (t_n, |t_s|) of a stress built from them
//!   (1e-12 s), `inserts` is false at 0.999 and true at 1.001 of the
//!   ellipse t_n^2 + (t_s/beta)^2 = s^2 on 7 mode angles, compression
//!   never inserts, pure shear inserts at beta s (exactly for beta = 0.5);
//!   under the uniform strain, with a uniform strength between each two
//!   consecutive levels of the candidates' effective tractions,
//!   `Extrinsic::step` inserts exactly the candidates the ellipse predicts
//!   for their own normals, some of them below the strength in pure
//!   tension (shear counts);
//! - (node splitting: `solver_extrinsic_splitting.rs`);
//! - `Scene::validate` and `run` refuse extrinsic + printed_eq2 naming
//!   `cohesive.softening`; the intrinsic scene is accepted;
//! - on Case 1 at v0 = 100 mm/s the fitted modulus of the extrinsic run is
//!   within 1 % of the conforming run's (no cohesive element, run to the
//!   extrinsic run's strain at peak), and the intrinsic run's is more than
//!   1 % lower (its penalty compliance,
//!   docs/theory.md#intrinsic-compliance-of-pre-inserted-elements).
//!
//! The tolerances are in `tests/reference/solver_extrinsic_insertion.json`.

use hfdem::insertion::{CohesiveMesh, Region, insert};
use hfdem::mesh::{BoxMethod, BoxSpec, TetMesh, box_mesh};
use hfdem::run::{Quiet, run};
use hfdem::scene::{Insertion, MixedModeScene, Scene, SofteningScene};
use hfdem::solver::Model;
use hfdem::solver::cohesive::Rule;
use hfdem::solver::extrinsic::{Extrinsic, ExtrinsicSpec, facet_traction};
use hfdem::solver::solid::{self, Elastic};
use hfdem_kernel::{CohesiveLaw, ExtrinsicLaw, LawParams, MixedMode, Softening, Traction};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

#[derive(serde::Deserialize)]
struct Reference {
    /// Largest (traction at insertion)/strength - 1.
    insertion_overshoot: f64,
    /// Largest |stress at the first insertion / s - 1| (volume-mean sigma_zz, nominal).
    insertion_stress_tolerance: f64,
    /// |extrinsic modulus / conforming modulus - 1|.
    modulus_tolerance: f64,
    /// Smallest 1 - intrinsic modulus / conforming modulus.
    intrinsic_softer_by: f64,
}

fn reference() -> Reference {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/solver_extrinsic_insertion.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn structured(l: [f64; 3], h: f64) -> TetMesh {
    box_mesh(&BoxSpec {
        lx: l[0],
        ly: l[1],
        lz: l[2],
        h,
        seed: 1,
        method: BoxMethod::Structured,
    })
    .unwrap()
}

/// Table 1 with the shear strength `tau0` (MPa).
fn params(tau0: f64) -> LawParams<f64> {
    LawParams {
        shear_strength: tau0,
        ..LawParams::PAPER
    }
}

fn start(
    mesh: &TetMesh,
    cands: &CohesiveMesh,
    region: Region,
    p: LawParams<f64>,
    strength: &[f64],
) -> (Extrinsic, Model) {
    let spec = ExtrinsicSpec {
        elastic: Elastic::ALUMINA,
        law: CohesiveLaw::new(p, Softening::Linear).unwrap(),
        strength,
        integration: Rule::Nodal,
        region,
        inserted_law: hfdem::solver::extrinsic::InsertedLaw::Rigid,
    };
    Extrinsic::start(mesh, cands, spec).unwrap()
}

/// Every tet's stress (Voigt xx, yy, zz, yz, xz, xy; MPa) at the model's
/// displacements.
fn tet_stresses(model: &Model) -> Vec<[f64; 6]> {
    let (lambda, mu) = model.elastic.lame();
    model
        .tets
        .iter()
        .zip(&model.geo)
        .map(|(tet, g)| solid::stress(lambda, mu, &solid::strain(g, &tet.map(|v| model.u[v as usize]))))
        .collect()
}

/// sigma n for a Voigt stress.
fn times(s: &[f64; 6], n: [f64; 3]) -> [f64; 3] {
    [
        s[0] * n[0] + s[5] * n[1] + s[4] * n[2],
        s[5] * n[0] + s[1] * n[1] + s[3] * n[2],
        s[4] * n[0] + s[3] * n[1] + s[2] * n[2],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// (t_n, |t_s|) of the traction sigma n, written out here.
fn normal_and_shear(s: &[f64; 6], n: [f64; 3]) -> (f64, f64) {
    let t = times(s, n);
    let tn = dot(t, n);
    let ts = [0, 1, 2].map(|i| t[i] - tn * n[i]);
    (tn, dot(ts, ts).sqrt())
}

/// The ellipse's effective traction sqrt(<t_n>^2 + (t_s/beta)^2), written out here.
fn ellipse(tn: f64, ts: f64, beta: f64) -> f64 {
    (tn.max(0.0).powi(2) + (ts / beta).powi(2)).sqrt()
}

#[test]
fn facet_inserts_in_the_step_its_traction_reaches_its_strength() {
    let r = reference();
    let (lx, ly, lz) = (0.2, 0.2, 0.1);
    let mesh = structured([lx, ly, lz], 0.05);
    let region = Region::Slab {
        axis: 2,
        lo: 0.5 * lz - 1e-6,
        hi: 0.5 * lz + 1e-6,
    };
    let cands = insert(&mesh, &region).unwrap();
    let n = cands.cohesive.len();
    assert!(n > 0);
    assert!(cands.cohesive.iter().all(|c| c.normal[2] > 1.0 - 1e-12));
    let s = 440.0;
    let strength = vec![s; n];
    let (mut x, mut model) = start(&mesh, &cands, region, LawParams::PAPER, &strength);
    assert_eq!(model.cohesive.len(), 0, "the run starts conforming");
    assert_eq!(x.strengths(), strength.as_slice());
    let law = ExtrinsicLaw::new(LawParams::PAPER).unwrap();
    assert_eq!(x.law().params(), law.params());
    let (omega2, _) = model.omega2_power(5000, 1e-9);
    let dt = 0.9 * (2.0 / omega2.sqrt()).min(x.bounded_critical_step().unwrap());
    let v0 = 100.0;
    let e = Elastic::ALUMINA.youngs;
    let steps_to_strength = (s / e * lz / (v0 * dt)).ceil() as u64;
    let max_steps = 3 * steps_to_strength;

    let mut prev_teff = vec![0.0f64; n];
    let mut at_insertion = vec![None::<(u64, f64, f64)>; n];
    let mut worst_own = 0.0f64;
    // At the first insertion: the nominal stress (top reaction / area) of
    // the step before, and the volume-mean sigma_zz of the tets.
    let mut first_stress = None;
    let volume: f64 = model.geo.iter().map(|g| g.volume).sum();
    let mut nominal_prev = 0.0;
    model.compute_forces(false);
    let mut step = 0u64;
    while step < max_steps && x.inserted().iter().any(|i| !i) {
        step += 1;
        model.advance(dt, v0);
        let stress = tet_stresses(&model);
        let before = x.inserted().to_vec();
        let mut teff = vec![0.0; n];
        let mut due = vec![false; n];
        for (k, c) in cands.cohesive.iter().enumerate() {
            let [a, b] = c.tets.map(|t| &stress[t as usize]);
            let t = facet_traction(a, b, c.normal);
            teff[k] = law.effective_traction(&t);
            due[k] = !before[k] && law.inserts(strength[k], &t);
            // The traction written out here agrees with facet_traction.
            let mean: [f64; 6] = [0, 1, 2, 3, 4, 5].map(|i| 0.5 * (a[i] + b[i]));
            let (tn, ts) = normal_and_shear(&mean, c.normal);
            worst_own = worst_own.max((ellipse(tn, ts, law.beta()) - teff[k]).abs() / s);
        }
        let rebuilds_before = x.report().rebuilds;
        let done = x.step(&mut model).unwrap();
        let after = x.inserted();
        for k in 0..n {
            assert_eq!(
                after[k],
                before[k] || due[k],
                "step {step}, candidate {k}: inserted {} but due {} (effective traction {} MPa, strength {s})",
                after[k],
                due[k],
                teff[k]
            );
            if due[k] {
                assert!(
                    prev_teff[k] < strength[k],
                    "candidate {k} inserted at step {step} was already due the step before ({} MPa)",
                    prev_teff[k]
                );
                at_insertion[k] = Some((step, teff[k], prev_teff[k]));
                first_stress.get_or_insert_with(|| {
                    let szz = stress
                        .iter()
                        .zip(&model.geo)
                        .map(|(st, g)| st[2] * g.volume)
                        .sum::<f64>();
                    (nominal_prev, szz / volume)
                });
            }
        }
        assert_eq!(done.inserted, due.iter().filter(|d| **d).count());
        // Elements join at a rebuild (an insertion that splits a node);
        // until then a cracked facet's jump would be zero.
        let rebuilt = x.report().rebuilds > rebuilds_before;
        let cracked = after.iter().filter(|i| **i).count();
        if rebuilt {
            assert_eq!(model.cohesive.len(), cracked);
        } else {
            assert!(model.cohesive.len() <= cracked);
        }
        prev_teff = teff;
        model.compute_forces(false);
        nominal_prev = model.force_z(&model.top) / (lx * ly);
    }
    assert!(
        worst_own < 1e-12,
        "own traction differs from facet_traction by {worst_own} s"
    );
    let inserted: Vec<_> = at_insertion.iter().flatten().collect();
    assert!(!inserted.is_empty(), "no facet inserted in {step} steps");
    let first = inserted.iter().map(|i| i.0).min().unwrap();
    let last = inserted.iter().map(|i| i.0).max().unwrap();
    let overshoot = inserted.iter().map(|i| i.1 / s - 1.0).fold(0.0f64, f64::max);
    let below = inserted
        .iter()
        .map(|i| 1.0 - i.2 / s)
        .fold(f64::INFINITY, f64::min);
    let mean_teff = inserted.iter().map(|i| i.1).sum::<f64>() / inserted.len() as f64;
    let (nominal, mean_szz) = first_stress.unwrap();
    let report = x.report();
    println!(
        "plate: {n} candidates, dt {dt:.3e} s, ~{steps_to_strength} steps to s/E strain; inserted {} of {n} between steps {first} \
         and {last} ({} events, report first step {}); effective traction at insertion: mean {mean_teff:.3} MPa \
         (s = {s}), largest overshoot {overshoot:.3e} s, the step before at least {below:.3e} s below; \
         at the first insertion: volume-mean sigma_zz {mean_szz:.3} MPa, nominal stress of the step before \
         {nominal:.3} MPa; nodes {} -> {}",
        inserted.len(),
        report.events,
        report.first_step,
        report.nodes_at_start,
        model.x0.len()
    );
    assert_eq!(report.first_step, first);
    assert_eq!(report.inserted, inserted.len());
    assert!(
        overshoot >= 0.0 && overshoot < r.insertion_overshoot,
        "overshoot {overshoot}"
    );
    assert!(below > 0.0);
    for (what, v) in [("volume-mean sigma_zz", mean_szz), ("nominal stress", nominal)] {
        assert!(
            (v / s - 1.0).abs() < r.insertion_stress_tolerance,
            "{what} at the first insertion {v} MPa, strength {s} MPa"
        );
    }
    assert!(model.x0.len() > report.nodes_at_start, "no node split");
}

/// The Voigt stress t_n n n + t_s (n m + m n).
fn stress_of(tn: f64, ts: f64, n: [f64; 3], m: [f64; 3]) -> [f64; 6] {
    let s = |i: usize, j: usize| tn * n[i] * n[j] + ts * (n[i] * m[j] + m[i] * n[j]);
    [s(0, 0), s(1, 1), s(2, 2), s(1, 2), s(0, 2), s(0, 1)]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let l = dot(a, a).sqrt();
    a.map(|v| v / l)
}

#[test]
fn mixed_mode_insertion_follows_the_effective_traction_ellipse() {
    let n = unit([1.0, 2.0, 3.0]);
    let m = unit([2.0, -1.0, 0.0]);
    assert!(dot(n, m).abs() < 1e-15);
    let s = 300.0;
    let mut rng = ChaCha8Rng::seed_from_u64(0x4558_5452);
    let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    for tau0 in [220.0, 440.0, 660.0] {
        let law = ExtrinsicLaw::new(params(tau0)).unwrap();
        let beta = law.beta();
        assert!((beta - tau0 / 440.0).abs() < 1e-15);
        // Points of the ellipse, from pure tension to pure shear, both shear signs.
        for deg in [0.0f64, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0] {
            let phi = deg.to_radians();
            for sign in [1.0, -1.0] {
                let (tn, ts) = (s * phi.cos(), sign * beta * s * phi.sin());
                for (scale, expect) in [(0.999, false), (1.001, true)] {
                    let sigma = stress_of(scale * tn, scale * ts, n, m);
                    // Unequal tet stresses of the same mean.
                    let d = [0; 6].map(|_| 100.0 * (uniform() - 0.5));
                    let a: [f64; 6] = [0, 1, 2, 3, 4, 5].map(|k| sigma[k] + d[k]);
                    let b: [f64; 6] = [0, 1, 2, 3, 4, 5].map(|k| sigma[k] - d[k]);
                    for t in [facet_traction(&sigma, &sigma, n), facet_traction(&a, &b, n)] {
                        assert!(
                            (t.normal - scale * tn).abs() < 1e-12 * s,
                            "t_n {} for {}",
                            t.normal,
                            scale * tn
                        );
                        assert!(
                            (t.shear1 - (scale * ts).abs()).abs() < 1e-12 * s,
                            "|t_s| {}",
                            t.shear1
                        );
                        assert_eq!(t.shear2, 0.0);
                        assert!(
                            (law.effective_traction(&t) / s - scale).abs() < 1e-12,
                            "beta {beta}, {deg} deg: effective traction {} for {}",
                            law.effective_traction(&t),
                            scale * s
                        );
                        assert_eq!(
                            law.inserts(s, &t),
                            expect,
                            "beta {beta}, {deg} deg, {scale} of the ellipse"
                        );
                    }
                }
            }
        }
        let tr = |normal: f64, shear: f64| Traction {
            normal,
            shear1: shear,
            shear2: 0.0,
        };
        // Compression alone never inserts; compression does not change the shear limit.
        for k in [0.5, 1.0, 1.001, 10.0, 1e3, 1e9] {
            assert!(!law.inserts(s, &tr(-k * s, 0.0)), "compression {k} s inserted");
            assert!(!law.inserts(s, &tr(-k * s, 0.999 * beta * s)));
            assert!(law.inserts(s, &tr(-k * s, 1.001 * beta * s)));
        }
        // Pure shear at beta s.
        assert!(!law.inserts(s, &tr(0.0, 0.999 * beta * s)));
        assert!(law.inserts(s, &tr(0.0, 1.001 * beta * s)));
        if tau0 == 220.0 {
            // beta = 1/2: beta s and t_s/beta are exact.
            assert!(law.inserts(s, &tr(0.0, beta * s)));
            assert!(law.inserts(s, &tr(0.0, -beta * s)));
            assert!(!law.inserts(s, &tr(0.0, beta * s * (1.0 - f64::EPSILON))));
            assert!(law.inserts(s, &tr(s, 0.0)));
            assert!(!law.inserts(s, &tr(s * (1.0 - f64::EPSILON), 0.0)));
        }
        // Random tractions away from the ellipse: inserts iff on or outside it.
        for _ in 0..2000 {
            let (tn, ts) = (4.0 * s * (uniform() - 0.5), 2.0 * beta * s * (uniform() - 0.5));
            let e = ellipse(tn, ts, beta);
            if (e / s - 1.0).abs() > 1e-9 {
                assert_eq!(law.inserts(s, &tr(tn, ts)), e >= s, "({tn}, {ts}), beta {beta}");
            }
        }
    }

    // Model level: a uniform strain with shear; each candidate by its own normal.
    let tau0 = 220.0;
    let law = ExtrinsicLaw::new(params(tau0)).unwrap();
    let beta = law.beta();
    let l = 0.2;
    let mesh = structured([l; 3], 0.05);
    let cands = insert(&mesh, &Region::All).unwrap();
    let (lambda, mu) = Elastic::ALUMINA.lame();
    // u = H x: strain (H + H^T)/2, with a rotation part that must not count.
    let h = [
        [2.0e-4, 3.0e-4, 1.1e-3],
        [-2.0e-4, -1.0e-4, -1.5e-4],
        [1.0e-4, -1.5e-4, 6.0e-4],
    ];
    let e = [
        h[0][0],
        h[1][1],
        h[2][2],
        0.5 * (h[1][2] + h[2][1]),
        0.5 * (h[0][2] + h[2][0]),
        0.5 * (h[0][1] + h[1][0]),
    ];
    let tr = lambda * (e[0] + e[1] + e[2]);
    let sigma = [
        tr + 2.0 * mu * e[0],
        tr + 2.0 * mu * e[1],
        tr + 2.0 * mu * e[2],
        2.0 * mu * e[3],
        2.0 * mu * e[4],
        2.0 * mu * e[5],
    ];
    let predicted: Vec<(f64, f64, f64)> = cands
        .cohesive
        .iter()
        .map(|c| {
            let (tn, ts) = normal_and_shear(&sigma, c.normal);
            (tn, ts, ellipse(tn, ts, beta))
        })
        .collect();
    // Uniform strengths between each two distinct levels of the effective traction.
    let mut levels: Vec<f64> = predicted.iter().map(|p| p.2).collect();
    levels.sort_by(f64::total_cmp);
    levels.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * b.abs());
    assert!(levels.len() >= 3, "levels {levels:?}");
    let mut distinct_normals: Vec<[i64; 3]> = cands
        .cohesive
        .iter()
        .map(|c| c.normal.map(|v| (v * 1e6).round() as i64))
        .collect();
    distinct_normals.sort();
    distinct_normals.dedup();
    println!(
        "ellipse: {} candidates, {} normal directions, beta {beta}, levels of effective traction {:?} MPa",
        cands.cohesive.len(),
        distinct_normals.len(),
        levels
            .iter()
            .map(|l| (l * 100.0).round() / 100.0)
            .collect::<Vec<_>>()
    );
    let (mut by_shear, mut kept_with_tension) = (0, 0);
    for gap in levels.windows(2) {
        let level = 0.5 * (gap[0] + gap[1]);
        assert!(gap[1] - gap[0] > 1e-6 * level);
        let strength = vec![level; cands.cohesive.len()];
        let (mut x, mut model) = start(&mesh, &cands, Region::All, params(tau0), &strength);
        for (u, p) in model.u.iter_mut().zip(&model.x0) {
            *u = [0, 1, 2].map(|i| dot(h[i], *p));
        }
        let worst_sigma = tet_stresses(&model)
            .iter()
            .flat_map(|st| (0..6).map(move |k| (st[k] - sigma[k]).abs()))
            .fold(0.0f64, f64::max);
        assert!(
            worst_sigma < 1e-9 * level,
            "stress not uniform: {worst_sigma} MPa off"
        );
        let expect: Vec<bool> = predicted.iter().map(|p| p.2 >= level).collect();
        let done = x.step(&mut model).unwrap();
        assert_eq!(
            x.inserted(),
            expect.as_slice(),
            "strength {level}: inserted candidates differ from the ellipse"
        );
        let count = expect.iter().filter(|e| **e).count();
        assert!(count > 0 && count < expect.len());
        assert_eq!(done.inserted, count);
        assert_eq!(model.cohesive.len(), count);
        let ids: Vec<u32> = (0..expect.len() as u32).filter(|k| expect[*k as usize]).collect();
        assert_eq!(
            model.cohesive.source, ids,
            "one part: the elements in candidate order"
        );
        // Inserted below the strength in tension (for their shear), kept with positive tension.
        let shear_in = predicted
            .iter()
            .zip(&expect)
            .filter(|(p, e)| **e && p.0 < level)
            .count();
        let tension_out = predicted
            .iter()
            .zip(&expect)
            .filter(|(p, e)| !**e && p.0 > 0.0)
            .count();
        let share = |p: &(f64, f64, f64)| (100.0 * (p.1 / beta / p.2).powi(2)).round() as i64;
        let shares: std::collections::BTreeSet<i64> = predicted
            .iter()
            .zip(&expect)
            .filter(|(_, e)| **e)
            .map(|(p, _)| share(p))
            .collect();
        println!(
            "  strength {level:.3} MPa: inserted {count} ({shear_in} with t_n < s; shear shares {shares:?} %), \
             {tension_out} kept with t_n > 0"
        );
        by_shear += shear_in;
        kept_with_tension += tension_out;
        // Nothing more is due at the same displacements.
        assert_eq!(x.step(&mut model).unwrap().inserted, 0);
    }
    assert!(by_shear > 0, "no facet inserted for its shear");
    assert!(kept_with_tension > 0, "no facet in tension kept");
}

#[test]
fn extrinsic_refuses_printed_eq2_softening_naming_the_option() {
    let mut scene = Scene::default();
    scene.cohesive.softening = SofteningScene::PrintedEq2;
    assert!(scene.validate().is_ok(), "intrinsic + printed_eq2 refused");
    scene.cohesive.insertion = Insertion::Extrinsic;
    let e = scene.validate().unwrap_err().to_string();
    println!("validate: {e}");
    assert!(e.contains("cohesive.softening"), "{e}");
    let e = run(&scene, &mut Quiet, false).unwrap_err().to_string();
    assert!(e.contains("cohesive.softening"), "{e}");
    scene.cohesive.softening = SofteningScene::Linear;
    assert!(scene.validate().is_ok());
}

#[test]
fn extrinsic_refuses_benzeggagh_kenane_naming_the_field() {
    let text = "[cohesive]\nmixed_mode = \"benzeggagh_kenane\"\nexponent = 0.5\n";
    let mut scene = Scene::from_toml(text, std::path::Path::new("bk.toml")).unwrap();
    assert_eq!(scene.cohesive.mixed_mode, MixedModeScene::BenzeggaghKenane);
    assert!(scene.validate().is_ok(), "intrinsic + BK (eta 0.5) refused");
    let law = CohesiveLaw::new(scene.cohesive.params(), scene.cohesive.softening()).unwrap();
    assert_eq!(law.params().mixed_mode, MixedMode::BenzeggaghKenane);
    scene.cohesive.insertion = Insertion::Extrinsic;
    let e = scene.validate().unwrap_err().to_string();
    assert!(e.contains("cohesive.mixed_mode"), "{e}");
    // The power law refuses 0.5 (gamma >= 1), naming the field.
    let text = "[cohesive]\nexponent = 0.5\n";
    let e = Scene::from_toml(text, std::path::Path::new("p.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cohesive.exponent"), "{e}");
}

#[test]
fn extrinsic_modulus_equals_the_conforming_run_on_case_1() {
    let r = reference();
    let mut base = Scene::default();
    base.loading.velocity = 100.0;
    let mut extrinsic = base.clone();
    extrinsic.cohesive.insertion = Insertion::Extrinsic;
    let t = std::time::Instant::now();
    let xs = run(&extrinsic, &mut Quiet, false).unwrap().summary;
    let tx = t.elapsed().as_secs_f64();
    let mut conforming = base.clone();
    conforming.cohesive.region = Region::None;
    conforming.loading.end_strain = xs.strain_at_peak;
    let t = std::time::Instant::now();
    let cs = run(&conforming, &mut Quiet, false).unwrap().summary;
    let tc = t.elapsed().as_secs_f64();
    let t = std::time::Instant::now();
    let is = run(&base, &mut Quiet, false).unwrap().summary;
    let ti = t.elapsed().as_secs_f64();
    let insertion = xs.insertion.unwrap();
    let (mx, mc, mi) = (xs.modulus.unwrap(), cs.modulus.unwrap(), is.modulus.unwrap());
    println!(
        "Case 1, v0 = 100 mm/s: modulus extrinsic {mx:.1} MPa ({} steps, peak {:.1} MPa at strain {:.4e}, {} of {} facets \
         inserted, first at step {}, {tx:.2} s), conforming {mc:.1} MPa ({} steps to strain {:.4e}, {} cohesive, \
         {tc:.2} s), intrinsic {mi:.1} MPa ({} steps, peak {:.1} MPa, {ti:.2} s); extrinsic/conforming - 1 = {:.3e}, \
         1 - intrinsic/conforming = {:.3e}; facet strengths [{:.1}, {:.1}] MPa; stop: extrinsic {:?}, intrinsic {:?}; \
         fragments: extrinsic {}, intrinsic {}; step: extrinsic initial {:.3e} s, final {:.3e} s, intrinsic {:.3e} s",
        xs.steps,
        xs.peak_stress,
        xs.strain_at_peak,
        insertion.inserted,
        insertion.candidates,
        insertion.first_step,
        cs.steps,
        conforming.loading.end_strain,
        cs.cohesive,
        is.steps,
        is.peak_stress,
        mx / mc - 1.0,
        1.0 - mi / mc,
        xs.facet_strength_range[0],
        xs.facet_strength_range[1],
        xs.stop,
        is.stop,
        xs.fragments,
        is.fragments,
        xs.time_step.dt,
        xs.final_dt.unwrap_or(0.0),
        is.time_step.dt
    );
    assert_eq!(cs.cohesive, 0);
    assert!(insertion.candidates > 0 && insertion.inserted > 0);
    assert!(
        (mx / mc - 1.0).abs() < r.modulus_tolerance,
        "extrinsic {mx} vs conforming {mc}"
    );
    assert!(
        1.0 - mi / mc > r.intrinsic_softer_by,
        "intrinsic {mi} vs conforming {mc}"
    );
}
