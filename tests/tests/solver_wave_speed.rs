//! Goal: a pulse in a long bar arrives at the dilatational wave speed
//! c = sqrt((lambda + 2 mu)/rho) within 2 %.
//!
//! Geometry: bar 0.1 x 0.1 x 5 mm, structured tets of h = 0.025 mm, no
//! cohesive elements (`Region::None`), Table 1 alumina.
//!
//! Boundary conditions: bottom face u_z = 0; every node held laterally
//! (u_x = u_y = 0), so the bar is in uniaxial strain and the one-dimensional
//! wave speed is exactly the dilatational one; the top face is driven at
//! v_z = v0 for a pulse of duration T = Lz / (4 c) (width Lz / 4), then held.
//!
//! Expected: the pulse doubles on reflection at the fixed bottom, so the
//! bottom reaction rises to 2 rho c v0 Lx Ly; its leading edge (the first
//! time the bottom reaction reaches half of that, rho c v0 Lx Ly) arrives at
//! t = Lz / c. c = 1.011e7 mm/s (docs/theory.md#material-table-1-and-shear-defaults, from Table 1).
//! The same bar free laterally carries the long pulse at the bar speed
//! sqrt(E/rho) = 9.389e6 mm/s; that figure is printed, not asserted
//! (Pochhammer dispersion).

use hfdem::insertion::{Region, insert};
use hfdem::mesh::{BoxMethod, BoxSpec, box_mesh};
use hfdem::scene::Scene;
use hfdem::solver::cohesive::Rule;
use hfdem::solver::solid::Elastic;
use hfdem::solver::{Model, ModelSpec, bc};
use hfdem_kernel::CohesiveLaw;

struct Arrival {
    speed: f64,
    peak_ratio: f64,
    steps: usize,
    dt: f64,
}

fn arrival(lateral_fixed: bool) -> Arrival {
    let mesh = box_mesh(&BoxSpec {
        lx: 0.1,
        ly: 0.1,
        lz: 5.0,
        h: 0.025,
        seed: 1,
        method: BoxMethod::Structured,
    })
    .unwrap();
    let cmesh = insert(&mesh, &Region::None).unwrap();
    let scene = Scene::default();
    let spec = ModelSpec {
        elastic: Elastic::ALUMINA,
        law: CohesiveLaw::new(scene.cohesive.params(), scene.cohesive.softening()).unwrap(),
        strength: &[],
        integration: Rule::Nodal,
        scale: &[],
    };
    let mut model = Model::new(&cmesh, spec).unwrap();
    if lateral_fixed {
        model.update_bc(|flags| {
            for f in flags {
                *f |= bc::FIX_X | bc::FIX_Y;
            }
        });
    }
    let (omega2, _) = model.omega2_power(5000, 1e-9);
    let dt = 0.9 * 2.0 / omega2.sqrt();
    let [lx, ly, lz] = model.size;
    let e = Elastic::ALUMINA;
    let c = if lateral_fixed {
        e.wave_speed()
    } else {
        (e.youngs / e.density).sqrt()
    };
    let v0 = 1.0;
    let pulse = lz / (4.0 * c);
    let level = 2.0 * e.density * c * v0 * lx * ly;
    model.compute_forces(false);
    let (mut t, mut prev) = (0.0, 0.0);
    let mut arrived = None;
    let mut peak = 0.0f64;
    let mut steps = 0;
    // Run until 1.2 transits after the arrival.
    while t < 1.6 * lz / c {
        let v = if t + 0.5 * dt < pulse { v0 } else { 0.0 };
        model.advance(dt, v);
        t += dt;
        steps += 1;
        model.compute_forces(false);
        // The bottom pushes the bar back: internal force at the bottom nodes.
        let fb = -model.force_z(&model.bottom);
        peak = peak.max(fb);
        if arrived.is_none() && fb >= 0.5 * level {
            // Linear interpolation between the two steps.
            let s = (0.5 * level - prev) / (fb - prev);
            arrived = Some(t - dt + s * dt);
        }
        prev = fb;
    }
    let ta = arrived.expect("the pulse never reached the bottom");
    Arrival {
        speed: lz / ta,
        peak_ratio: peak / level,
        steps,
        dt,
    }
}

#[test]
fn pulse_arrives_at_dilatational_speed() {
    let c = Elastic::ALUMINA.wave_speed();
    let a = arrival(true);
    let err = a.speed / c - 1.0;
    println!(
        "uniaxial strain bar: measured {:.5e} mm/s, dilatational {c:.5e} mm/s, error {:+.3} %, \
         bottom peak {:.3} x 2 rho c v0 A, {} steps of {:.3e} s",
        a.speed,
        100.0 * err,
        a.peak_ratio,
        a.steps,
        a.dt
    );
    assert!(err.abs() < 0.02, "wave speed error {:.3} %", 100.0 * err);
    // The reflected pulse carries the 1-D amplitude (overshoot of the
    // discrete front aside).
    assert!(a.peak_ratio > 0.95 && a.peak_ratio < 1.3, "{}", a.peak_ratio);
}

#[test]
fn free_bar_pulse_speed_reported() {
    let e = Elastic::ALUMINA;
    let bar = (e.youngs / e.density).sqrt();
    let a = arrival(false);
    println!(
        "laterally free bar: measured {:.5e} mm/s, bar speed {bar:.5e} mm/s ({:+.3} %), \
         dilatational {:.5e} mm/s ({:+.3} %), bottom peak {:.3} x 2 rho c_bar v0 A",
        a.speed,
        100.0 * (a.speed / bar - 1.0),
        e.wave_speed(),
        100.0 * (a.speed / e.wave_speed() - 1.0),
        a.peak_ratio
    );
    // Between the bar and the dilatational speed, whatever the dispersion.
    assert!(
        a.speed > 0.97 * bar && a.speed < 1.02 * e.wave_speed(),
        "{}",
        a.speed
    );
}
