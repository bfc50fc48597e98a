//! The stable time step a cohesive point allows: the stiffest response it
//! can show in the next step and the critical step of the two lumped masses
//! it joins (docs/theory.md#eq-9-stable-time-step).

use super::CohesiveLaw;
use crate::real::Real;

impl<T: Real> CohesiveLaw<T> {
    /// The stiffest response (N/mm^3) a point of damage `damage` can show
    /// in its next step, `max(K1, (1 - D) K2)`: a closing always engages
    /// the undamaged K1 (the contact branch of Eq. 1), an opening at most
    /// K1 (1 - D) <= K1 normal and (1 - D) K2 in shear. A NaN damage gives
    /// K1's bound or larger (never less than K1).
    #[inline]
    pub fn stiffness_bound(&self, damage: T) -> T {
        let shear = (T::ONE - damage) * self.params.shear_stiffness;
        // `shear` first: `max` returns the other operand for a NaN.
        shear.max(self.params.normal_stiffness)
    }

    /// Critical central-difference step (s) of a point of damage `damage`
    /// between lumped areal masses `m1` and `m2` (t/mm^2: a node's lumped
    /// mass over the facet area it carries): the two masses and the spring
    /// k = [`Self::stiffness_bound`] form an oscillator of
    /// `omega^2 = k (1/m1 + 1/m2)`, stable for `dt <= 2 / omega =
    /// 2 sqrt(m1 m2 / ((m1 + m2) k))`. `None` unless both masses are finite
    /// and positive and `damage` lies in [0, 1]. Against the whole mesh's
    /// bound, this is the cohesive part only: the host takes the smaller of
    /// it and its solid elements' steps.
    #[inline]
    pub fn stable_step(&self, damage: T, m1: T, m2: T) -> Option<T> {
        let masses_ok = m1.is_finite() && m2.is_finite() && m1 > T::ZERO && m2 > T::ZERO;
        if !(masses_ok && damage >= T::ZERO && damage <= T::ONE) {
            return None;
        }
        let k = self.stiffness_bound(damage);
        // m1 m2 / (m1 + m2) as m1 / (1 + m1/m2): no overflow for large masses.
        let reduced = m1 / (T::ONE + m1 / m2);
        let two = T::ONE + T::ONE;
        Some(two * (reduced / k).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use crate::{CohesiveLaw, LawParams, Softening};

    fn law() -> CohesiveLaw<f64> {
        CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap()
    }

    #[test]
    fn stiffness_bound_is_k1_for_equal_penalties_works() {
        let l = law();
        for d in [0.0, 0.3, 1.0] {
            assert_eq!(l.stiffness_bound(d), LawParams::<f64>::PAPER.normal_stiffness);
        }
        assert!(l.stiffness_bound(f64::NAN) >= LawParams::<f64>::PAPER.normal_stiffness);
    }

    #[test]
    fn stiffness_bound_follows_damaged_shear_works() {
        let p = LawParams {
            shear_stiffness: 4.0 * LawParams::<f64>::PAPER.normal_stiffness,
            ..LawParams::PAPER
        };
        let l = CohesiveLaw::new(p, Softening::Linear).unwrap();
        assert_eq!(l.stiffness_bound(0.0), p.shear_stiffness);
        assert_eq!(l.stiffness_bound(0.5), 0.5 * p.shear_stiffness);
        assert_eq!(l.stiffness_bound(0.9), p.normal_stiffness);
    }

    #[test]
    fn stable_step_is_the_oscillator_period_bound_works() {
        // Two masses m on a spring k: omega^2 = 2 k / m, dt = 2/omega.
        let l = law();
        let (m, k) = (3.0e-9, LawParams::<f64>::PAPER.normal_stiffness);
        let dt = l.stable_step(0.0, m, m).unwrap();
        let expected = 2.0 / (2.0 * k / m).sqrt();
        assert!((dt - expected).abs() <= 1e-15 * expected);
        // One mass much heavier: the light one oscillates alone.
        let dt = l.stable_step(0.0, m, 1e30).unwrap();
        assert!((dt - 2.0 / (k / m).sqrt()).abs() <= 1e-12 * dt);
    }

    #[test]
    fn stable_step_refuses_bad_input_works() {
        let l = law();
        for (d, m1, m2) in [
            (0.0, 0.0, 1.0),
            (0.0, -1.0, 1.0),
            (0.0, 1.0, f64::NAN),
            (0.0, f64::INFINITY, 1.0),
            (-0.1, 1.0, 1.0),
            (1.5, 1.0, 1.0),
            (f64::NAN, 1.0, 1.0),
        ] {
            assert_eq!(l.stable_step(d, m1, m2), None, "{d} {m1} {m2}");
        }
    }
}
