//! Energies of a cohesive point: the recoverable elastic energy and the
//! toughness of a mode mix, Eqs. (5)-(6).

use super::{CohesiveLaw, Opening};
use crate::real::Real;

impl<T: Real> CohesiveLaw<T> {
    /// Recoverable (elastic) energy per unit area stored at `opening` with
    /// damage `damage`: `((1-D)(K1 <d1>^2 + K2 |d_s|^2) + K1 <-d1>^2)/2` (N/mm).
    pub fn recoverable_energy(&self, damage: T, opening: &Opening<T>) -> T {
        let k1 = self.params.normal_stiffness;
        let k2 = self.params.shear_stiffness;
        let dn = opening.normal;
        let shear = opening.shear1 * opening.shear1 + opening.shear2 * opening.shear2;
        let (open, closed) = if dn > T::ZERO {
            (dn * dn, T::ZERO)
        } else {
            (T::ZERO, dn * dn)
        };
        T::HALF * ((T::ONE - damage) * (k1 * open + k2 * shear) + k1 * closed)
    }

    /// Eqs. (5)-(6): the toughness `G1 + Gs` dissipated by a facet of
    /// strength `strength` under proportional loading in the mode mix of
    /// `opening`, `(K1 n^2 + K2 m^2) dm0 dc / 2` (linear softening); under
    /// contact pressure with a shear friction, `r^2` times the shear
    /// toughness ([`Self::with_shear_friction`]).
    pub fn mixed_toughness(&self, strength: T, opening: &Opening<T>) -> T {
        let (d1, ds) = self.pure_onsets(strength);
        let (n, m, _) = Self::direction(opening);
        let r = self.pressure_factor(opening.normal, ds);
        let dm0 = Self::onset_dir(d1, ds, n, m);
        let dc = self.final_dir(dm0, n, m) * r;
        let dm0 = dm0 * r;
        let k_eff = n * n * self.params.normal_stiffness + m * m * self.params.shear_stiffness;
        T::HALF * k_eff * dm0 * dc
    }
}
