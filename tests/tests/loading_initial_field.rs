//! High-rate loading (issue 17): the linear initial velocity field and
//! both ends driven.
//!
//! Started from rest, a face driven at v0 sends a stress wave of
//! amplitude rho c v0 into the specimen (384 MPa at v0 = 10 m/s on
//! alumina, most of the strength); started from the linear field of the
//! uniform strain rate v0 / Lz, every section strains at that rate and no
//! wave starts. The specimen is the paper's (Case 1 mesh, 681 tets), driven
//! by hand for half a dilatational transit of its height.

use hfdem::insertion::insert;
use hfdem::run::{Loading, build_model, drive, scene_mesh, time_step};
use hfdem::scene::{Ends, InitialVelocity, Scene};
use hfdem::solver::Model;
use hfdem::solver::constraints::{Component, component};
use hfdem::solver::solid::{TetGeometry, strain, stress};

const V0: f64 = 1e4;
const BINS: usize = 5;

/// Mean sigma_zz and eps_zz (volume-weighted) of the tets in each of
/// `BINS` slices of the height, by reference centroid.
fn slices(model: &Model) -> ([f64; BINS], [f64; BINS]) {
    let (lambda, mu) = model.elastic.lame();
    let lz = model.size[2];
    let (mut s, mut e, mut v) = ([0.0; BINS], [0.0; BINS], [0.0; BINS]);
    for (tet, g) in model.tets.iter().zip(&model.geo) {
        let u = tet.map(|n| model.u[n as usize]);
        let z = tet.iter().map(|n| model.x0[*n as usize][2]).sum::<f64>() / 4.0;
        let b = ((z / lz * BINS as f64) as usize).min(BINS - 1);
        let geo: &TetGeometry = g;
        let eps = strain(geo, &u);
        s[b] += g.volume * stress(lambda, mu, &eps)[2];
        e[b] += g.volume * eps[2];
        v[b] += g.volume;
    }
    (
        std::array::from_fn(|b| s[b] / v[b]),
        std::array::from_fn(|b| e[b] / v[b]),
    )
}

/// Largest departure of the nodes' u_z from the uniform strain of the
/// specimen's elongation, relative to the elongation.
fn nonlinearity(model: &Model) -> f64 {
    let (lz, d) = (model.size[2], model.elongation());
    (0..model.u.len())
        .map(|i| (model.u[i][2] - model.x0[i][2] / lz * d).abs() / d)
        .fold(0.0, f64::max)
}

/// The model of `scene` after `steps` steps from its start; with the
/// time reached.
fn driven(scene: &Scene, steps: usize) -> (Model, f64) {
    let cmesh = insert(&scene_mesh(scene).unwrap(), &scene.cohesive.region).unwrap();
    let mut model = build_model(scene, &cmesh).unwrap().model;
    let dt = time_step(scene, &model).dt;
    let l = &scene.loading;
    let loading = Loading::new(drive(scene, &model), model.size[2], l.ends, l.initial);
    match l.ends {
        Ends::Top => {}
        Ends::Both => model.drive_bottom(),
        Ends::Expansion => model.drive_expansion(),
    }
    loading.start(&mut model);
    model.compute_forces(false);
    let mut t = 0.0;
    for _ in 0..steps {
        model.advance(dt, loading.velocity(t + 0.5 * dt));
        t += dt;
        model.compute_forces(false);
    }
    (model, t)
}

fn scene(initial: InitialVelocity, ends: Ends) -> Scene {
    let mut s = Scene::default();
    s.loading.velocity = V0;
    s.loading.initial = initial;
    s.loading.ends = ends;
    s.threads = 1;
    s
}

/// Steps to half a transit of the height, on the default scene's step.
fn half_transit_steps() -> usize {
    let s = Scene::default();
    let cmesh = insert(&scene_mesh(&s).unwrap(), &s.cohesive.region).unwrap();
    let model = build_model(&s, &cmesh).unwrap().model;
    let transit = model.size[2] / s.elastic().wave_speed();
    (0.5 * transit / time_step(&s, &model).dt).ceil() as usize
}

#[test]
fn linear_start_strains_every_section_alike_and_sends_no_wave() {
    let steps = half_transit_steps();
    let (rest, t) = driven(&scene(InitialVelocity::Rest, Ends::Top), steps);
    let (linear, t2) = driven(&scene(InitialVelocity::Linear, Ends::Top), steps);
    assert_eq!(t, t2);
    let elastic = Scene::default().elastic();
    let wave = elastic.density * elastic.wave_speed() * V0;
    let rate_strain = V0 / rest.size[2] * t;
    let (s_rest, _) = slices(&rest);
    let (s_lin, e_lin) = slices(&linear);
    println!(
        "after {steps} steps ({t:.3e} s, half a transit): rest sigma_zz by slice {s_rest:.1?} MPa, linear {s_lin:.1?} MPa, \
         linear eps_zz {e_lin:.4?} against v0 t / Lz = {rate_strain:.4e}; rho c v0 = {wave:.1} MPa"
    );
    // From rest: the wave has crossed half the height, so the top slice
    // carries about rho c v0 and the bottom one nothing yet.
    assert!(s_rest[BINS - 1] > 0.5 * wave, "top slice {}", s_rest[BINS - 1]);
    assert!(s_rest[0].abs() < 0.05 * wave, "bottom slice {}", s_rest[0]);
    // From the linear field: every section strains at v0 / Lz, i.e. the
    // nodes' u_z stay linear in z (the cohesive elements' openings
    // included). The tolerance is the lateral inertia's: the field starts
    // in uniaxial strain and its sides relax towards uniaxial stress, a
    // transient the same in every slice, plus the mesh's tet-to-tet
    // scatter; 3 % is a tenth of what the wave from rest leaves.
    let (d_rest, d_lin) = (nonlinearity(&rest), nonlinearity(&linear));
    println!("largest |u_z - z elongation / Lz| / elongation: rest {d_rest:.3}, linear {d_lin:.2e}");
    let drive = rate_strain * linear.size[2];
    assert!((linear.elongation() - drive).abs() < 1e-9 * drive);
    assert!(d_lin < 0.03 && d_rest > 0.3, "linear {d_lin}, rest {d_rest}");
    // The tets take the elongation less the penalty springs' share (the
    // intrinsic compliance, 4 % on Case 1 at the table's penalty), alike
    // in every slice.
    let e_mean = e_lin.iter().sum::<f64>() / BINS as f64;
    assert!(
        e_mean < rate_strain && e_mean > 0.9 * rate_strain,
        "{e_mean} against {rate_strain}"
    );
    for (b, e) in e_lin.iter().enumerate() {
        assert!(
            (e / e_mean - 1.0).abs() < 0.03,
            "slice {b}: eps_zz {e} against the mean {e_mean}"
        );
    }
    let mean = s_lin.iter().sum::<f64>() / BINS as f64;
    for (b, s) in s_lin.iter().enumerate() {
        assert!(
            (s / mean - 1.0).abs() < 0.03,
            "slice {b}: sigma_zz {s} against the mean {mean}"
        );
    }
    // And the stress is that strain's, between uniaxial stress (E) and
    // uniaxial strain (lambda + 2 mu).
    let (lambda, mu) = elastic.lame();
    assert!(mean > 0.97 * elastic.youngs * e_mean && mean < 1.03 * (lambda + 2.0 * mu) * e_mean);
}

#[test]
fn both_ends_driven_is_the_same_deformation_seen_from_the_centre() {
    let steps = half_transit_steps();
    let (top, _) = driven(&scene(InitialVelocity::Linear, Ends::Top), steps);
    let (both, _) = driven(&scene(InitialVelocity::Linear, Ends::Both), steps);
    // Same elongation, and a rigid translation of -v0/2 between them.
    let rel = (both.elongation() - top.elongation()).abs() / top.elongation();
    assert!(
        rel < 1e-9,
        "elongation {} against {}",
        both.elongation(),
        top.elongation()
    );
    let (s_top, _) = slices(&top);
    let (s_both, _) = slices(&both);
    for b in 0..BINS {
        assert!(
            (s_both[b] - s_top[b]).abs() < 1e-6 * s_top[b].abs(),
            "slice {b}: {} vs {}",
            s_both[b],
            s_top[b]
        );
    }
    let bottom = both.bottom[0] as usize;
    assert!(both.v[bottom][2] < 0.0 && both.v[both.top[0] as usize][2] > 0.0);
    assert!((both.v[bottom][2] + 0.5 * V0).abs() < 1e-9 * V0);
}

#[test]
fn linear_start_with_a_ramp_is_refused() {
    let mut s = scene(InitialVelocity::Linear, Ends::Top);
    s.loading.ramp_time = 1e-7;
    let err = s.validate().unwrap_err().to_string();
    assert!(err.contains("loading.initial"), "{err}");
}

/// A 0.5 mm cube (box mesher, h = 0.1 mm) under uniform expansion from
/// the linear field: every face moves out along its normal at the
/// expansion's velocity, the box strains alike in x, y and z (a
/// hydrostatic stress), and the energy account closes through `run`.
#[test]
fn expansion_strains_a_cube_alike_in_every_direction() {
    let mut s = scene(InitialVelocity::Linear, Ends::Expansion);
    s.specimen.lx = 0.5;
    s.specimen.ly = 0.5;
    s.specimen.lz = 0.5;
    s.mesh.h = Some(0.1);
    let steps = 40;
    let (model, t) = driven(&s, steps);
    let v_top = 0.5 * V0;
    let e = model.expansion().expect("an expansion");
    // Driven components at v_top g t, free ones near it (the field is
    // the uniform one).
    let mut worst_free = 0.0f64;
    for i in 0..model.x0.len() {
        let g = e.scale(&model.x0[i]);
        for (d, g) in g.iter().enumerate() {
            let want = v_top * g * t;
            let off = (model.u[i][d] - want).abs() / (v_top * t);
            if component(model.bc()[i], d) == Component::Driven {
                assert!(
                    off < 1e-9,
                    "node {i} component {d}: {} against {want}",
                    model.u[i][d]
                );
            } else {
                worst_free = worst_free.max(off);
            }
        }
    }
    // The volume-weighted mean stress is hydrostatic.
    let (lambda, mu) = model.elastic.lame();
    let (mut sum, mut vol) = ([0.0; 3], 0.0);
    for (tet, g) in model.tets.iter().zip(&model.geo) {
        let u = tet.map(|n| model.u[n as usize]);
        let sig = stress(lambda, mu, &strain(g, &u));
        for d in 0..3 {
            sum[d] += g.volume * sig[d];
        }
        vol += g.volume;
    }
    let mean = sum.map(|x| x / vol);
    let rate_strain = v_top / e.half * t;
    println!(
        "cube after {steps} steps: mean stress {mean:.2?} MPa (3K eps = {:.2}), largest free-node departure {worst_free:.2e} of v_top t",
        (3.0 * lambda + 2.0 * mu) * rate_strain
    );
    let avg = (mean[0] + mean[1] + mean[2]) / 3.0;
    for m in mean {
        assert!((m / avg - 1.0).abs() < 0.03, "{mean:?}");
    }
    // The tets take the strain less the penalty springs' share, which on
    // a 0.1 mm mesh under hydrostatic strain is large: 3K / (K1 h) is
    // about 0.2, and 0.76 of 3K eps was measured (the springs' openings
    // also move the free nodes off the uniform field by about a tenth of
    // the faces' travel, printed above).
    let bulk = (3.0 * lambda + 2.0 * mu) * rate_strain;
    assert!(avg < bulk && avg > 0.6 * bulk, "{avg} against 3K eps = {bulk}");

    // Through `run`, to half the onset strain: the balance closes.
    s.loading.end_strain = 0.5 * s.onset_strain();
    let r = hfdem::run::run(&s, &mut hfdem::run::Quiet, false).unwrap();
    assert_eq!(r.summary.failed, 0);
    assert!(
        r.summary.max_balance_error < 0.01,
        "{}",
        r.summary.max_balance_error
    );
}
