//! Goal: the hard cases of issue 4. Each run must finish without NaN,
//! with the energy balance within 2 % and a clear report (printed; run
//! with `--nocapture`).
//!
//! Geometry and boundary conditions: the solver's (bottom u_z = 0 with
//! two pins, top v_z = v0), Table 1 material and law unless stated:
//! - sliver: `tests/fixtures/sliver_v41.msh` (gmsh box 0.5 x 0.5 x 1 mm,
//!   579 tets, three near-flat tets of 0.3 % of their original volume; made
//!   by `make_solver_fixtures.py`) against the same mesh unperturbed
//!   (`sliver_base_v41.msh`), v0 = 1e4 mm/s (ramp 1e-7 s). Expected: accepted (not
//!   degenerate) and the critical step follows the slivers down: with every
//!   facet cohesive each tet owns its nodes, so a sliver's node mass is
//!   rho V / 4 and its penalty springs K1 A / 3 keep their size: omega^2
//!   grows ~ 1 / V, the step shrinks ~ sqrt(0.003) = 0.055 x; asserted
//!   below 0.2 x the unperturbed one, dt <= critical;
//! - m0 = 2 on Case 1, with G1c = G_shear_c = 0.01 N/mm so that the
//!   snap-back limit sqrt(2 G1c K1) ~ 959 MPa is within reach of the
//!   sampled strengths (with Table 1's 0.04 N/mm it is 1918 MPa, exceeded
//!   with probability ~1e-7 per facet at m0 = 2), v0 = 300 mm/s. Expected:
//!   capped strengths > 0, equal to an independent count of the sampled
//!   strengths the law does not admit; the weakest facets below 0.1 sigma_0;
//! - K1 = K2 x 100 on Case 1, v0 = 3000 mm/s (ramp 2e-7 s). Expected: the critical step
//!   shrinks by at most 10 x (K_tet + 100 K_coh <= 100 (K_tet + K_coh), so
//!   omega^2 grows at most 100 x) and by at least 8 x (the penalty sets
//!   the step: K1 h / E = 10-34, docs/theory.md#eq-9-stable-time-step); run stable;
//! - v0 = 1e4 mm/s (10 m/s) on Case 1 to a strain of 1 % (no post-peak
//!   stop, cosine ramp over 1e-7 s): dynamic
//!   fragmentation, more than the 2 pieces of a single crack (6 measured
//!   on this coarse mesh); fragment volumes add up to the
//!   specimen volume Lx Ly Lz (1e-12);
//! - a single tet pair with one cohesive element (horizontal equilateral
//!   facet of area 0.433 mm^2 between two apexes, z from 0 to 1 mm),
//!   `tests/fixtures/two_tets_v22.msh`, v0 = 100 mm/s: the element fails,
//!   two fragments, peak force = facet strength x area within 2 %
//!   (quasi-static), dissipated = G1c x area within 1 %;
//! - no cohesive elements at all (`Region::None`), Case 1, v0 = 300 mm/s to
//!   a strain of 1e-3: no damage, one fragment, fitted modulus within 2 %
//!   of E (uniform uniaxial stress is exact for the tets).

use std::path::{Path, PathBuf};

use hfdem::fragments;
use hfdem::insertion::Region;
use hfdem::insertion::insert;
use hfdem::run::{Quiet, RunResult, build_model, drive, fracture, run, scene_mesh, time_step};
use hfdem::scene::Scene;
use hfdem::strength::assign_strengths;
use hfdem_kernel::{CohesiveLaw, Weibull};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures").join(name)
}

/// Runs `scene`, prints a report and checks what every hard case must hold.
fn run_checked(name: &str, scene: &Scene) -> RunResult {
    let t = std::time::Instant::now();
    let r = run(scene, &mut Quiet, false).unwrap_or_else(|e| panic!("{name}: {e}"));
    let s = &r.summary;
    println!(
        "{name}: {} tets, {} cohesive, dt {:.3e} s (critical {:.3e}, bound {:.3e}, Eq. 9 {:.3e}), {} steps, \
         stop {:?}, {:.2} s wall; strength {:.1} MPa, modulus {:?}; facet strengths [{:.3e}, {:.3e}] MPa, \
         limit {:.1} MPa, capped {}; damaged {}, failed {}, fragments {} (volume {:.6} of {:.6} mm^3); \
         max balance error {:.3e}; rejected points {}",
        s.tets,
        s.cohesive,
        s.time_step.dt,
        s.time_step.critical,
        s.time_step.critical_bound,
        s.time_step.paper_eq9,
        s.steps,
        s.stop,
        t.elapsed().as_secs_f64(),
        s.peak_stress,
        s.modulus,
        s.facet_strength_range[0],
        s.facet_strength_range[1],
        s.strength_limit,
        s.capped_strengths,
        s.damaged,
        s.failed,
        s.fragments,
        s.fragment_volume_total,
        s.volume,
        s.max_balance_error,
        s.rejected_points
    );
    let finite = r.rows.iter().all(|row| {
        row.stress.is_finite()
            && row.strain.is_finite()
            && row.bottom_stress.is_finite()
            && row
                .energy
                .is_none_or(|e| e.external.is_finite() && e.balance_error.is_finite())
    });
    assert!(finite, "{name}: non-finite output");
    assert!(
        s.max_balance_error < 0.02,
        "{name}: balance error {}",
        s.max_balance_error
    );
    assert!(
        s.time_step.dt <= s.time_step.critical,
        "{name}: dt above critical"
    );
    assert_eq!(s.rejected_points, 0, "{name}");
    assert!(
        (s.fragment_volume_total - s.volume).abs() < 1e-12 * s.volume,
        "{name}: volume"
    );
    r
}

fn critical_step(scene: &Scene) -> f64 {
    let cmesh = insert(&scene_mesh(scene).unwrap(), &scene.cohesive.region).unwrap();
    let model = build_model(scene, &cmesh).unwrap().model;
    time_step(scene, &model).critical
}

#[test]
fn sliver_tets_shrink_the_step() {
    let mut scene = Scene::default();
    scene.loading.velocity = 1e4;
    // Ramp: works around the start-impulse bug (see `start_impulse_is_not_the_strength`).
    scene.loading.ramp_time = 1e-7;
    scene.mesh.file = Some(fixture("sliver_base_v41.msh"));
    let base = critical_step(&scene);
    scene.mesh.file = Some(fixture("sliver_v41.msh"));
    let r = run_checked("sliver", &scene);
    let ratio = r.summary.time_step.critical / base;
    println!(
        "sliver: critical step {:.3e} s vs {base:.3e} s unperturbed: {ratio:.4} x",
        r.summary.time_step.critical
    );
    assert!(ratio < 0.2, "the step did not follow the slivers: {ratio}");
    assert!(r.summary.failed > 0);
    assert!(r.summary.peak_stress <= r.summary.facet_strength_range[1] + dynamic_stress(&scene));
}

#[test]
fn m0_2_caps_strong_facets() {
    let mut scene = Scene::default();
    scene.weibull.modulus = 2.0;
    scene.cohesive.normal_toughness = 0.01;
    scene.cohesive.shear_toughness = 0.01;
    scene.loading.velocity = 300.0;
    let r = run_checked("m0 = 2", &scene);
    let s = &r.summary;
    // Independent count of the strengths the law cannot take.
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let w = Weibull::new(scene.weibull.params()).unwrap();
    let law = CohesiveLaw::new(scene.cohesive.params(), scene.cohesive.softening()).unwrap();
    let sampled = assign_strengths(&cmesh, &w, scene.seed).unwrap();
    let over = sampled.iter().filter(|x| !law.admits(**x)).count();
    println!(
        "m0 = 2: {over} of {} sampled strengths outside the law's range (limit {:.1} MPa), {} capped",
        sampled.len(),
        law.strength_limit(),
        s.capped_strengths
    );
    assert!(over > 0, "the case does not exercise the cap");
    assert_eq!(s.capped_strengths, over);
    assert!(s.facet_strength_range[1] > s.strength_limit);
    assert!(s.facet_strength_range[0] < 0.1 * scene.weibull.scale);
    assert!(s.failed > 0);
}

#[test]
fn k1_times_100_shrinks_the_step_and_stays_stable() {
    let mut scene = Scene::default();
    scene.loading.velocity = 3000.0;
    scene.loading.ramp_time = 2e-7;
    let base = critical_step(&scene);
    scene.cohesive.normal_stiffness *= 100.0;
    scene.cohesive.shear_stiffness *= 100.0;
    let r = run_checked("K1 x 100", &scene);
    let shrink = base / r.summary.time_step.critical;
    println!(
        "K1 x 100: critical step {:.3e} s vs {base:.3e} s: {shrink:.3} x smaller",
        r.summary.time_step.critical
    );
    assert!(
        (8.0..=10.0 * (1.0 + 1e-3)).contains(&shrink),
        "step shrank {shrink} x"
    );
    assert!(r.summary.failed > 0);
    assert!(r.summary.peak_stress <= r.summary.facet_strength_range[1] + dynamic_stress(&scene));
}

#[test]
fn ten_metres_per_second_fragments() {
    let mut scene = Scene::default();
    scene.loading.velocity = 1e4;
    scene.loading.ramp_time = 1e-7;
    scene.loading.end_strain = 0.01;
    // Through `run`: the post-peak stop ends the run as soon as both faces
    // unload, before the fragments form.
    let r = run_checked("v0 = 10 m/s (run)", &scene);
    assert!(r.summary.fragments >= 2 && r.summary.failed > 0);
    // With the stop disabled, `run` goes on to 1 % strain.
    let mut on = scene.clone();
    on.loading.stop_fraction = 0.0;
    let r = run_checked("v0 = 10 m/s (run, no post-peak stop)", &on);
    assert!(r.summary.fragments > 2, "{} fragments", r.summary.fragments);
    assert!((r.summary.fragment_volume_total - r.summary.volume).abs() < 1e-9 * r.summary.volume);
    assert_eq!(r.fragments.len(), r.summary.fragments);
    let kinetic: f64 = r.fragments.iter().map(|f| f.kinetic).sum();
    assert!((kinetic - r.summary.energy.kinetic).abs() < 1e-12 * r.summary.energy.kinetic);
    // The same model driven to 1 % strain by hand.
    let cmesh = insert(&scene_mesh(&scene).unwrap(), &scene.cohesive.region).unwrap();
    let mut model = build_model(&scene, &cmesh).unwrap().model;
    let dt = time_step(&scene, &model).dt;
    let drive = drive(&scene, &model);
    let [lx, ly, lz] = model.size;
    let (mut t, mut work, mut reaction_prev, mut v_prev) = (0.0, 0.0, 0.0, 0.0);
    model.compute_forces(false);
    let mut steps = 0;
    while model.u[model.top[0] as usize][2] < scene.loading.end_strain * lz {
        let v = drive.velocity(t + 0.5 * dt);
        model.advance(dt, v);
        t += dt;
        steps += 1;
        model.compute_forces(false);
        let inertia: f64 = model.top.iter().map(|i| model.mass[*i as usize]).sum::<f64>() * (v - v_prev) / dt;
        v_prev = v;
        let reaction = model.force_z(&model.top) + inertia;
        work += 0.5 * (reaction + reaction_prev) * v * dt;
        reaction_prev = reaction;
    }
    let (mut energy, _) = model.compute_forces(true);
    energy.kinetic = model.kinetic(dt);
    let balance = (work - energy.total()) / work.max(energy.total());
    let c = &model.cohesive;
    let links = (0..c.len())
        .filter(|e| !c.failed(*e))
        .map(|e| cmesh.cohesive[c.source[e] as usize].tets);
    let (labels, count) = fragments::label(model.tets.len(), &model.tets, model.x0.len(), links);
    let volumes = fragments::volumes(&labels, count, model.geo.iter().map(|g| g.volume));
    let total: f64 = volumes.iter().sum();
    let failed = (0..c.len()).filter(|e| c.failed(*e)).count();
    println!(
        "v0 = 10 m/s to 1 % strain: {steps} steps, {failed} failed facets, {count} fragments (largest {:?} mm^3), \
         volume {total:.9} of {:.9} mm^3; W {work:.4e}, stored {:.4e}, kinetic {:.4e}, dissipated {:.4e} N mm, balance {balance:.3e}",
        &volumes[..volumes.len().min(4)],
        lx * ly * lz,
        energy.tets + energy.cohesive,
        energy.kinetic,
        energy.dissipated
    );
    assert!(balance.abs() < 0.02, "balance {balance}");
    // More pieces than the two of a single quasi-static crack.
    assert!(count > 2, "only {count} fragments");
    assert!((total - lx * ly * lz).abs() < 1e-12 * total);
    // The fragment table (`fragments.csv`) of the same state: its pieces
    // carry the specimen's mass, momentum and kinetic energy.
    let table = fracture(&model, &cmesh, lx * ly, dt).fragments;
    assert_eq!(table.len(), count);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(f64::MIN_POSITIVE);
    let mass: f64 = table.iter().map(|f| f.mass).sum();
    assert!(
        rel(mass, model.total_mass()) < 1e-12,
        "mass {mass} of {}",
        model.total_mass()
    );
    let kinetic: f64 = table.iter().map(|f| f.kinetic).sum();
    assert!(
        rel(kinetic, energy.kinetic) < 1e-12,
        "kinetic {kinetic} of {}",
        energy.kinetic
    );
    // Momentum along z (the drive's direction; x and y are near zero and
    // compared against the z scale).
    let node_p = |d: usize| -> f64 {
        (0..model.v.len())
            .map(|i| model.mass[i] * model.full_step_velocity(i, dt)[d])
            .sum()
    };
    let frag_p = |d: usize| -> f64 { table.iter().map(|f| f.mass * f.velocity[d]).sum() };
    let scale = node_p(2).abs();
    assert!(scale > 0.0);
    for d in 0..3 {
        assert!(
            (frag_p(d) - node_p(d)).abs() < 1e-12 * scale,
            "momentum {d}: {} vs {}",
            frag_p(d),
            node_p(d)
        );
    }
    // Every piece's centre of mass lies in the deformed specimen's box.
    for f in &table {
        assert!(
            f.tets > 0 && f.size > 0.0 && f.centroid[2] > -0.1 * lz && f.centroid[2] < 1.1 * lz,
            "{f:?}"
        );
    }
    let biggest = table.iter().map(|f| f.volume).fold(0.0, f64::max);
    assert_eq!(biggest, volumes[0]);
}

#[test]
fn single_tet_pair() {
    single_tet_pair_at(0.9);
}

/// The same tet pair at a third of the critical step: the balance error
/// is then a time-discretisation error of the energy account, not an
/// instability.
#[test]
fn single_tet_pair_small_step() {
    single_tet_pair_at(0.3);
}

fn single_tet_pair_at(safety: f64) {
    let mut scene = Scene::default();
    scene.time.safety = safety;
    scene.mesh.file = Some(fixture("two_tets_v22.msh"));
    scene.loading.velocity = 100.0;
    let r = run_checked("tet pair", &scene);
    let s = &r.summary;
    assert_eq!((s.tets, s.cohesive), (2, 1));
    assert_eq!((s.failed, s.fragments), (1, 2));
    // Quasi-static: the peak force is the facet strength times its area,
    // and the dissipated energy G1c times that area.
    let facet_area = 0.25 * 3f64.sqrt();
    let peak_force = s.peak_stress * s.size[0] * s.size[1];
    let expected = s.facet_strength_range[0] * facet_area;
    let g1c_area = scene.cohesive.normal_toughness * facet_area;
    println!(
        "tet pair: peak force {peak_force:.4} N vs strength x area {expected:.4} N; dissipated {:.5e} vs G1c A {g1c_area:.5e} N mm",
        s.energy.dissipated
    );
    assert!(
        (peak_force / expected - 1.0).abs() < 0.02,
        "{peak_force} vs {expected}"
    );
    assert!((s.energy.dissipated / g1c_area - 1.0).abs() < 0.01);
}

#[test]
fn no_cohesive_elements() {
    let mut scene = Scene::default();
    scene.cohesive.region = Region::None;
    scene.loading.velocity = 300.0;
    scene.loading.end_strain = 1e-3;
    let r = run_checked("no cohesive", &scene);
    let s = &r.summary;
    assert_eq!((s.cohesive, s.damaged, s.fragments), (0, 0, 1));
    let e = scene.material.youngs_modulus;
    let m = s.modulus.expect("no modulus fit");
    assert!((m / e - 1.0).abs() < 0.02, "modulus {m}");
}

/// rho c v0: the largest stress a velocity v0 sends into the bar (MPa).
fn dynamic_stress(scene: &Scene) -> f64 {
    let e = scene.elastic();
    e.density * e.wave_speed() * scene.loading.velocity
}

/// Bug: with no ramp the driven nodes jump from 0 to v0 in the first step
/// and `run` adds their "inertia" m_top v0 / dt to the top reaction. That
/// impulse (~ 1e4 MPa here) is recorded as the first row's stress, becomes
/// the tensile strength, and makes the post-peak stop end the run as soon
/// as one facet fails (stress < 5 % of the spurious peak). Physically the
/// peak is bounded by the strongest facet plus the wave stress rho c v0.
#[test]
fn start_impulse_is_not_the_strength() {
    let mut scene = Scene::default();
    scene.loading.velocity = 3000.0;
    scene.cohesive.normal_stiffness *= 100.0;
    scene.cohesive.shear_stiffness *= 100.0;
    let r = run_checked("K1 x 100, no ramp", &scene);
    let s = &r.summary;
    let bound = s.facet_strength_range[1] + dynamic_stress(&scene);
    println!(
        "first row stress {:.1} MPa, strength {:.1} MPa, bound {bound:.1} MPa",
        r.rows[0].stress, s.peak_stress
    );
    assert!(s.peak_stress <= bound, "strength {} above {bound}", s.peak_stress);
    assert!(s.fragments >= 2, "stopped with {} fragments", s.fragments);
}
