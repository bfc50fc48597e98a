//! Energy tests of the extrinsic law: dissipation on proportional paths,
//! the work balance, the largest toughness and a change of mode mix.

use super::*;

#[test]
fn proportional_dissipation_works() {
    let law = law();
    let p = mixed_params();
    let mut worst: f64 = 0.0;
    // Pure mode I (f = 0), pure shear (f = 1), pure shear under
    // compression (f = 1) and mixed directions.
    let dirs: [[f64; 3]; 6] = [
        [1.0, 0.0, 0.0],
        [0.0, 0.6, 0.8],
        [-0.3, 0.0, 1.0],
        [1.0, 1.0, 0.0],
        [1.0, 0.2, -0.5],
        [0.2, 1.0, 1.0],
    ];
    for dir in dirs {
        let norm = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        let u = dir.map(|x| x / norm);
        let f = law.shear_share(&at(1.0, u));
        let g = g_of(f, p.normal_toughness, p.shear_toughness, p.exponent);
        assert!(rel(law.mixed_toughness(f), g) < 1e-14);
        if u[0] == 1.0 {
            assert_eq!((f, law.mixed_toughness(f)), (0.0, 0.04));
        } else if u[0] <= 0.0 {
            assert_eq!((f, law.mixed_toughness(f)), (1.0, 0.06));
        }
        // d_c is an effective opening: the path length that reaches it.
        let end = 1.25 * law.final_opening(S, f) / law.effective_opening(&at(1.0, u));
        for n in [1, 7, 1000] {
            let st = load(&law, u, end, n);
            assert_eq!(st.damage, 1.0);
            worst = worst.max(rel(st.dissipated, g));
            assert!(
                rel(st.dissipated, g) < 1e-12,
                "f = {f}, n = {n}: {}",
                st.dissipated
            );
        }
    }
    std::println!("largest relative dissipation error: {worst:e}");
}

/// Work of the traction along a piecewise linear path of opening lengths
/// `stops` in direction `u` (trapezoids of `n` steps per leg) against the
/// recoverable plus dissipated energy at every step.
fn energy_balance(law: &ExtrinsicLaw<f64>, u: [f64; 3], stops: &[f64], n: usize) -> f64 {
    let mut st = CohesiveState::default();
    // At insertion the facet carries its strength: the limit d -> 0+.
    let mut t_old = law.update(S, &st, &at(1e-300, u)).traction;
    let (mut d_old, mut work, mut worst): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for w in stops {
        let leg_start = d_old;
        for i in 1..=n {
            let d = leg_start + (w - leg_start) * i as f64 / n as f64;
            let up = law.update(S, &st, &at(d, u));
            let t = up.traction;
            let (a, b) = ((t_old.normal + t.normal) / 2.0, (t_old.shear1 + t.shear1) / 2.0);
            let c = (t_old.shear2 + t.shear2) / 2.0;
            work += (a * u[0] + b * u[1] + c * u[2]) * (d - d_old);
            st = up.state;
            let stored = law.recoverable_energy(S, &st, &at(d, u)) + st.dissipated;
            worst = worst.max((work - stored).abs() / st.dissipated.max(1e-300));
            (t_old, d_old) = (t, d);
        }
    }
    worst
}

#[test]
fn work_is_recoverable_plus_dissipated_works() {
    let law = law();
    let mut worst: f64 = 0.0;
    for dir in [
        [1.0, 0.0, 0.0],
        [0.6, 0.0, 0.8],
        [0.0, 1.0, 0.0],
        [-0.6, 0.8, 0.0],
    ] {
        let dc = law.final_opening(S, law.shear_share(&at(1.0, dir))) / law.effective_opening(&at(1.0, dir));
        let stops = [0.3 * dc, 0.05 * dc, 0.6 * dc, 0.0, 0.8 * dc, 1.2 * dc, 0.5 * dc];
        let e = energy_balance(&law, dir, &stops, 2000);
        worst = worst.max(e);
        assert!(e < 1e-6, "{dir:?}: {e}");
    }
    std::println!("largest relative energy balance error: {worst:e}");
}

#[test]
fn max_toughness_works() {
    for gamma in [1.0, 1.5, 2.0, 3.7] {
        let law = ExtrinsicLaw::new(LawParams {
            exponent: gamma,
            ..mixed_params()
        })
        .unwrap();
        let sampled = (0..=100_000)
            .map(|i| law.mixed_toughness(i as f64 / 1e5))
            .fold(0.0, f64::max);
        let m = law.max_toughness();
        assert!(
            sampled <= m * (1.0 + 1e-12) && rel(sampled, m) < 1e-6,
            "{gamma}: {sampled} {m}"
        );
    }
}

#[test]
fn mode_change_uses_largest_opening_works() {
    // Mixed loading (large G(f)), then mode I (G1c, the smallest) at half
    // the opening: D' = d_max/d_c(0) > D, grown at the rate G1c.
    let law = law();
    let u = [0.6, 0.0, 0.8];
    let st = load(&law, u, 1e-4, 10);
    let d_max = law.effective_opening(&at(1e-4, u));
    assert!(rel(st.max_opening, d_max) < 1e-15);
    assert!(
        rel(
            st.damage,
            d_max / law.final_opening(S, law.shear_share(&at(1.0, u)))
        ) < 1e-12
    );
    let up = law.update(S, &st, &at(0.5 * d_max, [1.0, 0.0, 0.0]));
    let expected = d_max / law.final_opening(S, 0.0);
    assert!(expected > st.damage);
    assert!(rel(up.state.damage, expected) < 1e-12);
    assert_eq!(up.state.max_opening, st.max_opening);
    let grown = 0.04 * (expected - st.damage);
    assert!(rel(up.state.dissipated - st.dissipated, grown) < 1e-9);
    // Secant at the new damage: s (1 - D') d / d_max.
    assert!(rel(up.traction.normal, S * (1.0 - expected) * 0.5) < 1e-12);
    // A closed, unsheared point grows nothing.
    let shut = law.update(S, &st, &at(-1e-6, [1.0, 0.0, 0.0]));
    assert_eq!(shut.state, st);
}
