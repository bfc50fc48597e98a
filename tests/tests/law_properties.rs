//! Goal: invariants of the cohesive law over random valid laws and random
//! opening histories (proptest).
//!
//! Setup: laws with K1 in [1e6, 1e8] N/mm^3, K2/K1 in [0.3, 3], sigma_0 in
//! [100, 1000] MPa, tau_0/sigma_0 in [0.5, 2], toughnesses chosen so that
//! delta_c/delta_0 lies in [2, 60] in both modes, one law in two with the
//! power law of Eq. (5) (gamma in [1, 3]) and the other with
//! Benzeggagh-Kenane (eta in [1, 3] for the random histories, [0.2, 3]
//! under proportional loading); facet
//! strengths in [0.2, 0.8] x the law's limit (up to 1 x under proportional
//! loading); histories through random
//! waypoints (including closing, delta_1 < 0) in 10^4 small increments.
//! Expected: damage never decreases and stays in [0, 1]; tractions finite;
//! in opening, (t_n/s)^2 + (t_s/(s tau_0/sigma_0))^2 <= 1 + 1e-9 (the onset
//! surface of the facet); dissipated energy never decreases; the work done
//! equals recoverable plus dissipated energy to 1e-3 relative at 10^5
//! increments, and its error falls at least fivefold from 10^4 to 10^5
//! increments (unless already below 1e-6, where second-order and
//! round-off terms of the test's own integral are of its size); under proportional loading the
//! dissipated energy equals the toughness G1 + Gs at any step, and G1, Gs
//! satisfy the law's criterion (Eq. 5 or Benzeggagh-Kenane) to 1e-9.
//!
//! Why the balance converges rather than holds exactly: the kernel
//! dissipates the radial part of the damage growth exactly, but the part
//! due to a change of mode mix as `Y dD` at the step's end opening, a
//! first-order rule in the increment. A non-proportional history that
//! proptest found (kept in `law_properties.proptest-regressions`: K1 =
//! 1e6, s = 0.73 x the limit, a path turning from mostly shear to mixed
//! and back to zero) errs by 1.6e-3 at 10^4 increments, 1.6e-4 at 10^5
//! and 1.6e-5 at 10^6, while the work integral itself is converged.

use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, MixedMode, Opening, Softening, Traction};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Random valid laws and a facet strength of `fraction` x the law's limit:
/// the power law of Eq. (5) (gamma in [1, 3]) or, one law in two,
/// Benzeggagh-Kenane with eta from `eta_min` to 3.
fn law_strategy(
    fraction: core::ops::Range<f64>,
    eta_min: f64,
) -> impl Strategy<Value = (CohesiveLaw<f64>, f64)> {
    (
        (6.0f64..8.0, 0.3f64..3.0, 100.0f64..1000.0, 0.5f64..2.0),
        (2.0f64..60.0, 2.0f64..60.0, 1.0f64..3.0, fraction, any::<bool>()),
    )
        .prop_map(
            move |((k1_exp, k_ratio, s0, t_ratio), (r1, rs, gamma, strength_fraction, bk))| {
                let k1 = 10f64.powf(k1_exp);
                let k2 = k1 * k_ratio;
                let t0 = s0 * t_ratio;
                // delta_c/delta_0 = 2 G K / s^2 = r  =>  G = r s^2 / (2 K).
                let (mut g1, mut gs) = (r1 * s0 * s0 / (2.0 * k1), rs * t0 * t0 / (2.0 * k2));
                if bk {
                    // BK's snap-back check takes min(G1c, Gsc) in both modes
                    // (docs/theory.md#mixed-mode-criteria): keep r >= 2 there.
                    let floor = 2.0 * (s0 * s0 / (2.0 * k1)).max(t0 * t0 / (2.0 * k2));
                    (g1, gs) = (g1.max(floor), gs.max(floor));
                }
                let params = LawParams {
                    normal_stiffness: k1,
                    shear_stiffness: k2,
                    normal_strength: s0,
                    shear_strength: t0,
                    normal_toughness: g1,
                    shear_toughness: gs,
                    exponent: if bk {
                        eta_min + (3.0 - eta_min) * (gamma - 1.0) / 2.0
                    } else {
                        gamma
                    },
                    mixed_mode: if bk {
                        MixedMode::BenzeggaghKenane
                    } else {
                        MixedMode::PowerLaw
                    },
                };
                let law = CohesiveLaw::new(params, Softening::Linear).expect("valid by construction");
                let strength = law.strength_limit() * strength_fraction;
                (law, strength)
            },
        )
}

/// Waypoints in units of the facet's smallest final opening, and the law.
/// Strengths stay below 0.8 x the limit (delta_c/delta_0 >= 1.56 in every
/// mode): nearer the snap-back limit the softening branch is narrower
/// than one of the 10^4 increments, and the test's own trapezoidal work
/// integral, not the kernel, is what loses accuracy.
fn history_strategy() -> impl Strategy<Value = ((CohesiveLaw<f64>, f64), Vec<[f64; 3]>)> {
    (
        // BK with eta >= 1 here: below 1 the toughness Gc(B) has an
        // unbounded slope at pure mode I and the first-order account of
        // mode-mix changes converges more slowly than the test asks (one
        // law at eta = 0.67: balance error 1.98e-6 at 10^4 increments,
        // 1.09e-6 at 10^5); proportional loading covers eta down to 0.2.
        law_strategy(0.2..0.8, 1.0),
        prop::collection::vec((-0.3f64..1.2, -1.0f64..1.0, -1.0f64..1.0), 1..6),
    )
        .prop_map(|(law, points)| {
            let points = points.into_iter().map(|(a, b, c)| [a, b, c]).collect();
            (law, points)
        })
}

fn norm2(t: &Traction<f64>) -> (f64, f64) {
    (t.normal, (t.shear1 * t.shear1 + t.shear2 * t.shear2).sqrt())
}

/// Energy account of one history: the work done (trapezoidal rule over
/// the increments), the recoverable energy at the end and the dissipated
/// energy, after checking the pointwise invariants at every increment.
fn history(
    law: &CohesiveLaw<f64>,
    s: f64,
    waypoints: &[[f64; 3]],
    increments: usize,
) -> Result<(f64, f64, f64), TestCaseError> {
    let p = law.params();
    let tau = s * p.shear_strength / p.normal_strength;
    // Waypoints in units of the smallest pure-mode final opening of the
    // facet, so that the increments resolve onset and softening in every
    // mode.
    let scale = (2.0 * p.normal_toughness / s).min(2.0 * p.shear_toughness / tau);
    let steps = increments / waypoints.len();
    let mut state = CohesiveState::default();
    let mut prev_o = Opening::default();
    let mut prev_t = Traction::default();
    let mut work = 0.0;
    for w in waypoints {
        let target = Opening {
            normal: w[0] * scale,
            shear1: w[1] * scale,
            shear2: w[2] * scale,
        };
        let start = prev_o;
        for i in 1..=steps {
            let f = i as f64 / steps as f64;
            let o = Opening {
                normal: start.normal + f * (target.normal - start.normal),
                shear1: start.shear1 + f * (target.shear1 - start.shear1),
                shear2: start.shear2 + f * (target.shear2 - start.shear2),
            };
            let up = law.update(s, &state, &o);
            let (n, t) = (up.state, up.traction);
            prop_assert!(n.damage >= state.damage && (0.0..=1.0).contains(&n.damage));
            prop_assert!(n.dissipated >= state.dissipated);
            prop_assert!(t.normal.is_finite() && t.shear1.is_finite() && t.shear2.is_finite());
            if o.normal >= 0.0 {
                let (tn, ts) = norm2(&t);
                let f = (tn / s).powi(2) + (ts / tau).powi(2);
                prop_assert!(f <= 1.0 + 1e-9, "outside onset surface: {f}");
            }
            work += 0.5 * (prev_t.normal + t.normal) * (o.normal - prev_o.normal)
                + 0.5 * (prev_t.shear1 + t.shear1) * (o.shear1 - prev_o.shear1)
                + 0.5 * (prev_t.shear2 + t.shear2) * (o.shear2 - prev_o.shear2);
            state = n;
            prev_o = o;
            prev_t = t;
        }
    }
    Ok((
        work,
        law.recoverable_energy(state.damage, &prev_o),
        state.dissipated,
    ))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn random_histories_keep_invariants(((law, s), waypoints) in history_strategy()) {
        let p = law.params();
        // The error of the balance, relative: at 10^4 increments, and at
        // 10^5, where a first-order account (the mode-change part, see
        // the module docs) must have cut it about tenfold.
        let error = |(work, stored, dissipated): (f64, f64, f64)| {
            let size = f64::abs(work).max(stored + dissipated).max(1e-3 * p.normal_toughness);
            (work - stored - dissipated).abs() / size
        };
        let coarse = error(history(&law, s, &waypoints, 10_000)?);
        let fine = error(history(&law, s, &waypoints, 100_000)?);
        prop_assert!(fine <= 1e-3, "balance error {fine} at 10^5 increments ({coarse} at 10^4)");
        prop_assert!(
            fine <= 0.2 * coarse || fine <= 1e-6,
            "balance error {fine} at 10^5 increments, {coarse} at 10^4: not converging"
        );
    }

    #[test]
    fn proportional_loading_dissipates_mixed_toughness(
        (law, s) in law_strategy(0.2..1.0, 0.2),
        beta in 0.0f64..20.0,
        angle in 0.0f64..std::f64::consts::TAU,
        steps in 2usize..400,
    ) {
        let n = 1.0 / (1.0 + beta * beta).sqrt();
        let m = beta * n;
        let dir = Opening { normal: n, shear1: m * angle.cos(), shear2: m * angle.sin() };
        let dc = law.final_opening(s, &dir);
        let mut state = CohesiveState::default();
        for i in 1..=steps {
            let e = 1.001 * dc * i as f64 / steps as f64;
            let o = Opening { normal: e * dir.normal, shear1: e * dir.shear1, shear2: e * dir.shear2 };
            state = law.update(s, &state, &o).state;
        }
        prop_assert_eq!(state.damage, 1.0);
        let toughness = law.mixed_toughness(s, &dir);
        prop_assert!((state.dissipated - toughness).abs() <= 1e-9 * toughness,
            "dissipated {} vs toughness {}", state.dissipated, toughness);
        // The criterion holds for the toughness split into its modes (Eq. 6):
        // Eq. (5), or Benzeggagh-Kenane Gc = G1c + (Gsc - G1c) (Gs/Gc)^eta.
        let p = law.params();
        let k_eff = p.normal_stiffness * n * n + p.shear_stiffness * m * m;
        let g1 = toughness * p.normal_stiffness * n * n / k_eff;
        let gs = toughness * p.shear_stiffness * m * m / k_eff;
        let crit = match p.mixed_mode {
            MixedMode::PowerLaw => {
                (g1 / p.normal_toughness).powf(p.exponent) + (gs / p.shear_toughness).powf(p.exponent)
            }
            MixedMode::BenzeggaghKenane => {
                let bk = p.normal_toughness
                    + (p.shear_toughness - p.normal_toughness) * (gs / (g1 + gs)).powf(p.exponent);
                toughness / bk
            }
        };
        prop_assert!((crit - 1.0).abs() < 1e-9, "criterion {} ({:?})", crit, p.mixed_mode);
    }
}
