//! Construction of a [`CohesiveLaw`]: validation of its parameters and the
//! derived constants that every update uses.

use super::params::{MIN_MODE_RATIO, MIN_SOFTENING, MIN_STRENGTH_FRACTION};
use super::{CohesiveLaw, Criterion, LawError, LawParams, MixedMode, Softening};
use crate::real::Real;

impl<T: Real> CohesiveLaw<T> {
    /// Validates `params`: all values finite and positive, `exponent >= 1`
    /// for the power law of Eq. (5) (which makes the smallest
    /// `delta_c / delta_m^0` over all mode mixes that of pure mode I or
    /// pure shear) or `> 0` for Benzeggagh-Kenane, and no snap-back at the
    /// reference strengths (for Benzeggagh-Kenane, with the smaller
    /// toughness in both pure modes: a bound that holds for every mix).
    pub fn new(params: LawParams<T>, softening: Softening) -> Result<Self, LawError> {
        let positive = |x: T| x.is_finite() && x > T::ZERO;
        let checks = [
            (params.normal_stiffness, LawError::NormalStiffness),
            (params.shear_stiffness, LawError::ShearStiffness),
            (params.normal_strength, LawError::NormalStrength),
            (params.shear_strength, LawError::ShearStrength),
            (params.normal_toughness, LawError::NormalToughness),
            (params.shear_toughness, LawError::ShearToughness),
        ];
        for (value, error) in checks {
            if !positive(value) {
                return Err(error);
            }
        }
        let eta_ok = params.exponent.is_finite() && params.exponent > T::ZERO;
        let criterion = match params.mixed_mode {
            MixedMode::BenzeggaghKenane if eta_ok => Criterion::BenzeggaghKenane(params.exponent),
            MixedMode::PowerLaw if eta_ok && params.exponent >= T::ONE => {
                if params.exponent == T::ONE {
                    Criterion::Linear
                } else if params.exponent == T::ONE + T::ONE {
                    Criterion::Quadratic
                } else {
                    Criterion::Power(params.exponent)
                }
            }
            _ => return Err(LawError::Exponent),
        };
        let ratio = params.shear_to_normal_strength();
        let margin = T::ONE + T::from_f64(MIN_SOFTENING);
        let two = T::ONE + T::ONE;
        // Why the two pure modes suffice (gamma >= 1): with x = beta^2,
        // delta_c/delta_m^0 = 2 (ds0^2 + x d10^2) / (d10^2 ds0^2 N(x)),
        // N(x) = ((K1/G1c)^g + (x K2/Gsc)^g)^(1/g) <= K1/G1c + x K2/Gsc
        // (Minkowski, g >= 1). The bound is a ratio of two linear
        // functions of x, hence monotone, and equals the exact ratio at
        // x = 0 and x -> infinity: the ratio is never below the smaller
        // of its pure mode I and pure shear values.
        // Mode I: delta_c/delta_1^0 = 2 G1c K1 / s^2 >= 1 + margin.
        // Shear: 2 Gsc K2 / (s ratio)^2 >= 1 + margin.
        // Benzeggagh-Kenane: delta_c/delta_m^0 = 2 Gc(B) (n^2/d10^2 +
        // m^2/ds0^2) / (n^2 K1 + m^2 K2), Gc(B) between G1c and Gsc; the
        // second factor is a ratio of two linear functions of m^2, so it
        // lies between its pure-mode values: the pure-mode bounds with
        // min(G1c, Gsc) in both hold for every mix (a conservative limit).
        let (g1, gs) = match params.mixed_mode {
            MixedMode::PowerLaw => (params.normal_toughness, params.shear_toughness),
            MixedMode::BenzeggaghKenane => {
                let g = params.normal_toughness.min(params.shear_toughness);
                (g, g)
            }
        };
        let limit_normal = (two * g1 * params.normal_stiffness / margin).sqrt();
        let limit_shear = (two * gs * params.shear_stiffness / margin).sqrt() / ratio;
        let strength_limit = limit_normal.min(limit_shear);
        let normal = |x: T| x.is_finite() && x.to_f64().abs() >= f64::from(f32::MIN_POSITIVE);
        let inv_k1 = T::ONE / params.normal_stiffness;
        let shear_onset_per_strength = ratio / params.shear_stiffness;
        let k1_over_g1 = params.normal_stiffness / params.normal_toughness;
        let k2_over_gs = params.shear_stiffness / params.shear_toughness;
        let mode_ratio = (shear_onset_per_strength / inv_k1).to_f64();
        let min_strength = strength_limit * T::from_f64(MIN_STRENGTH_FRACTION);
        let derived = [
            inv_k1,
            shear_onset_per_strength,
            k1_over_g1,
            k2_over_gs,
            strength_limit,
        ];
        if !derived.iter().all(|x| normal(*x))
            || !(MIN_MODE_RATIO..=1.0 / MIN_MODE_RATIO).contains(&mode_ratio)
            || !normal(min_strength * inv_k1)
            || !normal(min_strength * shear_onset_per_strength)
        {
            return Err(LawError::Range);
        }
        if params.normal_strength > strength_limit {
            return Err(LawError::SnapBack);
        }
        Ok(CohesiveLaw {
            params,
            softening,
            criterion,
            inv_k1,
            shear_onset_per_strength,
            k1_over_g1,
            k2_over_gs,
            strength_limit,
            min_strength,
            shear_friction: T::ZERO,
        })
    }

    /// The law with a pressure-dependent (Mohr-Coulomb) shear onset: a
    /// point closed under the contact pressure `p = K1 <-d1>` (undamaged,
    /// scaled penalty included) has the shear strength `tau_s + mu p`
    /// instead of `tau_s = s tau_0/sigma_0` (Eqs. 3-4 in compression, where
    /// the mode mix is pure shear), and its whole shear softening law is
    /// stretched by the same factor `r = 1 + mu p / tau_s`: onset and final
    /// opening both times `r`, so the shear toughness under that pressure
    /// is `r^2 G_shear_c` and `delta_c / delta_s^0` (the snap-back margin)
    /// is unchanged. Open points (`d1 >= 0`) are untouched, and so is the
    /// law with `mu = 0`, the paper's and the default
    /// (docs/theory.md#pressure-dependent-shear-onset).
    ///
    /// `mu` must be finite and `>= 0` ([`LawError::ShearFriction`]).
    pub fn with_shear_friction(self, mu: T) -> Result<Self, LawError> {
        if !(mu.is_finite() && mu >= T::ZERO) {
            return Err(LawError::ShearFriction);
        }
        Ok(CohesiveLaw {
            shear_friction: mu,
            ..self
        })
    }

    /// mu of [`Self::with_shear_friction`] (0 unless set).
    pub fn shear_friction(&self) -> T {
        self.shear_friction
    }

    /// The parameters the law was built from.
    pub fn params(&self) -> LawParams<T> {
        self.params
    }

    /// The softening branch in use.
    pub fn softening(&self) -> Softening {
        self.softening
    }

    /// The largest admissible facet normal strength (MPa): above it the
    /// facet's final opening would not exceed its onset opening by
    /// [`MIN_SOFTENING`] in pure mode I or pure shear (a snap-back law).
    pub fn strength_limit(&self) -> T {
        self.strength_limit
    }

    /// True if `strength` lies in `[MIN_STRENGTH_FRACTION, 1] x`
    /// [`Self::strength_limit`] (so NaN is not admitted).
    #[inline]
    pub fn admits(&self, strength: T) -> bool {
        strength >= self.min_strength && strength <= self.strength_limit
    }
}
