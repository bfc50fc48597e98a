//! Unit tests of the size-scaled penalty ([`CohesiveLaw::update_scaled`]).

use super::*;

fn law(k: f64) -> CohesiveLaw<f64> {
    let params = LawParams {
        normal_stiffness: k * LawParams::PAPER.normal_stiffness,
        shear_stiffness: k * LawParams::PAPER.shear_stiffness,
        ..LawParams::PAPER
    };
    CohesiveLaw::new(params, Softening::Linear).unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

/// Openings along a mixed-mode path that loads, unloads and reloads
/// past failure, in units of the unscaled mode I onset 440/K1.
fn path() -> impl Iterator<Item = Opening<f64>> {
    let d0 = 440.0 / LawParams::PAPER.normal_stiffness;
    (0..400).map(move |i| {
        let t = i as f64 / 40.0;
        let a = if t < 4.0 {
            t
        } else if t < 6.0 {
            8.0 - t
        } else {
            t - 4.0
        };
        Opening {
            normal: d0 * a * 6.0 * (1.0 + 0.5 * (0.3 * t).sin()),
            shear1: d0 * a * 2.0,
            shear2: -d0 * a * (0.2 * t).cos(),
        }
    })
}

#[test]
fn unit_scale_is_update_bit_for_bit_works() {
    let base = law(1.0);
    for s in [300.0, 440.0, 600.0] {
        let (mut a, mut b) = (CohesiveState::default(), CohesiveState::default());
        for o in path() {
            let ua = base.update(s, &a, &o);
            let ub = base.update_scaled(s, 1.0, &b, &o);
            assert_eq!(ua, ub);
            (a, b) = (ua.state, ub.state);
        }
        assert!(a.is_failed());
    }
}

#[test]
fn scaled_point_is_the_law_with_scaled_penalties_works() {
    let base = law(1.0);
    for c in [0.2, 0.7, 3.0, 25.0] {
        let stiff = law(c);
        let (mut a, mut b) = (CohesiveState::default(), CohesiveState::default());
        // The final opening does not scale: the same path fails both.
        for o in path() {
            let ua = base.update_scaled(420.0, c, &a, &o);
            let ub = stiff.update(420.0, &b, &o);
            assert_eq!(ua.status, PointStatus::Ok);
            for (x, y) in [
                (ua.traction.normal, ub.traction.normal),
                (ua.traction.shear1, ub.traction.shear1),
                (ua.traction.shear2, ub.traction.shear2),
                (ua.state.damage, ub.state.damage),
                (ua.state.dissipated, ub.state.dissipated),
                (ua.state.max_opening, ub.state.max_opening),
            ] {
                assert!(close(x, y, 1e-12), "c = {c}: {x} against {y}");
            }
            (a, b) = (ua.state, ub.state);
        }
        assert!(a.is_failed() && b.is_failed(), "c = {c}");
    }
}

#[test]
fn scaled_mode_i_dissipates_g1c_with_onset_over_c_works() {
    let base = law(1.0);
    let g1c = LawParams::PAPER.normal_toughness;
    for c in [0.3, 1.0, 8.0] {
        let onset = 440.0 / (c * LawParams::PAPER.normal_stiffness);
        // Just below onset: elastic at c K1; just above: damaged.
        let below = base.update_scaled(
            440.0,
            c,
            &CohesiveState::default(),
            &Opening {
                normal: 0.999 * onset,
                shear1: 0.0,
                shear2: 0.0,
            },
        );
        assert_eq!(below.state.damage, 0.0);
        assert!(close(below.traction.normal, 0.999 * 440.0, 1e-12));
        let mut st = CohesiveState::default();
        let end = 2.0 * g1c / 440.0;
        for i in 1..=1000 {
            let o = Opening {
                normal: end * 1.01 * f64::from(i) / 1000.0,
                shear1: 0.0,
                shear2: 0.0,
            };
            st = base.update_scaled(440.0, c, &st, &o).state;
        }
        // The final opening 2 G1c / s does not depend on the scale.
        assert!(st.is_failed(), "c = {c}");
        assert!(close(st.dissipated, g1c, 1e-9), "c = {c}: {}", st.dissipated);
    }
}

#[test]
fn bad_scales_and_snap_back_strengths_are_rejected_works() {
    let base = law(1.0);
    let old = CohesiveState {
        max_opening: 1e-6,
        damage: 0.25,
        dissipated: 1e-3,
    };
    let o = Opening {
        normal: 1e-6,
        shear1: 0.0,
        shear2: 0.0,
    };
    for c in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-7, 1e7] {
        let up = base.update_scaled(440.0, c, &old, &o);
        assert_eq!(up.status, PointStatus::InvalidStrength, "c = {c}");
        assert_eq!((up.state, up.traction), (old, Traction::default()));
    }
    // A softer penalty snaps back at a lower strength: limit sqrt(c) x.
    let c: f64 = 0.25;
    let limit = base.strength_limit() * c.sqrt();
    assert_eq!(
        base.update_scaled(1.001 * limit, c, &old, &o).status,
        PointStatus::InvalidStrength
    );
    assert_eq!(
        base.update_scaled(0.999 * limit, c, &old, &o).status,
        PointStatus::Ok
    );
    // A non-finite opening is reported as such whatever the scale.
    let nan = Opening {
        normal: f64::NAN,
        ..o
    };
    assert_eq!(
        base.update_scaled(440.0, 0.0, &old, &nan).status,
        PointStatus::NonFinite
    );
}
