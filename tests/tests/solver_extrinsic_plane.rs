//! Goal: with extrinsic insertion, one candidate plane pulled apart slowly
//! is inserted where the bulk traction reaches the strength, its nodes
//! split, and it dissipates G1c x area, measured from the energy account
//! (not only from the kernel's own counter), with the peak mean traction
//! at the strength.
//!
//! Geometry: plate 0.2 x 0.2 x 0.1 mm, structured tets h = 0.05 mm (a grid
//! plane of horizontal facets at z = 0.05 mm), candidate facets only on
//! that plane (`Region::Slab` on z = 0.05 +- 1e-6 mm: 32 facets, total area
//! 0.04 mm^2, 25 nodes), all with the uniform strength sigma_0 = 440 MPa
//! (no Weibull sampling), Table 1 law, nodal rule. The run starts on the
//! conforming mesh (no cohesive element). Once inserted, a facet softens
//! linearly from sigma_0 to zero at d_c = 2 G1c/sigma_0 = 1.82e-4 mm, of
//! slope 2.42e6 N/mm^3, below the bulk stiffness E/Lz = 3.35e6 N/mm^3:
//! no snap-back under displacement control.
//!
//! Boundary conditions: the solver's (bottom u_z = 0 with two pins, top
//! v_z = v0 = 100 mm/s): quasi-static, as in `solver_cohesive_plane.rs`.
//! Step: the run's rule (`run::Cracking`): 0.9 x the critical step of the
//! conforming model (power iteration) while no inserted facet can act,
//! 0.9 x `Extrinsic::bounded_critical_step` (every candidate with its
//! penalty) while one is active, `time.young_fraction` (0.25) of that
//! while one is young (opened less than s/K1), switched with
//! `Model::change_step` after the forces of the step that decides it.
//!
//! Expected: all 32 facets inserted; every plane node split once (the
//! model gains 25 nodes); at the end (every point failed, then 3000 steps
//! of ringing) external work - (tet + cohesive + kinetic energy) and the
//! kernel's dissipated energy both G1c Lx Ly = 0.04 N/mm x 0.04 mm^2 =
//! 1.6e-3 N mm: the extrinsic law dissipates exactly G(f) on a proportional
//! path whatever the step (docs/theory.md#extrinsic-law), and the shear
//! share of the opening is small here (the two halves contract alike:
//! the kernel's counter gives 1.002 G1c A). Without the young-facet
//! fraction (0.9 x the bounded step throughout) the account gave 0.847
//! G1c A: the unloading secant of a facet opened less than s/K1 is stiffer
//! than the penalty the bounded step resolves. Tolerance 1 % (`tests/reference/solver_extrinsic_plane.json`,
//! with the measured values), as for the intrinsic plane: a share of the
//! account lost or created at the insertion step (a kinetic or elastic
//! energy not carried over by the split, a traction jump or an impulse at
//! the step change) fails it. The peak of the mean traction (top
//! reaction / area) is sigma_0 within the bulk's dynamic oscillation
//! about the quasi-static stress (rho c v0 = 3.6 MPa, 0.8 % of sigma_0;
//! tolerance 1 %), and
//! no cohesive point is rejected by the kernel.
//!
//! The same with the shifted law (`one_shifted_plane_dissipates_g1c_area`,
//! docs/theory.md#shifted-insertion): every facet inserted under pure
//! tension at sigma_0 brings in sigma_0^2/(2 K1) per unit area, booked
//! beside the external work, and the same account (work plus that energy,
//! minus stored and kinetic) and kernel counter give G1c A to the same
//! tolerance; no step is young.

use hfdem::insertion::{Region, insert};
use hfdem::mesh::{BoxMethod, BoxSpec, box_mesh};
use hfdem::run::Cracking;
use hfdem::scene::Scene;
use hfdem::solver::cohesive::Rule;
use hfdem::solver::extrinsic::{Extrinsic, ExtrinsicSpec, InsertedLaw};
use hfdem::solver::solid::Elastic;
use hfdem_kernel::CohesiveLaw;

#[derive(serde::Deserialize)]
struct Reference {
    dissipated_over_g1c_area: f64,
    tolerance: f64,
    peak_over_sigma0: f64,
    peak_tolerance: f64,
}

fn reference() -> Reference {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/solver_extrinsic_plane.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// What a separation of the plane measured.
struct Separation {
    n: usize,
    area: f64,
    nodes: [usize; 2],
    /// External work + energy brought in by insertion - stored - kinetic (N mm).
    from_balance: f64,
    energy: hfdem::solver::Energy,
    report: hfdem::solver::extrinsic::InsertionReport,
    peak: f64,
    rejected: usize,
    all_inserted: bool,
}

/// Pulls the plane apart with `inserted_law` (see the module docs).
fn separate(inserted_law: InsertedLaw) -> Separation {
    let started = std::time::Instant::now();
    let (lx, ly, lz, h) = (0.2, 0.2, 0.1, 0.05);
    let mesh = box_mesh(&BoxSpec {
        lx,
        ly,
        lz,
        h,
        seed: 1,
        method: BoxMethod::Structured,
    })
    .unwrap();
    let region = Region::Slab {
        axis: 2,
        lo: 0.5 * lz - 1e-6,
        hi: 0.5 * lz + 1e-6,
    };
    let candidates = insert(&mesh, &region).unwrap();
    let n = candidates.cohesive.len();
    let area: f64 = candidates.cohesive.iter().map(|c| c.area).sum();
    assert_eq!(n, 32, "candidate facets on the mid-plane");
    assert!((area - lx * ly).abs() < 1e-12, "plane area {area}");
    assert!(candidates.cohesive.iter().all(|c| c.normal[2] > 1.0 - 1e-12));
    let scene = Scene::default();
    let law = CohesiveLaw::new(scene.cohesive.params(), scene.cohesive.softening()).unwrap();
    let sigma0 = scene.cohesive.normal_strength;
    let g1c = scene.cohesive.normal_toughness;
    let strength = vec![sigma0; n];
    let spec = ExtrinsicSpec {
        elastic: Elastic::ALUMINA,
        law,
        strength: &strength,
        integration: Rule::Nodal,
        region,
        inserted_law,
    };
    let (x, mut model) = Extrinsic::start(&mesh, &candidates, spec).unwrap();
    let nodes_at_start = model.x0.len();
    assert_eq!(model.cohesive.len(), 0, "the run starts conforming");
    assert_eq!(x.report().nodes_at_start, nodes_at_start);
    let (omega2, _) = model.omega2_power(5000, 1e-9);
    let dt_bulk = 0.9 * 2.0 / omega2.sqrt();
    let mut dt = dt_bulk;
    let v0 = 100.0;

    let mut work = 0.0;
    let mut reaction_prev = 0.0;
    let mut rejected = model.compute_forces(false).1;
    let mut peak = 0.0f64;
    let mut steps = 0u64;
    let mut first: Option<u64> = None;
    let mut last_insertion = 0u64;
    let mut failed_at: Option<u64> = None;
    let mut extra = 0u64;
    // One explicit step as the run takes it: move, insert, forces, work;
    // at the first insertion the step is cut after its forces.
    let mut cracking = Cracking::new(x, 0.9, scene.time.young_fraction);
    let mut step = |model: &mut hfdem::solver::Model, dt: &mut f64, steps: &mut u64| {
        model.advance(*dt, v0);
        *steps += 1;
        let inserted_before = cracking.report().inserted;
        let next = cracking.step(model, *dt).unwrap();
        let (_, bad) = model.compute_forces(false);
        rejected += bad;
        let reaction = model.force_z(&model.top);
        // The work of this step's move, taken with its own step.
        work += 0.5 * (reaction + reaction_prev) * v0 * *dt;
        reaction_prev = reaction;
        peak = peak.max(reaction / area);
        if cracking.report().inserted > inserted_before {
            last_insertion = *steps;
            first.get_or_insert(*steps);
        }
        if let Some(next) = next {
            model.change_step(*dt, next);
            *dt = next;
        }
    };
    while steps < 200_000 {
        step(&mut model, &mut dt, &mut steps);
        let c = &model.cohesive;
        if c.len() == n && (0..n).all(|e| c.failed(e)) {
            failed_at = Some(steps);
            break;
        }
    }
    let failed_at = failed_at.unwrap_or_else(|| panic!("plane not separated after {steps} steps"));
    // Let the halves ring for a few thousand steps: nothing else may dissipate.
    while extra < 3000 {
        step(&mut model, &mut dt, &mut steps);
        extra += 1;
    }
    let report = cracking.report();
    let (mut energy, bad) = model.compute_forces(true);
    rejected += bad;
    energy.kinetic = model.kinetic(dt);
    let from_balance = energy.supplied(work) - (energy.tets + energy.cohesive + energy.kinetic);
    let g1c_area = g1c * area;
    let first = first.unwrap();
    println!(
        "{inserted_law:?}: {n} candidates, area {area:.4} mm^2; dt {dt_bulk:.3e} s (bulk), bounded critical {:.3e} s, {} bounded steps of which {} young; \
         {} inserted in {} step(s), steps {first}..={last_insertion}; all failed at step {failed_at}, \
         +{extra} steps; nodes {nodes_at_start} -> {}; W_ext {work:.6e}, tets {:.3e}, cohesive {:.3e}, \
         kinetic {:.3e}, brought in by insertion {:.3e}, dissipated (kernel) {:.6e} N mm; (W - stored - kinetic)/(G1c A) = {:.6}, \
         kernel dissipated/(G1c A) = {:.6}; peak mean traction {peak:.3} MPa = {:.5} sigma_0; \
         {rejected} rejected; {:.2} s",
        report.bounded_critical_step,
        report.bounded_steps,
        report.young_steps,
        report.inserted,
        report.events,
        model.x0.len(),
        energy.tets,
        energy.cohesive,
        energy.kinetic,
        energy.inserted,
        energy.dissipated,
        from_balance / g1c_area,
        energy.dissipated / g1c_area,
        peak / sigma0,
        started.elapsed().as_secs_f64()
    );
    assert_eq!(report.first_step, first);
    assert_eq!(model.cohesive.len(), n);
    Separation {
        n,
        area,
        nodes: [nodes_at_start, model.x0.len()],
        from_balance,
        energy,
        report,
        peak,
        rejected,
        all_inserted: cracking.extrinsic().inserted().iter().all(|i| *i),
    }
}

/// The checks both laws pass: every facet inserted, every plane node
/// split once, nothing rejected, the kernel's dissipation and the energy
/// account at `expected` G1c A, the peak at the strength.
fn check(s: &Separation, r: &Reference) {
    let scene = Scene::default();
    let (sigma0, g1c) = (scene.cohesive.normal_strength, scene.cohesive.normal_toughness);
    let (n, report, energy, peak) = (s.n, &s.report, &s.energy, s.peak);
    let g1c_area = g1c * s.area;
    let from_balance = s.from_balance;
    let (lx, ly, h): (f64, f64, f64) = (0.2, 0.2, 0.05);
    assert_eq!(report.candidates, n);
    assert_eq!(report.inserted, n, "every candidate inserted");
    assert!(s.all_inserted);
    let plane_nodes = ((lx / h).round() as usize + 1) * ((ly / h).round() as usize + 1);
    assert_eq!(s.nodes[1], s.nodes[0] + plane_nodes, "each plane node split once");
    assert_eq!(s.rejected, 0, "kernel-rejected points");
    assert!(
        (energy.dissipated / g1c_area - r.dissipated_over_g1c_area).abs() < r.tolerance,
        "kernel: dissipated {:e} vs G1c A {g1c_area:e}",
        energy.dissipated
    );
    assert!(
        (peak / sigma0 - r.peak_over_sigma0).abs() < r.peak_tolerance,
        "peak mean traction {peak} MPa"
    );
    // Last: the account of the whole model, the check that the insertion
    // step (split, first opening, step change) neither creates nor loses
    // energy.
    assert!(
        (from_balance / g1c_area - r.dissipated_over_g1c_area).abs() < r.tolerance,
        "energy balance: W (+ insertion's) - stored - kinetic = {from_balance:e} vs G1c A {g1c_area:e}"
    );
}

#[test]
fn one_extrinsic_plane_dissipates_g1c_area() {
    let s = separate(InsertedLaw::Rigid);
    check(&s, &reference());
    assert_eq!(s.energy.inserted, 0.0, "the rigid law brings no energy in");
}

/// The shifted law (docs/theory.md#shifted-insertion): the same account,
/// the energy its offsets bring in booked beside the work. Each facet is
/// inserted under pure tension at t_eff = sigma_0 with K1 = K2 and
/// tau_0 = sigma_0, so the offsets bring in exactly sigma_0^2/(2 K1) A =
/// 0.0526 G1c A (to round-off: 1e-9 relative); its stiffness never
/// exceeds the penalty, so no step is young.
#[test]
fn one_shifted_plane_dissipates_g1c_area() {
    let s = separate(InsertedLaw::Shifted);
    check(&s, &reference());
    let p = Scene::default().cohesive.params();
    let expected = p.normal_strength * p.normal_strength / (2.0 * p.normal_stiffness) * s.area;
    assert!(
        (s.energy.inserted / expected - 1.0).abs() < 1e-9,
        "brought in {:e} vs sigma_0^2/(2 K1) A {expected:e}",
        s.energy.inserted
    );
    assert_eq!(s.report.young_steps, 0, "no young step with the shifted law");
}
