//! Goal: mixed-mode onset (Eqs. 3-4) and final opening (Eq. 5) of the
//! cohesive law for any mode mix, including K1 != K2.
//!
//! Setup: one cohesive point loaded proportionally along a fixed direction
//! with mode mix beta = |delta_shear|/delta_1 in {0.1, 0.5, 1, 2, 10} and
//! K2/K1 in {1, 0.5}; tau_0 = 0.8 sigma_0 and G_shear_c = 1.5 G1c so that
//! the two modes differ.
//! Expected (docs/theory.md#cohesive-law-eqs-1-6, Camanho & Davila NASA/TM-2002-211737):
//! damage starts where (sigma/sigma_0)^2 + (tau/tau_0)^2 = 1 and the point
//! fails where (G1/G1c)^gamma + (Gs/Gsc)^gamma = 1, each to 1e-9, with G1
//! and Gs the Eq. (6) integrals of the kernel's own tractions; the kernel's
//! dissipated energy equals G1 + Gs. With gamma = 2, K1 = K2 and equal
//! toughnesses, beta = 1 dissipates sqrt(2) G1c.

use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, Opening, Softening, Traction};

const BETAS: [f64; 5] = [0.1, 0.5, 1.0, 2.0, 10.0];

fn law(k_ratio: f64, tau_ratio: f64, g_ratio: f64, gamma: f64) -> CohesiveLaw<f64> {
    let p = LawParams::PAPER;
    CohesiveLaw::new(
        LawParams {
            shear_stiffness: p.normal_stiffness * k_ratio,
            shear_strength: p.normal_strength * tau_ratio,
            shear_toughness: p.normal_toughness * g_ratio,
            exponent: gamma,
            ..p
        },
        Softening::Linear,
    )
    .unwrap()
}

/// Opening of effective size `e` with mode mix `beta`, the shear split
/// between the two shear directions.
fn opening(beta: f64, e: f64) -> Opening<f64> {
    let n = 1.0 / (1.0 + beta * beta).sqrt();
    let m = beta * n;
    Opening {
        normal: e * n,
        shear1: e * m * 0.6,
        shear2: e * m * 0.8,
    }
}

fn damage_at(law: &CohesiveLaw<f64>, beta: f64, e: f64) -> f64 {
    law.update(440.0, &CohesiveState::default(), &opening(beta, e))
        .state
        .damage
}

/// Bisection for the boundary of `pred` on [lo, hi] (pred(lo) false, pred(hi) true).
fn boundary(mut lo: f64, mut hi: f64, pred: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if pred(mid) { hi = mid } else { lo = mid }
    }
    0.5 * (lo + hi)
}

fn shear(t: &Traction<f64>) -> f64 {
    (t.shear1 * t.shear1 + t.shear2 * t.shear2).sqrt()
}

#[test]
fn onset_follows_quadratic_stress_criterion() {
    for k_ratio in [1.0, 0.5] {
        let law = law(k_ratio, 0.8, 1.5, 2.0);
        for beta in BETAS {
            let e0 = boundary(0.0, 1e-3, |e| damage_at(&law, beta, e) > 0.0);
            let t = law
                .update(440.0, &CohesiveState::default(), &opening(beta, e0))
                .traction;
            let f = (t.normal / 440.0).powi(2) + (shear(&t) / (0.8 * 440.0)).powi(2);
            assert!(
                (f - 1.0).abs() < 1e-9,
                "K2/K1 {k_ratio}, beta {beta}: criterion {f}"
            );
            // The kernel's Eq. (3) onset agrees with the bisection.
            let dm0 = law.onset_opening(440.0, &opening(beta, 1.0));
            assert!((dm0 - e0).abs() < 1e-9 * dm0);
        }
    }
}

#[test]
fn failure_follows_energy_criterion() {
    for gamma in [2.0, 1.0, 1.5] {
        for k_ratio in [1.0, 0.5] {
            let law = law(k_ratio, 0.8, 1.5, gamma);
            for beta in BETAS {
                let dm0 = law.onset_opening(440.0, &opening(beta, 1.0));
                let dc = boundary(dm0, 1.0, |e| damage_at(&law, beta, e) >= 1.0);
                assert!((dc - law.final_opening(440.0, &opening(beta, 1.0))).abs() < 1e-9 * dc);
                // Eq. (6) by the trapezoidal rule on the kernel's tractions:
                // exact, since they are linear on [0, dm0] and [dm0, dc].
                let mut state = CohesiveState::default();
                let (mut g1, mut gs) = (0.0, 0.0);
                let mut prev = (Opening::default(), Traction::default());
                let n = 64;
                let path = (1..=n)
                    .map(|i| dm0 * i as f64 / n as f64)
                    .chain((1..=n).map(|i| dm0 + (dc - dm0) * i as f64 / n as f64))
                    .chain([1.001 * dc]);
                for e in path {
                    let o = opening(beta, e);
                    let up = law.update(440.0, &state, &o);
                    state = up.state;
                    let t = up.traction;
                    g1 += 0.5 * (prev.1.normal + t.normal) * (o.normal - prev.0.normal);
                    gs += 0.5 * (prev.1.shear1 + t.shear1) * (o.shear1 - prev.0.shear1)
                        + 0.5 * (prev.1.shear2 + t.shear2) * (o.shear2 - prev.0.shear2);
                    prev = (o, t);
                }
                assert_eq!(state.damage, 1.0);
                let crit = (g1 / 0.04).powf(gamma) + (gs / 0.06).powf(gamma);
                assert!(
                    (crit - 1.0).abs() < 1e-9,
                    "gamma {gamma}, K2/K1 {k_ratio}, beta {beta}: {crit}"
                );
                assert!((state.dissipated - (g1 + gs)).abs() < 1e-9 * (g1 + gs));
                let toughness = law.mixed_toughness(440.0, &opening(beta, 1.0));
                assert!((toughness - (g1 + gs)).abs() < 1e-9 * toughness);
            }
        }
    }
}

#[test]
fn equal_modes_at_beta_one_dissipate_sqrt2_g1c() {
    let law = law(1.0, 1.0, 1.0, 2.0);
    let toughness = law.mixed_toughness(440.0, &opening(1.0, 1.0));
    assert!((toughness - 2f64.sqrt() * 0.04).abs() < 1e-12);
    // Loaded to failure in 5 coarse steps, the kernel dissipates exactly that.
    let dc = law.final_opening(440.0, &opening(1.0, 1.0));
    let mut st = CohesiveState::default();
    for i in 1..=5 {
        st = law.update(440.0, &st, &opening(1.0, dc * i as f64 / 5.0)).state;
    }
    assert!((st.dissipated - toughness).abs() < 1e-9 * toughness);
}
