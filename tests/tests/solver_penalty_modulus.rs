//! Goal: the apparent modulus of the specimen with every facet cohesive
//! and no damage lies below E by the artificial compliance of the penalty,
//! and approaches E as K1 grows.
//!
//! Geometry: the paper's specimen 1.5 x 0.5 x 2.5 mm, Case 1 mesh (681
//! tets), Table 1 material; cohesive elements on every interior facet
//! (nodal rule) with K1 = K2 = 4.6e7 N/mm^3 x 1 and x 10, and none at all;
//! then Cases 1 and 2 (3478 tets) with the table's penalty and with the
//! size-scaled one, K1 = K2 = alpha E / h (docs/theory.md#size-scaled-penalty).
//!
//! Boundary conditions: the solver's (bottom u_z = 0 with the two pins,
//! top face u_z = d); static equilibrium found by conjugate gradients with
//! `Model::compute_forces` as the stiffness operator (the model is linear
//! at these tiny openings, 1e-8 strain: no facet comes near its onset).
//! E_app = (top reaction / Lx Ly) / (d / Lz).
//!
//! Expected (bounds, exact for the discrete model):
//! - no cohesive elements: E_app = E (the uniform uniaxial stress field is
//!   the exact solution; 1e-6);
//! - with the penalty, E_series <= E_app < E, where E_series is the
//!   series-spring (uniform stress, Reuss) estimate 1/E_series = 1/E +
//!   (1/V) sum_facets A (n_z^4/K1 + n_z^2 (1 - n_z^2)/K2): the uniform
//!   stress field, with each facet carrying the traction sigma n, is
//!   statically admissible in the discrete model (a nodal-rule point
//!   carries A/3 sigma n, the tet face's consistent load), so by the
//!   principle of minimum complementary energy the true compliance is at
//!   most that one;
//! - E_app(K x 10) > E_app(K x 1), and the penalty compliance 1/E_app - 1/E
//!   falls about tenfold (between 8 and 10.5 x: it is a 1/K term to
//!   first order);
//! - with the table's K the penalty compliance grows as the mesh is refined
//!   (facet area per volume ~ 1/h): from Case 1 to Case 2 it doubles
//!   (measured 1.97 x) and E_app falls by 4.2 %; with K = alpha E / h
//!   (alpha = 50) it would stay put if the two meshes had the same shape
//!   factor (facet area per volume times h); they do not quite (measured
//!   1.17 x), but E_app changes by 0.45 %. Asserted: the scaled ratio is
//!   at least four times closer to 1 than the table's, and E_app changes
//!   by less than 1 % with the scaled penalty and by more than 3 % with
//!   the table's; the series bound holds with each element's own K.

use hfdem::insertion::{Region, insert};
use hfdem::run::scene_mesh;
use hfdem::scaled_penalty::scaled_penalty;
use hfdem::scene::Scene;
use hfdem::solver::cohesive::Rule;
use hfdem::solver::{Model, ModelSpec, bc};
use hfdem_kernel::CohesiveLaw;

struct Measured {
    modulus: f64,
    series: f64,
    iterations: usize,
}

/// The cohesive penalty of a measurement.
#[derive(Debug, Clone, Copy)]
enum Penalty {
    /// The table's K1 and K2 times the factor.
    Table(f64),
    /// K1 = K2 = alpha E / h per element.
    Scaled(f64),
}

/// Static E_app by CG on the free dofs of Table 2 case `case`.
fn apparent_modulus(case: u8, region: Region, penalty: Penalty) -> Measured {
    let mut scene = Scene::default();
    scene.mesh.case = case;
    let mesh = scene_mesh(&scene).unwrap();
    let cmesh = insert(&mesh, &region).unwrap();
    let mut params = scene.cohesive.params();
    let factor = match penalty {
        Penalty::Table(f) => f,
        Penalty::Scaled(_) => 1.0,
    };
    params.normal_stiffness *= factor;
    params.shear_stiffness *= factor;
    let scale = match penalty {
        Penalty::Table(_) => Vec::new(),
        Penalty::Scaled(alpha) => {
            scaled_penalty(
                &cmesh,
                alpha,
                scene.material.youngs_modulus,
                params.normal_stiffness,
            )
            .unwrap()
            .scale
        }
    };
    let law = CohesiveLaw::new(params, scene.cohesive.softening()).unwrap();
    let strength = vec![scene.cohesive.normal_strength; cmesh.cohesive.len()];
    let e = scene.elastic();
    let mut model = Model::new(
        &cmesh,
        ModelSpec {
            elastic: e,
            law,
            strength: &strength,
            integration: Rule::Nodal,
            scale: &scale,
        },
    )
    .unwrap();
    let [lx, ly, lz] = model.size;
    let d = 1e-8 * lz;
    let n = model.x0.len();
    // Free dof mask: not fixed, not driven.
    let free: Vec<[bool; 3]> = model
        .bc()
        .iter()
        .map(|f| [0, 1, 2].map(|k| f & (1 << k) == 0 && !(k == 2 && f & bc::DRIVE_Z != 0)))
        .collect();
    let prescribed: Vec<[f64; 3]> = model
        .bc()
        .iter()
        .map(|f| [0.0, 0.0, if f & bc::DRIVE_Z != 0 { d } else { 0.0 }])
        .collect();
    let inv_m = model.inv_mass.clone();
    // K v, evaluated at a displacement scaled to at most 1e-9 mm (far below
    // the onset openings, so no point is ever damaged) and scaled back.
    let mut apply = |v: &[[f64; 3]]| -> Vec<[f64; 3]> {
        let vmax = v.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
        let s = if vmax > 0.0 { 1e-9 / vmax } else { 1.0 };
        for (u, x) in model.u.iter_mut().zip(v) {
            *u = x.map(|c| c * s);
        }
        model.compute_forces(false);
        model.force.iter().map(|f| f.map(|c| c / s)).collect()
    };
    let dot = |a: &[[f64; 3]], b: &[[f64; 3]]| -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| x[0] * y[0] + x[1] * y[1] + x[2] * y[2])
            .sum()
    };
    let mask = |v: &mut [[f64; 3]]| {
        for (x, f) in v.iter_mut().zip(&free) {
            for k in 0..3 {
                if !f[k] {
                    x[k] = 0.0;
                }
            }
        }
    };
    // K x = -K u_p on the free dofs; Jacobi-like preconditioner by the lumped mass.
    let mut x = vec![[0.0; 3]; n];
    let mut r: Vec<[f64; 3]> = apply(&prescribed).iter().map(|f| f.map(|v| -v)).collect();
    mask(&mut r);
    let precond =
        |r: &[[f64; 3]]| -> Vec<[f64; 3]> { r.iter().zip(&inv_m).map(|(v, m)| v.map(|c| c * m)).collect() };
    let mut z = precond(&r);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let r0 = dot(&r, &r).sqrt();
    let mut iterations = 0;
    while iterations < 20_000 {
        iterations += 1;
        let kp = {
            let mut v = apply(&p);
            mask(&mut v);
            v
        };
        let alpha = rz / dot(&p, &kp);
        for i in 0..n {
            for k in 0..3 {
                x[i][k] += alpha * p[i][k];
                r[i][k] -= alpha * kp[i][k];
            }
        }
        if dot(&r, &r).sqrt() < 1e-11 * r0 {
            break;
        }
        z = precond(&r);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for i in 0..n {
            for k in 0..3 {
                p[i][k] = z[i][k] + beta * p[i][k];
            }
        }
    }
    let u: Vec<[f64; 3]> = x
        .iter()
        .zip(&prescribed)
        .map(|(a, b)| [a[0] + b[0], a[1] + b[1], a[2] + b[2]])
        .collect();
    model.u.copy_from_slice(&u);
    let (_, rejected) = model.compute_forces(false);
    assert_eq!(rejected, 0);
    assert!((0..model.cohesive.len()).all(|c| !model.cohesive.damaged(c)));
    let stress = model.force_z(&model.top) / (lx * ly);
    let volume = lx * ly * lz;
    let compliance: f64 = cmesh
        .cohesive
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let nz2 = c.normal[2] * c.normal[2];
            let k = scale.get(i).copied().unwrap_or(1.0);
            c.area
                * (nz2 * nz2 / (k * params.normal_stiffness)
                    + nz2 * (1.0 - nz2) / (k * params.shear_stiffness))
        })
        .sum::<f64>()
        / volume;
    Measured {
        modulus: stress / (d / lz),
        series: 1.0 / (1.0 / e.youngs + compliance),
        iterations,
    }
}

#[test]
fn penalty_compliance_lowers_the_modulus_and_vanishes_with_k1() {
    let e = Scene::default().material.youngs_modulus;
    let none = apparent_modulus(1, Region::None, Penalty::Table(1.0));
    let k1 = apparent_modulus(1, Region::All, Penalty::Table(1.0));
    let k10 = apparent_modulus(1, Region::All, Penalty::Table(10.0));
    for (name, m) in [("no cohesive", &none), ("K1 x 1", &k1), ("K1 x 10", &k10)] {
        println!(
            "{name}: E_app = {:.1} MPa = {:.5} E, series estimate {:.1} MPa = {:.5} E, {} CG iterations",
            m.modulus,
            m.modulus / e,
            m.series,
            m.series / e,
            m.iterations
        );
    }
    let ratio = (1.0 / k1.modulus - 1.0 / e) / (1.0 / k10.modulus - 1.0 / e);
    println!("penalty compliance K1 x 1 / K1 x 10 = {ratio:.3}");
    assert!(
        (none.modulus / e - 1.0).abs() < 1e-6,
        "continuum modulus {}",
        none.modulus
    );
    for m in [&k1, &k10] {
        assert!(m.modulus < e, "{} not below E", m.modulus);
        assert!(
            m.modulus >= m.series * (1.0 - 1e-6),
            "{} below the series bound {}",
            m.modulus,
            m.series
        );
    }
    assert!(k10.modulus > k1.modulus);
    assert!(ratio > 8.0 && ratio < 10.5, "penalty compliance ratio {ratio}");
}

#[test]
fn scaled_penalty_keeps_the_compliance_as_the_mesh_is_refined() {
    let e = Scene::default().material.youngs_modulus;
    let compliance = |m: &Measured| 1.0 / m.modulus - 1.0 / e;
    let mut ratio = Vec::new();
    let mut change = Vec::new();
    for penalty in [Penalty::Table(1.0), Penalty::Scaled(50.0)] {
        let [c1, c2] = [1, 2].map(|case| apparent_modulus(case, Region::All, penalty));
        for (case, m) in [(1, &c1), (2, &c2)] {
            println!(
                "{penalty:?}, Case {case}: E_app = {:.1} MPa = {:.5} E, series estimate {:.5} E, {} CG iterations",
                m.modulus,
                m.modulus / e,
                m.series / e,
                m.iterations
            );
            assert!(m.modulus < e, "{} not below E", m.modulus);
            assert!(
                m.modulus >= m.series * (1.0 - 1e-6),
                "{penalty:?}, Case {case}: {} below the series bound {}",
                m.modulus,
                m.series
            );
        }
        let r = compliance(&c2) / compliance(&c1);
        let dm = c2.modulus / c1.modulus - 1.0;
        println!(
            "{penalty:?}: penalty compliance Case 2 / Case 1 = {r:.3}, E_app change {:+.2} %",
            100.0 * dm
        );
        ratio.push(r);
        change.push(dm.abs());
    }
    assert!(
        (ratio[1] - 1.0).abs() < (ratio[0] - 1.0).abs() / 4.0,
        "compliance ratios: table {}, scaled {}",
        ratio[0],
        ratio[1]
    );
    assert!(change[0] > 0.03, "table penalty: E_app change {}", change[0]);
    assert!(change[1] < 0.01, "scaled penalty: E_app change {}", change[1]);
}
