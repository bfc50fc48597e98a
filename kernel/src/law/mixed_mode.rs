//! The mixed-mode onset and final openings, Eqs. (3)-(5) (or the
//! Benzeggagh-Kenane criterion in place of Eq. 5), and the mode mix of an
//! opening.

use super::{CohesiveLaw, Opening};
use crate::real::Real;

/// The form of the Eq. (5) criterion, chosen once so that the common
/// exponents need no `powf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Criterion<T> {
    Linear,
    Quadratic,
    Power(T),
    /// Benzeggagh-Kenane with exponent eta.
    BenzeggaghKenane(T),
}

impl<T: Real> CohesiveLaw<T> {
    /// Eq. (4): pure-mode onset openings `(delta_1^0, delta_s^0)` of a facet
    /// of normal strength `s`: `delta_1^0 = s/K1`, `delta_s^0 = s (tau_0/sigma_0)/K2`.
    #[inline(always)]
    pub fn pure_onsets(&self, strength: T) -> (T, T) {
        (strength * self.inv_k1, strength * self.shear_onset_per_strength)
    }

    /// Eq. (3): mixed-mode onset opening `delta_m^0` for the direction with
    /// normal and shear direction cosines `(n, m)`, `n^2 + m^2 = 1`, `n >= 0`:
    /// `delta_m^0 = d1 ds sqrt((1 + beta^2)/(ds^2 + beta^2 d1^2))` with
    /// `beta = m/n`, written without the division so that pure shear
    /// (`n = 0`, beta = infinity) gives `delta_s^0`.
    #[inline(always)]
    pub(super) fn onset_dir(d1: T, ds: T, n: T, m: T) -> T {
        // Scaled by the larger onset; `new` bounds their ratio, so the
        // denominator is at least MIN_MODE_RATIO.
        let big = d1.max(ds);
        let (a, b) = (d1 / big, ds / big);
        big * (a * b / (b * b * n * n + a * a * m * m).sqrt())
    }

    /// Eq. (5) with linear softening: final opening `delta_c` for direction
    /// cosines `(n, m)` and onset `dm0`:
    /// `delta_c = 2 (1+beta^2) / (dm0 [(K1/G1c)^g + (beta^2 K2/Gsc)^g]^(1/g))`,
    /// multiplied through by `n^2` so that it holds for every beta in
    /// [0, infinity].
    ///
    /// Benzeggagh-Kenane instead: `delta_c = 2 Gc / (dm0 (n^2 K1 + m^2 K2))`
    /// with `Gc = G1c + (Gsc - G1c) B^eta` and the shear fraction of the
    /// energy under proportional loading `B = m^2 K2 / (n^2 K1 + m^2 K2)`
    /// (the energies of the two modes stand as their stiffness x cosine^2).
    #[inline(always)]
    pub(super) fn final_dir(&self, dm0: T, n: T, m: T) -> T {
        let a = n * n * self.k1_over_g1;
        let b = m * m * self.k2_over_gs;
        let two = T::ONE + T::ONE;
        let norm = match self.criterion {
            Criterion::Linear => a + b,
            Criterion::Quadratic => (a * a + b * b).sqrt(),
            Criterion::Power(g) => {
                let big = a.max(b);
                let (ra, rb) = (a / big, b / big);
                big * (ra.powf(g) + rb.powf(g)).powf(T::ONE / g)
            }
            Criterion::BenzeggaghKenane(eta) => {
                let (g1, gs) = (self.params.normal_toughness, self.params.shear_toughness);
                let k_n = n * n * self.params.normal_stiffness;
                let k_s = m * m * self.params.shear_stiffness;
                // n^2 + m^2 = 1, so k_n + k_s >= min(K1, K2) > 0.
                let k_m = k_n + k_s;
                let mix = k_s / k_m;
                let gc = g1 + (gs - g1) * mix.powf(eta);
                return two * gc / (dm0 * k_m);
            }
        };
        two / (dm0 * norm)
    }

    /// Direction cosines `(n, m)` of an opening and its effective opening,
    /// `delta_e = sqrt(<d1>^2 + d2^2 + d3^2)` (Macaulay bracket on d1).
    #[inline(always)]
    pub(super) fn direction(opening: &Opening<T>) -> (T, T, T) {
        let dn = opening.normal.max(T::ZERO);
        let (s1, s2) = (opening.shear1, opening.shear2);
        let abs = |x: T| if x < T::ZERO { -x } else { x };
        // Scale by the largest component first: no overflow or underflow
        // of the squares for any finite opening.
        let big = dn.max(abs(s1)).max(abs(s2));
        if big > T::ZERO {
            let (rn, r1, r2) = (dn / big, s1 / big, s2 / big);
            let rs = (r1 * r1 + r2 * r2).sqrt();
            let r = (rn * rn + rs * rs).sqrt();
            (rn / r, rs / r, big * r)
        } else {
            (T::ONE, T::ZERO, T::ZERO)
        }
    }

    /// The stretch `r` of the shear law under contact pressure (Eqs. 3-4
    /// with the Mohr-Coulomb onset of [`CohesiveLaw::with_shear_friction`]):
    /// `r = 1 + mu K1 <-d1> / (K2 ds)` for the normal opening `normal` and
    /// the pure shear onset `ds` at the point's penalties (the scale of a
    /// scaled penalty cancels: `p / tau_s = c K1 <-d1> / (c K2 ds)`);
    /// exactly 1 for `mu = 0` or an open point, so that multiplying by it
    /// leaves the paper's law bit for bit.
    #[inline(always)]
    pub(super) fn pressure_factor(&self, normal: T, ds: T) -> T {
        if self.shear_friction > T::ZERO && normal < T::ZERO {
            T::ONE
                + self.shear_friction * (-normal) * self.params.normal_stiffness
                    / (self.params.shear_stiffness * ds)
        } else {
            T::ONE
        }
    }

    /// Eqs. (3)-(4): mixed-mode onset opening of a facet of normal strength
    /// `strength` under the mode mix of `opening` (pure mode I if the
    /// opening is zero; pure shear if `d1 <= 0`, stretched by the contact
    /// pressure if the law has a shear friction).
    pub fn onset_opening(&self, strength: T, opening: &Opening<T>) -> T {
        let (d1, ds) = self.pure_onsets(strength);
        let (n, m, _) = Self::direction(opening);
        Self::onset_dir(d1, ds, n, m) * self.pressure_factor(opening.normal, ds)
    }

    /// Eq. (5): final opening `delta_c` of a facet of normal strength
    /// `strength` under the mode mix of `opening`, for linear softening
    /// (stretched like the onset under contact pressure).
    pub fn final_opening(&self, strength: T, opening: &Opening<T>) -> T {
        let (d1, ds) = self.pure_onsets(strength);
        let (n, m, _) = Self::direction(opening);
        self.final_dir(Self::onset_dir(d1, ds, n, m), n, m) * self.pressure_factor(opening.normal, ds)
    }
}
