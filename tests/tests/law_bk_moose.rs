//! Goal: the Benzeggagh-Kenane criterion of the kernel
//! (`MixedMode::BenzeggaghKenane`) against an outside implementation,
//! MOOSE's `BiLinearMixedModeTraction` (idaholab/moose,
//! modules/solid_mechanics/test/tests/cohesive_zone_model/, input
//! `bilinear_mixed_energy.i`, golds `gold/bilinear_mixed_energy_*.csv`).
//!
//! Setup, as in that input: penalty 100 in both modes, GIc = 1, GIIc = 2,
//! normal and shear strengths 1, BK eta = 2 (MOOSE has no units: any
//! consistent set). One cohesive point opened proportionally at rate 3 to
//! t = 2: mixed (normal 3t, shear 3t), mode I (normal 3t), mode II (shear
//! 3t under a negligible closing -1e-8 t, which MOOSE uses to select its
//! pure-shear branch). MOOSE's golds: final separation 2.5, 2 and 4,
//! dissipated energy 1.25, 1 and 2 (to 5e-11, 2e-11 and 8e-11 relative,
//! its trapezoidal work integral on steps placed at onset and failure).
//! Expected: the kernel's final opening equals the golds to 1e-12; its
//! dissipated energy equals them to 1e-12 on MOOSE's coarse dt = 0.2 with
//! no steps placed at onset or failure (the kernel integrates the
//! softening envelope exactly), and the work of its tractions (trapezoidal,
//! 2 x 10^5 steps) equals them to 1e-6; damage reaches 1 between the steps
//! that bracket t = delta_f / (3 |direction|).

use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, MixedMode, Opening, Softening};

fn moose_law() -> CohesiveLaw<f64> {
    CohesiveLaw::new(
        LawParams {
            normal_stiffness: 100.0,
            shear_stiffness: 100.0,
            normal_strength: 1.0,
            shear_strength: 1.0,
            normal_toughness: 1.0,
            shear_toughness: 2.0,
            exponent: 2.0,
            mixed_mode: MixedMode::BenzeggaghKenane,
        },
        Softening::Linear,
    )
    .expect("MOOSE's parameters are a valid law")
}

/// The three variants: name, opening per unit time (normal, shear),
/// MOOSE's final separation and dissipated energy.
const CASES: [(&str, [f64; 2], f64, f64); 3] = [
    ("mixed", [3.0, 3.0], 2.5, 1.25),
    ("mode I", [3.0, 0.0], 2.0, 1.0),
    ("mode II", [-1e-8, 3.0], 4.0, 2.0),
];

fn opening(rate: [f64; 2], t: f64) -> Opening<f64> {
    Opening {
        normal: rate[0] * t,
        shear1: rate[1] * t,
        shear2: 0.0,
    }
}

/// Runs to t = 2 in `steps` equal steps: the final state, the work of the
/// tractions (trapezoidal) and the first step time at which D = 1.
fn run(law: &CohesiveLaw<f64>, rate: [f64; 2], steps: usize) -> (CohesiveState<f64>, f64, f64) {
    let mut state = CohesiveState::default();
    let (mut work, mut failed_at) = (0.0, f64::NAN);
    let mut prev = (
        opening(rate, 0.0),
        law.update(1.0, &state, &opening(rate, 0.0)).traction,
    );
    for i in 1..=steps {
        let t = 2.0 * i as f64 / steps as f64;
        let o = opening(rate, t);
        let up = law.update(1.0, &state, &o);
        work += 0.5 * (prev.1.normal + up.traction.normal) * (o.normal - prev.0.normal)
            + 0.5 * (prev.1.shear1 + up.traction.shear1) * (o.shear1 - prev.0.shear1);
        if up.state.damage == 1.0 && state.damage < 1.0 {
            failed_at = t;
        }
        state = up.state;
        prev = (o, up.traction);
    }
    (state, work, failed_at)
}

#[test]
fn final_separation_equals_moose_works() {
    let law = moose_law();
    for (name, rate, separation, _) in CASES {
        let got = law.final_opening(1.0, &opening(rate, 1.0));
        assert!(
            (got - separation).abs() <= 1e-12 * separation,
            "{name}: delta_f {got}, MOOSE {separation}"
        );
    }
}

#[test]
fn dissipated_energy_equals_moose_on_coarse_steps_works() {
    let law = moose_law();
    for (name, rate, separation, energy) in CASES {
        let (state, _, failed_at) = run(&law, rate, 10);
        assert_eq!(state.damage, 1.0, "{name}: fails by t = 2");
        assert!(
            (state.dissipated - energy).abs() <= 1e-12 * energy,
            "{name}: dissipated {} on dt = 0.2, MOOSE {energy}",
            state.dissipated
        );
        // Damage reaches 1 in the step holding t_f = delta_f / (3 |dir|).
        let t_f = separation / (rate[0].max(0.0).hypot(rate[1]));
        assert!(
            failed_at >= t_f && failed_at - 0.2 < t_f,
            "{name}: D = 1 at {failed_at}, t_f = {t_f}"
        );
    }
}

#[test]
fn traction_work_equals_moose_works() {
    let law = moose_law();
    for (name, rate, _, energy) in CASES {
        let (state, work, _) = run(&law, rate, 200_000);
        // Failed: nothing recoverable is left, the work is all dissipated
        // (the closing of mode II stores K1 (1e-8 t)^2 / 2 = 2e-14).
        assert!(
            (work - energy).abs() <= 1e-6 * energy,
            "{name}: work {work}, MOOSE {energy}"
        );
        assert!(
            (work - state.dissipated).abs() <= 1e-6 * energy,
            "{name}: work {work}, dissipated {}",
            state.dissipated
        );
    }
}

#[test]
fn bk_with_equal_toughnesses_is_the_linear_power_law_works() {
    // Gc = G1c whatever the mix: the power law with gamma = 1 has the same
    // final opening 2 G1c / (dm0 (n^2 K1 + m^2 K2)) when G1c = Gsc.
    let p = LawParams {
        shear_stiffness: 2.0e7,
        shear_strength: 300.0,
        exponent: 1.0,
        ..LawParams::PAPER
    };
    let power = CohesiveLaw::new(p, Softening::Linear).unwrap();
    let bk = CohesiveLaw::new(
        LawParams {
            exponent: 1.7,
            mixed_mode: MixedMode::BenzeggaghKenane,
            ..p
        },
        Softening::Linear,
    )
    .unwrap();
    for beta in [0.0, 0.1, 0.7, 1.0, 3.0, 50.0] {
        let dir = Opening {
            normal: 1.0,
            shear1: beta,
            shear2: 0.3 * beta,
        };
        let (a, b) = (power.final_opening(400.0, &dir), bk.final_opening(400.0, &dir));
        assert!((a - b).abs() <= 1e-13 * a, "beta {beta}: power law {a}, BK {b}");
    }
}
