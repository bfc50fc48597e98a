//! Goal: invariants of the extrinsic law (docs/theory.md#extrinsic-law)
//! over random valid laws, proportional paths and random opening histories
//! (proptest).
//!
//! Setup: laws with K1 in [1e8, 1e9] N/mm^3 (the contact penalty), K2 in
//! [1e8, 1e9], sigma_0 in [50, 1000] MPa, tau_0/sigma_0 in [0.3, 3],
//! G1c and Gsc in [0.005, 1] N/mm, gamma in [1, 4] (laws that
//! `ExtrinsicLaw::new` rejects, fewer than one in a hundred, are skipped); facet strengths in
//! [0.2, 2] x sigma_0. Proportional paths: any direction (closing ones
//! included), 1 to 2000 equal steps to 1.01 to 3 times the final opening.
//! Histories: up to 60 random openings within +-1.5 x the largest final
//! opening of the facet.
//! Expected: a proportional path dissipates `G(f)` (written out here,
//! independently of the kernel) to 1e-9 relative and ends failed; along
//! histories damage never decreases and stays in [0, 1], the dissipation
//! never decreases and stays below max_f G(f), the cohesive normal
//! traction lies in [0, s] and the shear in [0, beta s] (to 1e-9), the
//! normal traction in compression is the contact K1 d_n, and on the
//! envelope (d_eff = d_max) the effective traction is s (1 - D).

use hfdem_kernel::{CohesiveState, ExtrinsicLaw, LawParams, MixedMode, Opening, PointStatus, Traction};
use hfdem_tests::invariants::extrinsic_max_toughness;
use proptest::prelude::*;

/// Random laws (None if rejected) and a facet strength.
fn law_strategy() -> impl Strategy<Value = (Option<ExtrinsicLaw<f64>>, f64)> {
    (
        (8.0f64..9.0, 8.0f64..9.0, 50.0f64..1000.0, 0.3f64..3.0),
        (0.005f64..1.0, 0.005f64..1.0, 1.0f64..4.0, 0.2f64..2.0),
    )
        .prop_map(|((k1, k2, s0, ratio), (g1, gs, gamma, fraction))| {
            let params = LawParams {
                normal_stiffness: 10f64.powf(k1),
                shear_stiffness: 10f64.powf(k2),
                normal_strength: s0,
                shear_strength: s0 * ratio,
                normal_toughness: g1,
                shear_toughness: gs,
                exponent: gamma,
                mixed_mode: MixedMode::PowerLaw,
            };
            (ExtrinsicLaw::new(params).ok(), fraction * s0)
        })
}

/// G(f) = 1 / [((1-f)/G1c)^gamma + (f/Gsc)^gamma]^(1/gamma).
fn g_of(f: f64, p: &LawParams<f64>) -> f64 {
    let g = p.exponent;
    1.0 / (((1.0 - f) / p.normal_toughness).powf(g) + (f / p.shear_toughness).powf(g)).powf(1.0 / g)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    #[test]
    fn proportional_paths_dissipate_mixed_toughness(
        (law, s) in law_strategy(),
        polar in 0.0f64..std::f64::consts::PI,
        azimuth in 0.0f64..std::f64::consts::TAU,
        steps in 1usize..2000,
        overshoot in 1.01f64..3.0,
    ) {
        prop_assume!(law.is_some());
        let law = law.unwrap();
        let p = law.params();
        let u = [polar.cos(), polar.sin() * azimuth.cos(), polar.sin() * azimuth.sin()];
        let at = |d: f64| Opening { normal: d * u[0], shear1: d * u[1], shear2: d * u[2] };
        // f from the definition, independently of the kernel.
        let beta = p.shear_strength / p.normal_strength;
        let (dn, ds2) = (u[0].max(0.0), u[1] * u[1] + u[2] * u[2]);
        let f = beta * beta * ds2 / (dn * dn + beta * beta * ds2);
        prop_assume!(f.is_finite());
        let g = g_of(f, &p);
        let d_eff = (dn * dn + beta * beta * ds2).sqrt();
        let end = overshoot * 2.0 * g / s / d_eff;
        let mut st = CohesiveState::default();
        for i in 1..=steps {
            let up = law.update(s, &st, &at(end * i as f64 / steps as f64));
            prop_assert_eq!(up.status, PointStatus::Ok);
            prop_assert!(up.state.damage >= st.damage);
            st = up.state;
        }
        prop_assert_eq!(st.damage, 1.0);
        let error = (st.dissipated - g).abs() / g;
        prop_assert!(error <= 1e-9, "dissipated {} vs G(f = {f}) = {g}: {error:e}", st.dissipated);
    }

    #[test]
    fn random_histories_keep_invariants(
        (law, s) in law_strategy(),
        points in prop::collection::vec((-1.5f64..1.5, -1.5f64..1.5, -1.5f64..1.5), 1..60),
    ) {
        prop_assume!(law.is_some());
        let law = law.unwrap();
        let p = law.params();
        let beta = law.beta();
        let g_max = extrinsic_max_toughness(&p);
        let scale = 2.0 * g_max / s;
        let mut st = CohesiveState::default();
        for (a, b, c) in points {
            let o = Opening { normal: a * scale, shear1: b * scale, shear2: c * scale };
            let up = law.update(s, &st, &o);
            let (n, t) = (up.state, up.traction);
            prop_assert_eq!(up.status, PointStatus::Ok);
            prop_assert!(n.damage >= st.damage && (0.0..=1.0).contains(&n.damage));
            prop_assert!(n.dissipated >= st.dissipated && n.dissipated <= g_max * (1.0 + 1e-9));
            prop_assert!(n.max_opening >= st.max_opening);
            if o.normal > 0.0 {
                prop_assert!(t.normal >= 0.0 && t.normal <= s * (1.0 + 1e-9), "normal {t:?}");
            } else {
                prop_assert_eq!(t.normal, p.normal_stiffness * o.normal);
            }
            let shear = t.shear1.hypot(t.shear2);
            prop_assert!(shear <= beta * s * (1.0 + 1e-9), "shear {shear} > beta s = {}", beta * s);
            // On the envelope the cohesive part has effective traction s (1 - D).
            let d_eff = law.effective_opening(&o);
            if d_eff > 0.0 && d_eff == n.max_opening && n.damage < 1.0 {
                let cohesive = Traction { normal: t.normal.max(0.0), ..t };
                let t_eff = law.effective_traction(&cohesive);
                prop_assert!((t_eff - s * (1.0 - n.damage)).abs() <= 1e-9 * s, "{t_eff} off the envelope");
            }
            st = n;
        }
    }
}
