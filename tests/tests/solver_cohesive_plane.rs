//! Goal: one cohesive plane pulled apart slowly dissipates G1c x area
//! (within 1 %, measured from the energy account, not only from the
//! kernel's own counter), and every cohesive point follows the kernel's
//! law along the opening history the solver gave it.
//!
//! Geometry: plate 0.2 x 0.2 x 0.1 mm, structured tets h = 0.05 mm (a grid
//! plane of horizontal facets at z = 0.05 mm), cohesive elements only on
//! that plane (`Region::Slab` on z = 0.05 +- 1e-6 mm: 32 facets, total area
//! 0.04 mm^2), all with the uniform strength sigma_0 = 440 MPa (passed
//! through `ModelSpec`, no Weibull sampling), Table 1 law, nodal rule.
//! Lz = 0.1 mm keeps the softening stable under displacement control:
//! the bulk stiffness E/Lz = 3.35e6 N/mm^3 exceeds the softening slope
//! sigma_0/(delta_c - delta_0) = 2.56e6 N/mm^3, so no snap-back.
//!
//! Boundary conditions: the solver's (bottom u_z = 0 with two pins, top
//! v_z = v0 = 100 mm/s); failure takes ~3e-6 s, 300 wave transits of the
//! plate: quasi-static.
//!
//! Expected: at the end (every point failed) external work - (tet + cohesive
//! elastic + kinetic energy) = G1c Lx Ly = 0.04 N/mm x 0.04 mm^2 =
//! 1.6e-3 N mm within 1 % (docs/theory.md, section Eq. (2): linear softening dissipates exactly
//! G1c in mode I), and the kernel's dissipated energy is the same; at every
//! step each point's damage and dissipated energy equal those of an
//! independent replay of `CohesiveLaw::update` on its opening (1e-12), and
//! the cohesive node forces (model force minus the tets' forces) equal
//! the replayed tractions times the point weights (1e-9 relative); the mean
//! traction (top reaction / area) against the mean normal opening follows
//! the pure mode I law within 2 % of sigma_0 (reference values in
//! `tests/reference/solver_cohesive_plane.json`).

use hfdem::insertion::{Region, insert};
use hfdem::mesh::{BoxMethod, BoxSpec, box_mesh};
use hfdem::scene::Scene;
use hfdem::solver::cohesive::Rule;
use hfdem::solver::cohesive::{Frame, POINTS};
use hfdem::solver::solid::{self, Elastic};
use hfdem::solver::{Model, ModelSpec};
use hfdem_kernel::{CohesiveLaw, CohesiveState, Opening};

#[derive(serde::Deserialize)]
struct Reference {
    dissipated_over_g1c_area: f64,
    tolerance: f64,
    curve_tolerance_over_sigma0: f64,
    state_tolerance: f64,
    force_tolerance: f64,
}

fn reference() -> Reference {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/solver_cohesive_plane.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn one_plane_dissipates_g1c_area_and_follows_the_kernel() {
    let r = reference();
    let (lx, ly, lz) = (0.2, 0.2, 0.1);
    let mesh = box_mesh(&BoxSpec {
        lx,
        ly,
        lz,
        h: 0.05,
        seed: 1,
        method: BoxMethod::Structured,
    })
    .unwrap();
    let region = Region::Slab {
        axis: 2,
        lo: 0.5 * lz - 1e-6,
        hi: 0.5 * lz + 1e-6,
    };
    let cmesh = insert(&mesh, &region).unwrap();
    let area: f64 = cmesh.cohesive.iter().map(|c| c.area).sum();
    assert!((area - lx * ly).abs() < 1e-12, "plane area {area}");
    assert!(cmesh.cohesive.iter().all(|c| c.normal[2] > 1.0 - 1e-12));
    let scene = Scene::default();
    let law = CohesiveLaw::new(scene.cohesive.params(), scene.cohesive.softening()).unwrap();
    let sigma0 = scene.cohesive.normal_strength;
    let g1c = scene.cohesive.normal_toughness;
    let strength = vec![sigma0; cmesh.cohesive.len()];
    let spec = ModelSpec {
        elastic: Elastic::ALUMINA,
        law,
        strength: &strength,
        integration: Rule::Nodal,
        scale: &[],
    };
    let mut model = Model::new(&cmesh, spec).unwrap();
    let (omega2, _) = model.omega2_power(5000, 1e-9);
    let dt = 0.9 * 2.0 / omega2.sqrt();
    let v0 = 100.0;
    let (lambda, mu) = model.elastic.lame();
    let m = model.cohesive.len();
    let mut replay = vec![CohesiveState::<f64>::default(); POINTS * m];
    let delta0 = sigma0 / scene.cohesive.normal_stiffness;
    let deltac = 2.0 * g1c / sigma0;

    let mut work = 0.0;
    let mut reaction_prev = 0.0;
    model.compute_forces(true);
    let (mut worst_state, mut worst_force, mut worst_curve, mut peak) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut steps = 0u64;
    let mut all_failed = false;
    let mut closing_steps = 0u64;
    while steps < 2_000_000 {
        model.advance(dt, v0);
        steps += 1;
        model.compute_forces(false);
        let reaction = model.force_z(&model.top);
        work += 0.5 * (reaction + reaction_prev) * v0 * dt;
        reaction_prev = reaction;
        // Independent replay of every point, and its node forces.
        let mut coh_force = vec![[0.0f64; 3]; model.x0.len()];
        let c = &model.cohesive;
        let mut mean_opening = 0.0;
        for e in 0..m {
            let nodes = c.nodes[e];
            let ua = [0, 1, 2].map(|j| model.u[nodes[j] as usize]);
            let ub = [3, 4, 5].map(|j| model.u[nodes[j] as usize]);
            let mid = [0, 1, 2].map(|j| [0, 1, 2].map(|i| c.x0[e][j][i] + 0.5 * (ua[j][i] + ub[j][i])));
            let frame = Frame::of_triangle(&mid);
            for k in 0..POINTS {
                let jump = [0, 1, 2].map(|i| ub[k][i] - ua[k][i]);
                let o: Opening<f64> = frame.local(jump);
                let q = POINTS * e + k;
                let up = law.update(c.strength[q], &replay[q], &o);
                replay[q] = up.state;
                let s = c.state[q];
                worst_state = worst_state
                    .max((s.damage - up.state.damage).abs())
                    .max((s.dissipated - up.state.dissipated).abs() / g1c);
                let t = frame.global(&up.traction);
                for d in 0..3 {
                    coh_force[nodes[k] as usize][d] -= c.weight[e] * t[d];
                    coh_force[nodes[3 + k] as usize][d] += c.weight[e] * t[d];
                }
                mean_opening += c.weight[e] * o.normal;
            }
        }
        mean_opening /= area;
        for (tet, g) in model.tets.iter().zip(&model.geo) {
            let (f, _) = solid::internal_force(g, lambda, mu, &tet.map(|v| model.u[v as usize]));
            for (k, v) in tet.iter().enumerate() {
                for d in 0..3 {
                    coh_force[*v as usize][d] += f[k][d];
                }
            }
        }
        let scale = sigma0 * area / m as f64;
        for (a, b) in coh_force.iter().zip(&model.force) {
            for d in 0..3 {
                worst_force = worst_force.max((a[d] - b[d]).abs() / scale);
            }
        }
        // Mean traction against the pure mode I law at the mean opening
        // (monotonic opening: the law's envelope).
        let traction = reaction / area;
        peak = peak.max(traction);
        let envelope = if mean_opening <= delta0 {
            sigma0 * mean_opening / delta0
        } else if mean_opening < deltac {
            sigma0 * (deltac - mean_opening) / (deltac - delta0)
        } else {
            0.0
        };
        if mean_opening > 0.0 {
            worst_curve = worst_curve.max((traction - envelope).abs() / sigma0);
        } else {
            closing_steps += 1;
        }
        if (0..m).all(|e| model.cohesive.failed(e)) {
            all_failed = true;
            break;
        }
    }
    assert!(all_failed, "plane not separated after {steps} steps");
    // Let the halves ring for a few more transits: nothing else may dissipate.
    for _ in 0..2000 {
        model.advance(dt, v0);
        model.compute_forces(false);
        let reaction = model.force_z(&model.top);
        work += 0.5 * (reaction + reaction_prev) * v0 * dt;
        reaction_prev = reaction;
    }
    let (mut energy, rejected) = model.compute_forces(true);
    energy.kinetic = model.kinetic(dt);
    let from_balance = work - (energy.tets + energy.cohesive + energy.kinetic);
    let g1c_area = g1c * area;
    println!(
        "{m} facets, area {area:.4} mm^2, dt {dt:.3e} s, {steps} steps to separation; \
         W_ext {work:.6e}, tets {:.3e}, cohesive {:.3e}, kinetic {:.3e}, dissipated (kernel) {:.6e} N mm; \
         (W - stored - kinetic)/(G1c A) = {:.5}, kernel dissipated/(G1c A) = {:.5}; \
         peak mean traction {peak:.2} MPa; worst state mismatch {worst_state:.2e}, \
         worst force mismatch {worst_force:.2e}, worst curve deviation {:.3} % of sigma_0 \
         ({closing_steps} steps with closed mean opening)",
        energy.tets,
        energy.cohesive,
        energy.kinetic,
        energy.dissipated,
        from_balance / g1c_area,
        energy.dissipated / g1c_area,
        100.0 * worst_curve
    );
    assert_eq!(rejected, 0);
    assert!(
        (from_balance / g1c_area - r.dissipated_over_g1c_area).abs() < r.tolerance,
        "energy balance: dissipated {from_balance:e} vs G1c A {g1c_area:e}"
    );
    assert!((energy.dissipated / g1c_area - r.dissipated_over_g1c_area).abs() < r.tolerance);
    assert!(
        worst_state < r.state_tolerance,
        "state differs from the kernel: {worst_state:e}"
    );
    assert!(
        worst_force < r.force_tolerance,
        "forces differ from the kernel: {worst_force:e}"
    );
    assert!(
        worst_curve < r.curve_tolerance_over_sigma0,
        "curve off the law: {worst_curve}"
    );
    assert!(
        (peak / sigma0 - 1.0).abs() < r.curve_tolerance_over_sigma0,
        "peak {peak}"
    );
}
