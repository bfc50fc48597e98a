//! The extrinsic cohesive law (docs/theory.md#extrinsic-law): a cohesive
//! facet inserted only once the traction on it reaches its strength, with
//! no elastic branch.
//!
//! A facet of normal strength `s` (MPa) and `beta = tau_0/sigma_0`
//! ([`LawParams::shear_to_normal_strength`]) has the effective opening of
//! Camacho & Ortiz (1996) and Ortiz & Pandolfi (1999),
//! `d_eff = sqrt(<d_n>^2 + beta^2 (d_2^2 + d_3^2))`, the shear share
//! `f = beta^2 |d_s|^2 / d_eff^2` in [0, 1], the power-law mixed toughness
//! of Camanho & Davila (2002) (the Eq. 5 analogue)
//! `G(f) = 1 / [((1-f)/G1c)^gamma + (f/Gsc)^gamma]^(1/gamma)` and the final
//! effective opening `d_c(f) = 2 G(f)/s`. The history is the largest
//! effective opening `d_max`, the damage `D = max(D_old, d_max/d_c(f))`
//! (capped at 1) and the dissipated energy, grown by `G(f) dD`. The
//! cohesive traction is the secant `k = s (1 - D)/d_max` times
//! `(<d_n>, beta^2 d_2, beta^2 d_3)`: a facet opened along the envelope
//! carries `s (1 - d_eff/d_c)`, starting at its strength; unloading goes
//! linearly to the origin. A closing normal opening adds the undamaged
//! penalty contact `K1 d_n`, which never damages.
//!
//! Facets are inserted by [`ExtrinsicLaw::inserts`], the traction
//! criterion `sqrt(<t_n>^2 + |t_s|^2/beta^2) >= s` that matches the
//! envelope at `d_eff = 0`.
//!
//! The parts: construction and the mode-mix functions (this file), the
//! point update, energy and insertion criterion (`update`).

mod update;

#[cfg(test)]
mod tests;

use crate::law::{
    CohesiveLaw, LawError, LawParams, MIN_MODE_RATIO, MIN_STRENGTH_FRACTION, MixedMode, Opening, Softening,
};
use crate::real::Real;

/// A validated extrinsic cohesive law (docs/theory.md#extrinsic-law).
/// Construct with [`ExtrinsicLaw::new`]; after that every method is
/// infallible and panic-free.
///
/// ```
/// use hfdem_kernel::{CohesiveState, ExtrinsicLaw, LawParams, Opening};
/// let law = ExtrinsicLaw::new(LawParams::PAPER)?;
/// let open = Opening { normal: 1e-5, shear1: 0.0, shear2: 0.0 };
/// let up = law.update(440.0, &CohesiveState::default(), &open);
/// // Starts at the strength and softens linearly: s (1 - d/d_c).
/// let dc = law.final_opening(440.0, 0.0);
/// assert!((up.traction.normal - 440.0 * (1.0 - 1e-5 / dc)).abs() < 1e-9);
/// # Ok::<(), hfdem_kernel::LawError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExtrinsicLaw<T> {
    params: LawParams<T>,
    /// beta = tau_0/sigma_0.
    beta: T,
    /// beta^2.
    beta2: T,
    /// 1/G1c and 1/Gsc.
    inv_g1: T,
    inv_gs: T,
    /// max over f of G(f): ||(G1c, Gsc)||_q, q = gamma/(gamma - 1).
    max_toughness: T,
    /// The smallest admissible facet strength (MPa).
    min_strength: T,
}

/// `||(a, b)||_p = (a^p + b^p)^(1/p)` for `a, b >= 0`, not both zero,
/// scaled by the larger so that no power overflows; `p = 1` and `p = 2`
/// without `powf`, `p = infinity` the larger.
#[inline(always)]
fn p_norm<T: Real>(a: T, b: T, p: T) -> T {
    let big = a.max(b);
    if !(big > T::ZERO) {
        return T::ZERO;
    }
    let (ra, rb) = (a / big, b / big);
    let two = T::ONE + T::ONE;
    let scaled = if p == T::ONE {
        ra + rb
    } else if p == two {
        (ra * ra + rb * rb).sqrt()
    } else if p.is_finite() {
        (ra.powf(p) + rb.powf(p)).powf(T::ONE / p)
    } else {
        T::ONE
    };
    big * scaled
}

impl<T: Real> ExtrinsicLaw<T> {
    /// Validates `params` with the rules of [`CohesiveLaw::new`] (every
    /// value finite and positive, `exponent >= 1`, representable ratios,
    /// no snap-back of the intrinsic law at the reference strength), and in
    /// addition requires `beta = tau_0/sigma_0` within
    /// [`MIN_MODE_RATIO`, 1/`MIN_MODE_RATIO`] ([`LawError::Range`]), so
    /// that `beta^2` and the effective opening stay finite in `f32`, and
    /// the power law of Eq. (5) ([`LawError::MixedMode`] otherwise).
    ///
    /// Only the contact penalty `K1` of the stiffnesses is used.
    pub fn new(params: LawParams<T>) -> Result<Self, LawError> {
        CohesiveLaw::new(params, Softening::Linear)?;
        if params.mixed_mode != MixedMode::PowerLaw {
            return Err(LawError::MixedMode);
        }
        let beta = params.shear_to_normal_strength();
        let b = beta.to_f64();
        if !(MIN_MODE_RATIO..=1.0 / MIN_MODE_RATIO).contains(&b) {
            return Err(LawError::Range);
        }
        let gamma = params.exponent;
        // Dual exponent of gamma: 1/gamma + 1/q = 1 (q = infinity for gamma = 1).
        let q = if gamma == T::ONE {
            T::from_f64(f64::INFINITY)
        } else {
            gamma / (gamma - T::ONE)
        };
        let max_toughness = p_norm(params.normal_toughness, params.shear_toughness, q);
        let inv_g1 = T::ONE / params.normal_toughness;
        let inv_gs = T::ONE / params.shear_toughness;
        let normal = |x: T| x.is_finite() && x.to_f64().abs() >= f64::from(f32::MIN_POSITIVE);
        let min_strength = params.normal_strength * T::from_f64(MIN_STRENGTH_FRACTION);
        if ![inv_g1, inv_gs, max_toughness, min_strength]
            .iter()
            .all(|x| normal(*x))
        {
            return Err(LawError::Range);
        }
        Ok(ExtrinsicLaw {
            params,
            beta,
            beta2: beta * beta,
            inv_g1,
            inv_gs,
            max_toughness,
            min_strength,
        })
    }

    /// The parameters the law was built from.
    pub fn params(&self) -> LawParams<T> {
        self.params
    }

    /// beta = tau_0/sigma_0: the pure-shear strength of a facet of normal
    /// strength `s` is `beta s`.
    pub fn beta(&self) -> T {
        self.beta
    }

    /// True if `strength` (MPa) is finite, at least
    /// [`MIN_STRENGTH_FRACTION`] of the reference `normal_strength` (a
    /// normal float: tractions and energies of smaller, subnormal strengths
    /// would carry only a few significant bits) and small enough that its
    /// shear strength `beta strength` is finite (a strength near the
    /// largest float with beta > 1 gave an infinite shear traction; found
    /// by the fuzzer); the update and the insertion criterion reject any
    /// other.
    #[inline]
    pub fn admits(&self, strength: T) -> bool {
        strength.is_finite() && strength >= self.min_strength && (strength * self.beta).is_finite()
    }

    /// Scaled parts of the effective opening of `opening`: the largest
    /// component magnitude `big` of `(<d_n>, d_2, d_3)`, the components
    /// divided by it `(rn, r1, r2)` and `r_eff = d_eff/big` (all zero for a
    /// zero effective opening). No square overflows for a finite opening.
    #[inline(always)]
    pub(crate) fn scaled(&self, opening: &Opening<T>) -> (T, [T; 3], T) {
        let abs = |x: T| if x < T::ZERO { -x } else { x };
        let dn = opening.normal.max(T::ZERO);
        let big = dn.max(abs(opening.shear1)).max(abs(opening.shear2));
        if !(big > T::ZERO) {
            return (T::ZERO, [T::ZERO; 3], T::ZERO);
        }
        let r = [dn / big, opening.shear1 / big, opening.shear2 / big];
        let r_eff = (r[0] * r[0] + self.beta2 * (r[1] * r[1] + r[2] * r[2])).sqrt();
        (big, r, r_eff)
    }

    /// Extrinsic law (docs/theory.md#extrinsic-law): the effective opening
    /// `d_eff = sqrt(<d_n>^2 + beta^2 (d_2^2 + d_3^2))` (mm).
    #[inline]
    pub fn effective_opening(&self, opening: &Opening<T>) -> T {
        let (big, _, r_eff) = self.scaled(opening);
        big * r_eff
    }

    /// Extrinsic law (docs/theory.md#extrinsic-law): the shear share
    /// `f = beta^2 |d_s|^2 / d_eff^2` in [0, 1]; 1 when `d_n <= 0` and
    /// `|d_s| > 0`, and 0 (pure mode I) for a zero effective opening.
    #[inline]
    pub fn shear_share(&self, opening: &Opening<T>) -> T {
        let (_, r, _) = self.scaled(opening);
        Self::share_of(self.beta2, r)
    }

    #[inline(always)]
    pub(crate) fn share_of(beta2: T, r: [T; 3]) -> T {
        let shear = beta2 * (r[1] * r[1] + r[2] * r[2]);
        let total = r[0] * r[0] + shear;
        if total > T::ZERO {
            (shear / total).min(T::ONE)
        } else {
            T::ZERO
        }
    }

    /// Extrinsic law (docs/theory.md#extrinsic-law), the power-law mixed
    /// toughness of Camanho & Davila (2002), Eq. (5) analogue:
    /// `G(f) = 1 / [((1-f)/G1c)^gamma + (f/Gsc)^gamma]^(1/gamma)` (N/mm)
    /// for the shear share `f` (clamped to [0, 1]; NaN is taken as 0).
    #[inline]
    pub fn mixed_toughness(&self, f: T) -> T {
        let f = f.max(T::ZERO).min(T::ONE);
        let norm = p_norm((T::ONE - f) * self.inv_g1, f * self.inv_gs, self.params.exponent);
        T::ONE / norm
    }

    /// The largest mixed toughness over all shear shares,
    /// `max_f G(f) = (G1c^q + Gsc^q)^(1/q)` with `1/gamma + 1/q = 1`
    /// (`max(G1c, Gsc)` for `gamma = 1`, `sqrt(G1c^2 + Gsc^2)` for
    /// `gamma = 2`): the bound on the energy a facet can dissipate.
    pub fn max_toughness(&self) -> T {
        self.max_toughness
    }

    /// Extrinsic law (docs/theory.md#extrinsic-law): the final effective
    /// opening `d_c(f) = 2 G(f)/s` (mm) of a facet of normal strength
    /// `strength` (MPa) at shear share `f`.
    #[inline]
    pub fn final_opening(&self, strength: T, f: T) -> T {
        (T::ONE + T::ONE) * self.mixed_toughness(f) / strength
    }
}
