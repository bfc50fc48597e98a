//! Unit tests of the extrinsic law (docs/theory.md#extrinsic-law); the
//! energy tests in `energy`.

mod energy;

extern crate std;

use super::*;
use crate::law::{CohesiveState, PointStatus, Traction};
use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

const S: f64 = 440.0;

/// Table 1 in mode I, a weaker and tougher shear (beta = 0.75, Gsc = 0.06).
fn mixed_params() -> LawParams<f64> {
    LawParams {
        shear_strength: 330.0,
        shear_toughness: 0.06,
        ..LawParams::PAPER
    }
}

fn law() -> ExtrinsicLaw<f64> {
    ExtrinsicLaw::new(mixed_params()).unwrap()
}

fn at(d: f64, u: [f64; 3]) -> Opening<f64> {
    Opening {
        normal: d * u[0],
        shear1: d * u[1],
        shear2: d * u[2],
    }
}

/// G(f) written out, independently of the kernel.
fn g_of(f: f64, g1: f64, gs: f64, gamma: f64) -> f64 {
    1.0 / (((1.0 - f) / g1).powf(gamma) + (f / gs).powf(gamma)).powf(1.0 / gamma)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Loads from the virgin state along the unit direction `u` to `end` in
/// `n` equal steps; the final state.
fn load(law: &ExtrinsicLaw<f64>, u: [f64; 3], end: f64, n: usize) -> CohesiveState<f64> {
    let mut st = CohesiveState::default();
    for i in 1..=n {
        let up = law.update(S, &st, &at(end * i as f64 / n as f64, u));
        assert_eq!(up.status, PointStatus::Ok);
        assert!(up.state.damage >= st.damage);
        st = up.state;
    }
    st
}

#[test]
fn traction_starts_at_strength_works() {
    let law = law();
    let dc = law.final_opening(S, 0.0);
    assert!(rel(dc, 2.0 * 0.04 / S) < 1e-15);
    for d in [1e-12, 1e-9, 1e-6 * dc, 0.3 * dc] {
        let up = law.update(S, &CohesiveState::default(), &at(d, [1.0, 0.0, 0.0]));
        let expected = S * (1.0 - d / dc);
        assert!(
            rel(up.traction.normal, expected) < 1e-12,
            "{d}: {:?}",
            up.traction
        );
        assert_eq!(up.traction.shear1, 0.0);
        assert!(rel(up.state.damage, d / dc) < 1e-12);
    }
    // Pure shear starts at beta s.
    let up = law.update(S, &CohesiveState::default(), &at(1e-9, [0.0, 0.6, 0.8]));
    let t = up.traction;
    let shear = (t.shear1 * t.shear1 + t.shear2 * t.shear2).sqrt();
    assert!(rel(shear, 0.75 * S * (1.0 - up.state.damage)) < 1e-12);
    assert!(rel(t.shear2 / t.shear1, 0.8 / 0.6) < 1e-12);
}

#[test]
fn damage_monotone_on_random_histories_works() {
    let law = law();
    let dc = law.final_opening(S, 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(0x4558_5452);
    let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    for _ in 0..200 {
        let mut st = CohesiveState::default();
        for _ in 0..100 {
            let o = Opening {
                normal: 0.6 * dc * unit(),
                shear1: 0.6 * dc * unit(),
                shear2: 0.6 * dc * unit(),
            };
            let up = law.update(S, &st, &o);
            assert!(up.state.damage >= st.damage && up.state.damage <= 1.0);
            assert!(up.state.dissipated >= st.dissipated);
            assert!(up.state.dissipated <= law.max_toughness() * (1.0 + 1e-12));
            assert!(up.state.max_opening >= st.max_opening);
            let t = up.traction;
            if o.normal > 0.0 {
                assert!(t.normal >= 0.0 && t.normal <= S * (1.0 + 1e-12));
            }
            assert!(t.shear1.abs() <= 0.75 * S * (1.0 + 1e-12));
            st = up.state;
        }
    }
}

#[test]
fn unloading_to_origin_works() {
    let law = law();
    let u = [0.6, 0.8, 0.0];
    let end = 0.4 * law.final_opening(S, law.shear_share(&at(1.0, u))) / law.effective_opening(&at(1.0, u));
    let st = load(&law, u, end, 50);
    let peak = law.update(S, &st, &at(end, u)).traction;
    for frac in [0.9, 0.5, 0.1, 0.0] {
        let up = law.update(S, &st, &at(frac * end, u));
        assert_eq!(up.state, st);
        let t = up.traction;
        assert!((t.normal - frac * peak.normal).abs() < 1e-12 * S);
        assert!((t.shear1 - frac * peak.shear1).abs() < 1e-12 * S);
        assert_eq!(t.shear2, 0.0);
    }
}

#[test]
fn compression_is_contact_only_works() {
    let law = law();
    let mut st = CohesiveState::default();
    for i in 1..50 {
        let d = -1e-5 * i as f64;
        let up = law.update(S, &st, &at(d, [1.0, 0.0, 0.0]));
        assert_eq!(up.state.damage, 0.0);
        assert_eq!(up.traction.normal, 4.6e7 * d);
        assert_eq!(
            law.recoverable_energy(S, &up.state, &at(d, [1.0, 0.0, 0.0])),
            0.5 * 4.6e7 * d * d
        );
        st = up.state;
    }
    // A failed facet still carries the contact.
    let failed = load(&law, [1.0, 0.0, 0.0], 1e-3, 3);
    assert!(failed.is_failed());
    let up = law.update(S, &failed, &at(1e-6, [-1.0, 1.0, 0.0]));
    assert_eq!(up.traction.normal, -46.0);
    assert_eq!(up.traction.shear1, 0.0);
}

#[test]
fn insertion_rule_works() {
    let law = law();
    let t = |n: f64, s1: f64, s2: f64| Traction {
        normal: n,
        shear1: s1,
        shear2: s2,
    };
    assert!(law.inserts(S, &t(S, 0.0, 0.0)));
    assert!(!law.inserts(S, &t(S * (1.0 - 1e-12), 0.0, 0.0)));
    assert!(law.inserts(S, &t(0.0, 0.75 * S, 0.0)));
    assert!(law.inserts(S, &t(0.0, 0.0, -0.75 * S)));
    assert!(!law.inserts(S, &t(0.0, 0.74 * S, 0.0)));
    // Compression does not count; shear under compression does.
    assert!(!law.inserts(S, &t(-1e6, 0.7 * S, 0.0)));
    assert!(law.inserts(S, &t(-1e6, 0.45 * S, 0.6 * S)));
    // Mixed: on the ellipse (0.6 s, 0.8 beta s).
    assert!(law.inserts(S, &t(0.6 * S, 0.8 * 0.75 * S * 1.000001, 0.0)));
    assert!(!law.inserts(S, &t(0.6 * S, 0.8 * 0.75 * S * 0.999999, 0.0)));
    assert!(rel(law.effective_traction(&t(0.6 * S, 0.0, 0.8 * 0.75 * S)), S) < 1e-15);
    assert!(!law.inserts(S, &t(f64::NAN, 1e9, 0.0)));
    assert!(!law.inserts(f64::NAN, &t(1e9, 0.0, 0.0)));
    assert!(!law.inserts(0.0, &t(1e9, 0.0, 0.0)));
    // Consistent with the envelope: the traction just after insertion
    // has effective traction s in every direction.
    for u in [
        [1.0, 0.0, 0.0],
        [0.6, 0.8, 0.0],
        [0.0, 0.0, 1.0],
        [-0.6, 0.0, 0.8],
    ] {
        let up = law.update(S, &CohesiveState::default(), &at(1e-15, u));
        let mut coh = up.traction;
        coh.normal = coh.normal.max(0.0);
        assert!(rel(law.effective_traction(&coh), S) < 1e-9, "{u:?}");
    }
}

#[test]
fn new_fails_for_bad_parameters() {
    let p = LawParams::PAPER;
    let cases = [
        (
            LawParams {
                normal_stiffness: 0.0,
                ..p
            },
            LawError::NormalStiffness,
        ),
        (
            LawParams {
                normal_strength: -1.0,
                ..p
            },
            LawError::NormalStrength,
        ),
        (
            LawParams {
                shear_strength: f64::NAN,
                ..p
            },
            LawError::ShearStrength,
        ),
        (
            LawParams {
                normal_toughness: 0.0,
                ..p
            },
            LawError::NormalToughness,
        ),
        (
            LawParams {
                shear_toughness: f64::INFINITY,
                ..p
            },
            LawError::ShearToughness,
        ),
        (LawParams { exponent: 0.5, ..p }, LawError::Exponent),
        (
            LawParams {
                normal_strength: 2000.0,
                ..p
            },
            LawError::SnapBack,
        ),
        (
            LawParams {
                shear_strength: 440.0 * 2e6,
                shear_stiffness: 1e20,
                ..p
            },
            LawError::Range,
        ),
    ];
    for (params, err) in cases {
        assert_eq!(ExtrinsicLaw::new(params).unwrap_err(), err, "{params:?}");
    }
    assert!(ExtrinsicLaw::<f32>::new(LawParams::PAPER.cast()).is_ok());
}

#[test]
fn rejected_points_keep_state_works() {
    let law = law();
    let st = load(&law, [0.6, 0.8, 0.0], 3e-5, 5);
    assert!(st.damage > 0.0 && st.damage < 1.0);
    for o in [
        at(f64::NAN, [1.0, 0.0, 0.0]),
        Opening {
            shear2: f64::INFINITY,
            ..at(1e-5, [1.0, 0.0, 0.0])
        },
        Opening {
            normal: f64::NEG_INFINITY,
            ..Opening::default()
        },
    ] {
        let up = law.update(S, &st, &o);
        assert_eq!(
            (up.status, up.state, up.traction),
            (PointStatus::NonFinite, st, Traction::default())
        );
    }
    for s in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        let up = law.update(s, &st, &at(1e-5, [1.0, 0.0, 0.0]));
        assert_eq!(
            (up.status, up.state, up.traction),
            (PointStatus::InvalidStrength, st, Traction::default())
        );
    }
}

#[test]
fn f32_mode_i_works() {
    let law = ExtrinsicLaw::<f32>::new(LawParams::PAPER.cast()).unwrap();
    let dc = law.final_opening(440.0, 0.0);
    let mut st = CohesiveState::default();
    for i in 1..=1000 {
        let o = Opening {
            normal: 1.1 * dc * i as f32 / 1000.0,
            shear1: 0.0,
            shear2: 0.0,
        };
        st = law.update(440.0, &st, &o).state;
    }
    assert!(st.is_failed());
    assert!((st.dissipated - 0.04).abs() < 1e-6, "{}", st.dissipated);
}
