//! The traction of Eq. (1) and the update of one point, Eqs. (1)-(6).

use super::{CohesiveLaw, CohesiveState, Opening, PointStatus, Traction, Update};
use crate::real::Real;

impl<T: Real> CohesiveLaw<T> {
    /// Eq. (1) with the Macaulay split: `t = (1-D) K delta`, except that a
    /// closing normal opening carries the undamaged contact traction `K1 d1`.
    /// `scale` multiplies both penalties (1 for the law's own).
    #[inline(always)]
    fn traction_at(&self, damage: T, scale: T, opening: &Opening<T>) -> Traction<T> {
        let keep = T::ONE - damage;
        let k1 = self.params.normal_stiffness * scale;
        let k2 = self.params.shear_stiffness * scale;
        let dn = opening.normal;
        Traction {
            // (keep * K) first: a failed point gives 0, never 0 * inf.
            normal: if dn > T::ZERO { (keep * k1) * dn } else { k1 * dn },
            shear1: (keep * k2) * opening.shear1,
            shear2: (keep * k2) * opening.shear2,
        }
    }

    /// Eqs. (1)-(6): integrates one point from `old` to the opening
    /// `opening` for a facet of normal strength `strength` (MPa), with the
    /// pressure-dependent shear onset of [`Self::with_shear_friction`]
    /// when the law has one.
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
        self.update_with(strength, T::ONE, self.strength_limit, old, opening)
    }

    /// Eqs. (1)-(6) for a point whose penalties are `scale` times the
    /// law's, `(c K1, c K2)`, with the law's strengths and toughnesses: a
    /// size-scaled penalty such as `K1 = alpha E / h` of
    /// docs/theory.md#size-scaled-penalty. Onset openings shrink by `c`
    /// (Eq. 4), the final opening of Eq. (5) is unchanged (its `K/G` and
    /// its `delta_m^0` scale inversely), so the facet dissipates the same
    /// toughness; [`Self::update`] is this with `c = 1`, bit for bit.
    ///
    /// The point is admitted if `c` lies in [`MIN_MODE_RATIO`,
    /// 1/`MIN_MODE_RATIO`] and its strength in `[MIN_STRENGTH_FRACTION c,
    /// sqrt(c)] x` [`Self::strength_limit`] (a softer penalty snaps back
    /// at a lower strength: `2 G1c c K1 > s^2`); otherwise the state is
    /// kept, the traction is zero and the status is
    /// [`PointStatus::InvalidStrength`].
    ///
    /// [`MIN_MODE_RATIO`]: crate::MIN_MODE_RATIO
    /// [`MIN_STRENGTH_FRACTION`]: crate::MIN_STRENGTH_FRACTION
    #[inline]
    pub fn update_scaled(
        &self,
        strength: T,
        scale: T,
        old: &CohesiveState<T>,
        opening: &Opening<T>,
    ) -> Update<T> {
        let lo = T::from_f64(crate::MIN_MODE_RATIO);
        if !(scale >= lo && scale <= T::ONE / lo)
            && let Some(rejected) = Update::rejected(old, opening, false)
        {
            return rejected;
        }
        self.update_with(strength, scale, self.strength_limit * scale.sqrt(), old, opening)
    }

    /// The update of [`Self::update_scaled`] with the strength limit of
    /// the scale, `limit`, given (the law's own for `scale = 1`).
    #[inline(always)]
    fn update_with(
        &self,
        strength: T,
        scale: T,
        limit: T,
        old: &CohesiveState<T>,
        opening: &Opening<T>,
    ) -> Update<T> {
        // Eq. (4) at the scaled penalties: delta^0 = s / (c K).
        let (d1, ds) = self.pure_onsets(strength / scale);
        let min_strength = self.min_strength * scale;
        let onset_min = d1.min(ds);
        // Fast path: an undamaged point of admissible strength below the
        // smallest possible onset (Eq. 3 lies between delta_1^0 and
        // delta_s^0) stays elastic. NaN or infinite openings fail the
        // comparison and reach the checks below (the normal explicitly:
        // the Macaulay bracket would turn a NaN into 0); so do huge
        // openings whose square overflows.
        let dn = opening.normal.max(T::ZERO);
        let de2 = dn * dn + opening.shear1 * opening.shear1 + opening.shear2 * opening.shear2;
        // `&`, not `&&`: one branch on the six comparisons, which a
        // damaged point would otherwise mispredict one by one.
        if (de2 < onset_min * onset_min)
            & opening.normal.is_finite()
            & (old.damage <= T::ZERO)
            & (old.max_opening < onset_min)
            & (strength <= limit)
            & (strength >= min_strength)
        {
            return Update {
                traction: self.traction_at(T::ZERO, scale, opening),
                state: CohesiveState {
                    max_opening: old.max_opening.max(de2.sqrt()),
                    ..*old
                },
                status: PointStatus::Ok,
            };
        }
        let admitted = strength >= min_strength && strength <= limit;
        if let Some(rejected) = Update::rejected(old, opening, admitted) {
            return rejected;
        }
        let (n, m, de) = Self::direction(opening);
        let dmax = old.max_opening.max(de);
        let mut state = CohesiveState {
            max_opening: dmax,
            ..*old
        };
        if de > T::ZERO {
            // Under contact pressure with a shear friction the shear law
            // is stretched by r (exactly 1 otherwise: the same bits).
            let r = self.pressure_factor(opening.normal, ds);
            let dm0 = Self::onset_dir(d1, ds, n, m);
            let dc = self.final_dir(dm0 * scale, n, m) * r;
            let dm0 = dm0 * r;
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
                let k_eff =
                    (n * n * self.params.normal_stiffness + m * m * self.params.shear_stiffness) * scale;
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
            traction: self.traction_at(state.damage, scale, opening),
            state,
            status: PointStatus::Ok,
        }
    }
}
