//! The point update of the extrinsic law, its recoverable energy and the
//! insertion criterion (docs/theory.md#extrinsic-law).

use super::ExtrinsicLaw;
use crate::law::{CohesiveState, Opening, PointStatus, Traction, Update};
use crate::real::Real;

impl<T: Real> ExtrinsicLaw<T> {
    /// Extrinsic law (docs/theory.md#extrinsic-law): integrates one point
    /// of an inserted facet of normal strength `strength` (MPa) from `old`
    /// to the opening `opening` (mm).
    ///
    /// - `d_max' = max(d_max, d_eff)`;
    /// - `D' = min(1, max(D, d_max'/d_c(f)))` with the current shear share
    ///   `f`, so damage never decreases; a zero effective opening (closed
    ///   and unsheared) grows no damage;
    /// - `dissipated' = dissipated + G(f) (D' - D)`. Exact on proportional
    ///   paths (a facet loaded to failure at fixed `f` dissipates `G(f)`
    ///   whatever the step size); on other paths an approximation, bounded
    ///   by [`Self::max_toughness`];
    /// - traction: the secant `k = s (1 - D')/d_max'` times
    ///   `(<d_n>, beta^2 d_2, beta^2 d_3)`, plus the undamaged contact
    ///   `K1 d_n` when `d_n < 0` (also on failed facets; it never damages).
    ///   With `d_max' = 0` only the contact acts. The cohesive part is
    ///   work-conjugate to `d_eff`: `t . d(delta) = k d_eff d(d_eff)`, and
    ///   bounded: normal part <= `s`, shear <= `beta s`.
    ///
    /// Non-finite openings and inadmissible strengths (see
    /// [`Self::admits`]) leave the state unchanged, return zero traction
    /// and are reported in `status`.
    #[inline]
    pub fn update(&self, strength: T, old: &CohesiveState<T>, opening: &Opening<T>) -> Update<T> {
        if let Some(rejected) = Update::rejected(old, opening, self.admits(strength)) {
            return rejected;
        }
        let (big, r, r_eff) = self.scaled(opening);
        let d_eff = big * r_eff;
        let d_max = old.max_opening.max(d_eff);
        let mut state = CohesiveState {
            max_opening: d_max,
            ..*old
        };
        if d_eff > T::ZERO {
            let f = Self::share_of(self.beta2, r);
            let g = self.mixed_toughness(f);
            let dc = (T::ONE + T::ONE) * g / strength;
            // Written so that d_c = 0 or infinity gives no NaN.
            let trial = if d_max >= dc { T::ONE } else { d_max / dc };
            if trial > old.damage {
                state.damage = trial;
                state.dissipated += g * (trial - old.damage);
            }
        }
        let mut traction = Traction::default();
        if d_max > T::ZERO && state.damage < T::ONE {
            // k <d_n> = s (1 - D) r_n q with q = big/d_max =
            // (d_eff/d_max)/r_eff, k beta^2 d_i likewise. The ratio is
            // taken of the two stored values (<= 1, exactly 1 on the
            // envelope), not from `big`: for subnormal openings `d_eff`
            // carries only a few significant bits, and `big/d_max` would
            // put the traction off the envelope by that much (seen at
            // d ~ 1e-318, 1.3e-6 above s). q <= 1/r_eff, so no factor
            // overflows.
            let keep = strength * (T::ONE - state.damage);
            // (A closed, unsheared facet, d_eff = 0, carries nothing.)
            let q = if d_eff > T::ZERO {
                (d_eff / d_max) / r_eff
            } else {
                T::ZERO
            };
            traction.normal = keep * (r[0] * q);
            traction.shear1 = keep * (self.beta2 * r[1] * q);
            traction.shear2 = keep * (self.beta2 * r[2] * q);
        }
        if opening.normal < T::ZERO {
            traction.normal += self.params.normal_stiffness * opening.normal;
        }
        Update {
            traction,
            state,
            status: PointStatus::Ok,
        }
    }

    /// Extrinsic law (docs/theory.md#extrinsic-law): the recoverable energy
    /// per unit area (N/mm) at `opening` of a facet of normal strength
    /// `strength` in `state` (the state after the step),
    /// `k d_eff^2/2 + K1 <-d_n>^2/2` with `k = s (1 - D)/d_max`.
    pub fn recoverable_energy(&self, strength: T, state: &CohesiveState<T>, opening: &Opening<T>) -> T {
        let d_eff = self.effective_opening(opening);
        let cohesive = if state.max_opening > T::ZERO && state.damage < T::ONE {
            T::HALF * strength * (T::ONE - state.damage) * d_eff * (d_eff / state.max_opening)
        } else {
            T::ZERO
        };
        let closed = (-opening.normal).max(T::ZERO);
        cohesive + T::HALF * self.params.normal_stiffness * closed * closed
    }

    /// Extrinsic law (docs/theory.md#extrinsic-law): the effective traction
    /// `sqrt(<t_n>^2 + (t_2^2 + t_3^2)/beta^2)` (MPa) of the insertion
    /// criterion, the dual of the effective opening (NaN if a component is
    /// NaN).
    #[inline]
    pub fn effective_traction(&self, t: &Traction<T>) -> T {
        let nan = |x: T| x.to_f64().is_nan();
        if nan(t.normal) || nan(t.shear1) || nan(t.shear2) {
            return T::from_f64(f64::NAN);
        }
        let abs = |x: T| if x < T::ZERO { -x } else { x };
        let tn = t.normal.max(T::ZERO);
        let (s1, s2) = (abs(t.shear1) / self.beta, abs(t.shear2) / self.beta);
        let big = tn.max(s1).max(s2);
        if !(big > T::ZERO && big.is_finite()) {
            // Zero, or infinite (then so is the norm).
            return big;
        }
        let (a, b, c) = (tn / big, s1 / big, s2 / big);
        big * (a * a + b * b + c * c).sqrt()
    }

    /// Extrinsic law (docs/theory.md#extrinsic-law): the insertion
    /// criterion. True if a facet of normal strength `strength` (MPa) is to
    /// be inserted under the traction `t` computed by the bulk on it:
    /// `effective_traction(t) >= strength`, i.e. `t_n >= s` in pure
    /// tension, `|t_s| >= beta s` in pure shear, the ellipse in between;
    /// compression alone never inserts. It is the law's envelope at
    /// `d_eff = 0`: just after insertion the facet carries a traction whose
    /// effective traction is exactly `s`. False for an inadmissible
    /// strength or a NaN traction.
    #[inline]
    pub fn inserts(&self, strength: T, t: &Traction<T>) -> bool {
        self.admits(strength) && self.effective_traction(t) >= strength
    }
}
