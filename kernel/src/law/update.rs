//! The traction of Eq. (1) and the update of one point, Eqs. (1)-(6).

use super::{CohesiveLaw, CohesiveState, Opening, PointStatus, Traction, Update};
use crate::real::Real;

impl<T: Real> CohesiveLaw<T> {
    /// Eq. (1) with the Macaulay split: `t = (1-D) K delta`, except that a
    /// closing normal opening carries the undamaged contact traction `K1 d1`.
    #[inline(always)]
    fn traction_at(&self, damage: T, opening: &Opening<T>) -> Traction<T> {
        let keep = T::ONE - damage;
        let k1 = self.params.normal_stiffness;
        let k2 = self.params.shear_stiffness;
        let dn = opening.normal;
        Traction {
            // (keep * K) first: a failed point gives 0, never 0 * inf.
            normal: if dn > T::ZERO { (keep * k1) * dn } else { k1 * dn },
            shear1: (keep * k2) * opening.shear1,
            shear2: (keep * k2) * opening.shear2,
        }
    }

    /// Eqs. (1)-(6): integrates one point from `old` to the opening
    /// `opening` for a facet of normal strength `strength` (MPa).
    ///
    /// Damage (Eq. 2, linear softening by default) is driven by the
    /// largest effective opening and never decreases; the onset (Eqs. 3-4)
    /// and final opening (Eq. 5) use the current mode mix. The dissipated
    /// energy grows by `Y dD` (`Y = (K1 <d1>^2 + K2 |d_s|^2)/2`): the part
    /// of the growth due to a change of mode mix at the current opening,
    /// the part due to a larger opening integrated exactly along the radial
    /// envelope, so proportional loading dissipates exactly the Eq. (5)
    /// toughness whatever the step size.
    ///
    /// Non-finite openings and inadmissible strengths leave the state
    /// unchanged, return zero traction and are reported in `status`.
    #[inline]
    pub fn update(&self, strength: T, old: &CohesiveState<T>, opening: &Opening<T>) -> Update<T> {
        let (d1, ds) = self.pure_onsets(strength);
        let onset_min = d1.min(ds);
        // Fast path: an undamaged point of admissible strength below the
        // smallest possible onset (Eq. 3 lies between delta_1^0 and
        // delta_s^0) stays elastic. NaN or infinite openings fail the
        // comparison and reach the checks below (the normal explicitly:
        // the Macaulay bracket would turn a NaN into 0); so do huge
        // openings whose square overflows.
        let dn = opening.normal.max(T::ZERO);
        let de2 = dn * dn + opening.shear1 * opening.shear1 + opening.shear2 * opening.shear2;
        if de2 < onset_min * onset_min
            && opening.normal.is_finite()
            && old.damage <= T::ZERO
            && old.max_opening < onset_min
            && strength <= self.strength_limit
            && strength >= self.min_strength
        {
            return Update {
                traction: self.traction_at(T::ZERO, opening),
                state: CohesiveState {
                    max_opening: old.max_opening.max(de2.sqrt()),
                    ..*old
                },
                status: PointStatus::Ok,
            };
        }
        if let Some(rejected) = Update::rejected(old, opening, self.admits(strength)) {
            return rejected;
        }
        let (n, m, de) = Self::direction(opening);
        let dmax = old.max_opening.max(de);
        let mut state = CohesiveState {
            max_opening: dmax,
            ..*old
        };
        if de > T::ZERO {
            let dm0 = Self::onset_dir(d1, ds, n, m);
            let dc = self.final_dir(dm0, n, m);
            let trial = self.damage_at(dmax, dm0, dc);
            if trial > old.damage {
                // Split the damage growth in two. (a) A change of mode mix
                // at the old largest opening, at about constant opening:
                // it dissipates Y dD with Y = (K1 <d1>^2 + K2 |d_s|^2)/2 at
                // the current opening. (b) Growth of delta_max along the
                // current direction: Eq. (6) integrated exactly along the
                // radial envelope, scaled to the current opening, so that
                // proportional loading dissipates exactly the Eq. (5)
                // toughness whatever the step size.
                let k_eff = n * n * self.params.normal_stiffness + m * m * self.params.shear_stiffness;
                let mid = self
                    .damage_at(old.max_opening, dm0, dc)
                    .max(old.damage)
                    .min(trial);
                let mode_change = T::HALF * k_eff * de * de * (mid - old.damage);
                let lo = self.envelope_opening(mid, dm0, dc);
                let hi = self.envelope_opening(trial, dm0, dc);
                let scale = if de < dmax { de / dmax } else { T::ONE };
                let radial = T::HALF * k_eff * scale * scale * self.envelope_integral(lo, hi, dm0, dc);
                state.damage = trial;
                state.dissipated += (mode_change + radial).max(T::ZERO);
            }
        }
        Update {
            traction: self.traction_at(state.damage, opening),
            state,
            status: PointStatus::Ok,
        }
    }
}
