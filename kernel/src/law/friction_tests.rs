//! Unit tests of the pressure-dependent (Mohr-Coulomb) shear onset,
//! [`CohesiveLaw::with_shear_friction`].

use super::*;

const S: f64 = 440.0;

fn law(mu: f64) -> CohesiveLaw<f64> {
    CohesiveLaw::new(LawParams::PAPER, Softening::Linear)
        .and_then(|l| l.with_shear_friction(mu))
        .unwrap()
}

fn at(normal: f64, shear1: f64, shear2: f64) -> Opening<f64> {
    Opening {
        normal,
        shear1,
        shear2,
    }
}

/// Openings on a fixed grid: open, closed, mixed, around the onsets.
fn openings() -> impl Iterator<Item = Opening<f64>> {
    let d0 = S / 4.6e7;
    let steps = [-3.0, -1.0, -0.3, 0.0, 0.2, 0.7, 1.0, 1.3, 4.0, 30.0, 300.0];
    steps.into_iter().flat_map(move |a| {
        steps
            .into_iter()
            .flat_map(move |b| [0.0, 0.5, -2.0].map(|c| at(a * d0, b * d0, c * d0)))
    })
}

#[test]
fn zero_friction_is_the_paper_law_bit_for_bit() {
    let (paper, zero) = (
        CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap(),
        law(0.0),
    );
    assert_eq!(paper, zero);
    let mut a = CohesiveState::default();
    let mut b = CohesiveState::default();
    let mu = law(0.9);
    for o in openings() {
        let (ua, ub) = (paper.update(S, &a, &o), mu.update(S, &b, &o));
        if o.normal >= 0.0 && a == b {
            // An open point does not see the friction.
            assert_eq!(ua, ub, "{o:?}");
        }
        (a, b) = (ua.state, ub.state);
    }
}

#[test]
fn friction_is_refused_unless_finite_and_non_negative() {
    let base = CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap();
    for mu in [-1e-12, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(base.with_shear_friction(mu), Err(LawError::ShearFriction), "{mu}");
    }
    assert_eq!(base.with_shear_friction(0.7).map(|l| l.shear_friction()), Ok(0.7));
}

/// Shear at the fixed closing opening `closed` (< 0), in `n` steps up to
/// `end`: the first shear opening with damage, the final state.
fn shear_under_pressure(
    l: &CohesiveLaw<f64>,
    closed: f64,
    end: f64,
    n: usize,
) -> (Option<f64>, CohesiveState<f64>) {
    let mut st = CohesiveState::default();
    let mut first = None;
    for i in 1..=n {
        let s = end * i as f64 / n as f64;
        let up = l.update(S, &st, &at(closed, s, 0.0));
        assert_eq!(up.status, PointStatus::Ok);
        assert!(up.state.damage >= st.damage);
        if first.is_none() && up.state.damage > 0.0 {
            first = Some(s);
        }
        st = up.state;
    }
    (first, st)
}

#[test]
fn pressure_raises_the_shear_onset_by_mu_p() {
    let mu = 0.8;
    let l = law(mu);
    let ds = S / 4.6e7; // tau_0 = sigma_0, K2 = K1
    let closed = -0.5 * ds; // contact pressure p = K1 0.5 ds = 220 MPa
    let r = 1.0 + mu * 0.5; // 1 + mu p / tau_s
    // The onset opening and the shear traction there: tau_s + mu p.
    assert!((l.onset_opening(S, &at(closed, 1.0, 0.0)) - r * ds).abs() < 1e-15 * ds);
    let n = 20_000;
    let (first, st) = shear_under_pressure(&l, closed, 3.0 * ds, n);
    let first = first.unwrap();
    let h = 3.0 * ds / n as f64;
    assert!(
        first > r * ds - h && first <= r * ds + h,
        "{first} against {}",
        r * ds
    );
    let peak = l
        .update(S, &CohesiveState::default(), &at(closed, r * ds, 0.0))
        .traction
        .shear1;
    assert!((peak - (S + mu * 220.0)).abs() < 1e-9 * S, "{peak}");
    // Without the friction the same path damages at ds.
    let (first0, _) = shear_under_pressure(&law(0.0), closed, 3.0 * ds, n);
    assert!((first0.unwrap() - ds).abs() <= h);
    assert!(st.damage > 0.0 && st.damage < 1.0);
}

#[test]
fn pressure_stretches_the_shear_law_so_it_dissipates_r_squared_gs() {
    let mu = 0.6;
    let l = law(mu);
    let ds = S / 4.6e7;
    for (pressure_fraction, n) in [(0.25, 7), (1.0, 400), (3.0, 20_000)] {
        let closed = -pressure_fraction * ds;
        let r = 1.0 + mu * pressure_fraction;
        let dc = l.final_opening(S, &at(closed, 1.0, 0.0));
        assert!((dc - r * 2.0 * 0.04 / S).abs() < 1e-12 * dc);
        let (_, st) = shear_under_pressure(&l, closed, dc, n);
        assert_eq!(st.damage, 1.0);
        let g = r * r * 0.04;
        assert!(
            (st.dissipated - g).abs() < 1e-9 * g,
            "n = {n}: {} against {g}",
            st.dissipated
        );
        assert!((l.mixed_toughness(S, &at(closed, 1.0, 0.0)) - g).abs() < 1e-12 * g);
    }
}

#[test]
fn damage_never_decreases_when_the_pressure_is_released() {
    // Shear held by friction beyond the pressure-free onset, then the
    // pressure goes: the point damages at once (the stored shear energy is
    // dissipated), and never heals when pressed again.
    let l = law(1.0);
    let ds = S / 4.6e7;
    let mut st = CohesiveState::default();
    let path = [
        (-ds, 1.5 * ds),
        (0.0, 1.5 * ds),
        (-2.0 * ds, 1.5 * ds),
        (-2.0 * ds, 0.5 * ds),
    ];
    let mut last = 0.0;
    for (i, (n, s)) in path.into_iter().enumerate() {
        let up = l.update(S, &st, &at(n, s, 0.0));
        assert!(up.state.damage >= last && up.state.dissipated >= st.dissipated);
        if i == 0 {
            assert_eq!(up.state.damage, 0.0);
        }
        if i == 1 {
            assert!(up.state.damage > 0.0);
        }
        last = up.state.damage;
        st = up.state;
    }
}
