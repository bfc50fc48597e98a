//! Unit tests of the cohesive law.

use super::*;

fn paper() -> CohesiveLaw<f64> {
    CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap()
}

fn normal(d: f64) -> Opening<f64> {
    Opening {
        normal: d,
        shear1: 0.0,
        shear2: 0.0,
    }
}

/// Loads monotonically along `dir` (unit) up to `end` in `n` steps and
/// returns the final state and the peak traction magnitude.
fn load(law: &CohesiveLaw<f64>, s: f64, dir: [f64; 3], end: f64, n: usize) -> (CohesiveState<f64>, f64) {
    let mut st = CohesiveState::default();
    let mut peak: f64 = 0.0;
    for i in 1..=n {
        let d = end * i as f64 / n as f64;
        let o = Opening {
            normal: d * dir[0],
            shear1: d * dir[1],
            shear2: d * dir[2],
        };
        let up = law.update(s, &st, &o);
        assert_eq!(up.status, PointStatus::Ok);
        st = up.state;
        let t = up.traction;
        peak = peak.max((t.normal * t.normal + t.shear1 * t.shear1 + t.shear2 * t.shear2).sqrt());
    }
    (st, peak)
}

#[test]
fn mode_i_to_failure_works() {
    let law = paper();
    let d0 = 440.0 / 4.6e7;
    let dc = 2.0 * 0.04 / 440.0;
    assert!((law.onset_opening(440.0, &normal(1.0)) - d0).abs() < 1e-18);
    assert!((law.final_opening(440.0, &normal(1.0)) - dc).abs() < 1e-17);
    // Peak traction sigma_0 exactly at the onset opening.
    let at_onset = law.update(440.0, &CohesiveState::default(), &normal(d0));
    assert!((at_onset.traction.normal - 440.0).abs() < 1e-9);
    assert_eq!(at_onset.state.damage, 0.0);
    // Zero traction at delta_c, dissipated energy G1c, for coarse and fine histories.
    for n in [3, 50, 10_000] {
        let (st, peak) = load(&law, 440.0, [1.0, 0.0, 0.0], dc, n);
        assert_eq!(st.damage, 1.0);
        assert!(peak <= 440.0 * (1.0 + 1e-12));
        assert!(
            (st.dissipated - 0.04).abs() < 1e-9 * 0.04,
            "n = {n}: {}",
            st.dissipated
        );
        let t = law.update(440.0, &st, &normal(dc)).traction;
        assert_eq!(t.normal, 0.0);
    }
}

#[test]
fn unloading_follows_secant_works() {
    let law = paper();
    let dc = 2.0 * 0.04 / 440.0;
    let (st, _) = load(&law, 440.0, [1.0, 0.0, 0.0], 0.4 * dc, 100);
    let secant = (1.0 - st.damage) * 4.6e7;
    for f in [0.75, 0.5, 0.1, 0.0] {
        let o = normal(0.4 * dc * f);
        let up = law.update(440.0, &st, &o);
        assert_eq!(up.state.damage, st.damage);
        assert_eq!(up.state.dissipated, st.dissipated);
        assert!((up.traction.normal - secant * o.normal).abs() < 1e-9);
    }
    // Reloading follows the secant back to the envelope, then softens on.
    let back = law.update(440.0, &st, &normal(0.4 * dc));
    assert_eq!(back.state.damage, st.damage);
    let on = law.update(440.0, &st, &normal(0.41 * dc));
    assert!(on.state.damage > st.damage);
}

#[test]
fn pure_shear_works() {
    let p = LawParams {
        shear_strength: 300.0,
        shear_toughness: 0.06,
        shear_stiffness: 3.0e7,
        ..LawParams::PAPER
    };
    let law = CohesiveLaw::new(p, Softening::Linear).unwrap();
    let ds0 = 300.0 / 3.0e7;
    let dc = 2.0 * 0.06 / 300.0;
    let dir = [0.0, 0.6, 0.8];
    let o = Opening {
        normal: 0.0,
        shear1: 0.6,
        shear2: 0.8,
    };
    assert!((law.onset_opening(440.0, &o) - ds0).abs() < 1e-18);
    assert!((law.final_opening(440.0, &o) - dc).abs() < 1e-16);
    for n in [7, 10_000] {
        let (st, peak) = load(&law, 440.0, dir, dc, n);
        assert_eq!(st.damage, 1.0);
        assert!(peak <= 300.0 * (1.0 + 1e-12));
        assert!((st.dissipated - 0.06).abs() < 1e-9 * 0.06);
    }
    // Shear with the faces pressed together is still pure shear.
    let closed = Opening { normal: -1e-5, ..o };
    assert!((law.onset_opening(440.0, &closed) - ds0).abs() < 1e-18);
}

#[test]
fn reference_strengths_set_only_the_shear_ratio_works() {
    // Halving sigma_0 and tau_0 together changes nothing a point sees.
    let half = LawParams {
        normal_strength: 220.0,
        shear_strength: 220.0,
        ..LawParams::PAPER
    };
    let (a, b) = (paper(), CohesiveLaw::new(half, Softening::Linear).unwrap());
    assert_eq!(half.shear_to_normal_strength(), 1.0);
    assert_eq!(a.pure_onsets(300.0), b.pure_onsets(300.0));
    assert_eq!(a.strength_limit(), b.strength_limit());
    // Halving sigma_0 alone doubles every point's shear strength.
    let c = LawParams {
        normal_strength: 220.0,
        ..LawParams::PAPER
    };
    let c = CohesiveLaw::new(c, Softening::Linear).unwrap();
    assert_eq!(c.params().shear_to_normal_strength(), 2.0);
    assert_eq!(c.pure_onsets(300.0).0, a.pure_onsets(300.0).0);
    assert_eq!(c.pure_onsets(300.0).1, 2.0 * a.pure_onsets(300.0).1);
}

#[test]
fn compression_does_not_damage_works() {
    let law = paper();
    let mut st = CohesiveState::default();
    for i in 1..100 {
        let up = law.update(440.0, &st, &normal(-1e-4 * i as f64));
        assert_eq!(up.state.damage, 0.0);
        assert!((up.traction.normal - 4.6e7 * -1e-4 * i as f64).abs() < 1e-6);
        st = up.state;
    }
    // A failed facet still carries the contact traction.
    let (failed, _) = load(&law, 440.0, [1.0, 0.0, 0.0], 1e-3, 10);
    assert!(failed.is_failed());
    let t = law.update(440.0, &failed, &normal(-1e-6)).traction;
    assert!((t.normal + 46.0).abs() < 1e-9);
}

#[test]
fn printed_eq2_dissipates_6_69_g1c_works() {
    let law = CohesiveLaw::new(LawParams::PAPER, Softening::PrintedEq2).unwrap();
    let dc: f64 = 2.0 * 0.04 / 440.0;
    let d0: f64 = 440.0 / 4.6e7;
    let expected = (dc * dc + dc * d0 + d0 * d0) / (3.0 * d0 * dc);
    assert!((expected - 6.69).abs() < 5e-3, "{expected}");
    let (st, _) = load(&law, 440.0, [1.0, 0.0, 0.0], dc, 20);
    assert!((st.dissipated / 0.04 - expected).abs() < 1e-9 * expected);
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
                shear_stiffness: f64::INFINITY,
                ..p
            },
            LawError::ShearStiffness,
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
                shear_toughness: -0.1,
                ..p
            },
            LawError::ShearToughness,
        ),
        (LawParams { exponent: 0.5, ..p }, LawError::Exponent),
        // 2 G1c K1 = 3.68e6 < 2000^2: snap-back.
        (
            LawParams {
                normal_strength: 2000.0,
                ..p
            },
            LawError::SnapBack,
        ),
        (
            LawParams {
                shear_toughness: 1e-4,
                ..p
            },
            LawError::SnapBack,
        ),
    ];
    for (params, err) in cases {
        assert_eq!(CohesiveLaw::new(params, Softening::Linear).unwrap_err(), err);
    }
}

#[test]
fn rejected_points_keep_state_works() {
    let law = paper();
    // From the virgin state too, where the elastic fast path applies.
    let fresh = CohesiveState::default();
    for o in [
        normal(f64::NAN),
        normal(f64::NEG_INFINITY),
        Opening {
            shear1: f64::NAN,
            ..normal(0.0)
        },
    ] {
        assert_eq!(law.update(440.0, &fresh, &o).status, PointStatus::NonFinite);
    }
    let st = CohesiveState {
        max_opening: 2e-5,
        damage: 0.3,
        dissipated: 0.01,
    };
    for o in [
        normal(f64::NAN),
        Opening {
            shear2: f64::INFINITY,
            ..normal(0.0)
        },
    ] {
        let up = law.update(440.0, &st, &o);
        assert_eq!(up.status, PointStatus::NonFinite);
        assert_eq!(up.state, st);
    }
    let limit = law.strength_limit();
    assert!((limit - (2.0 * 0.04 * 4.6e7 / (1.0 + MIN_SOFTENING)).sqrt()).abs() < 1e-9);
    for s in [0.0, -5.0, f64::NAN, limit * 1.0001] {
        let up = law.update(s, &st, &normal(1e-5));
        assert_eq!(up.status, PointStatus::InvalidStrength);
        assert_eq!(up.state, st);
    }
    assert_eq!(law.update(limit, &st, &normal(1e-5)).status, PointStatus::Ok);
}

#[test]
fn f32_mode_i_works() {
    let law = CohesiveLaw::<f32>::new(LawParams::PAPER.cast(), Softening::Linear).unwrap();
    let dc = 2.0f32 * 0.04 / 440.0;
    let mut st = CohesiveState::default();
    for i in 1..=1000 {
        let o = Opening {
            normal: dc * i as f32 / 1000.0,
            shear1: 0.0,
            shear2: 0.0,
        };
        st = law.update(440.0, &st, &o).state;
    }
    assert!(st.is_failed());
    assert!((st.dissipated - 0.04).abs() < 1e-5);
}

/// The work the tractions do along a slow path, by the trapezoid rule.
fn work_along(
    law: &CohesiveLaw<f64>,
    s: f64,
    path: impl Iterator<Item = Opening<f64>>,
) -> (f64, CohesiveState<f64>, Opening<f64>) {
    let mut st = CohesiveState::default();
    let mut o = normal(0.0);
    let mut t = law.update(s, &st, &o).traction;
    let mut work = 0.0;
    for next in path {
        let up = law.update(s, &st, &next);
        let tn = up.traction;
        work += 0.5
            * ((t.normal + tn.normal) * (next.normal - o.normal)
                + (t.shear1 + tn.shear1) * (next.shear1 - o.shear1)
                + (t.shear2 + tn.shear2) * (next.shear2 - o.shear2));
        (st, t, o) = (up.state, tn, next);
    }
    (work, st, o)
}

#[test]
fn energy_balances_along_cyclic_mixed_mode_paths() {
    // Unloading and reloading cycles of growing amplitude whose direction
    // wanders (and dips into compression): the work done equals the stored
    // plus the dissipated energy, with or without a change of mode mix.
    let law = paper();
    for (turn, offset) in [(0.0, 0.0), (0.0, 2e-6), (2e-3, 2e-6), (1e-2, 0.0)] {
        let mut x: u64 = 12345;
        let mut rnd = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 2001) as f64 / 1000.0 - 1.0
        };
        let n = 400_000;
        let (mut a, mut b) = (0.3f64, 0.0f64);
        let path = (1..=n).map(move |i| {
            a += turn * rnd();
            b += turn * rnd();
            let amp = 6e-5 * (1.0 - (i as f64 * 2e-4).cos()) * (1.0 + i as f64 / n as f64);
            Opening {
                normal: amp * a.cos() * 0.9 - offset,
                shear1: amp * a.sin() * b.cos(),
                shear2: amp * a.sin() * b.sin(),
            }
        });
        let (work, st, o) = work_along(&law, 440.0, path);
        let account = law.recoverable_energy(st.damage, &o) + st.dissipated;
        assert!(st.damage > 0.9, "turn {turn}: D {}", st.damage);
        assert!(
            (account / work - 1.0).abs() < 1e-3,
            "turn {turn}, offset {offset}: {account} against {work}"
        );
    }
}
