//! Weibull facet strengths, Eq. (8) of the paper.
//!
//! Each cohesive facet of area `A` draws its normal strength from the
//! microscopic facet-strength distribution
//!
//! ```text
//! F(s) = 1 - exp( -(A/A0)^(m0/ma) (s/s0)^m0 )                       (CDF)
//! f(s) = (m0/s0) (A/A0)^(m0/ma) (s/s0)^(m0-1) exp(-(A/A0)^(m0/ma) (s/s0)^m0)
//! ```
//!
//! Eq. (8) as printed has `exp[+...]`; a density needs `exp[-...]`
//! (docs/theory.md#eq-8-facet-strengths). With the paper's `ma = -11` larger facets are *stronger*;
//! weakest-link scaling is `ma = +m0`. Both are just values of `ma`.
//!
//! Parameters are named, never positional ([`WeibullParams`]).

use crate::real::Real;
use rand_chacha::ChaCha12Rng;
use rand_core::{Rng, SeedableRng};

/// Why a set of Weibull parameters or a facet area was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrengthError {
    /// `modulus` (m0) must be finite and > 0.
    Modulus,
    /// `scale` (sigma_0) must be finite and > 0.
    Scale,
    /// `ref_area` (A0) must be finite and > 0.
    RefArea,
    /// `area_modulus` (m_a) must be finite and non-zero.
    AreaModulus,
    /// A facet area must be finite and > 0.
    Area,
    /// The output slice is shorter than the input slice.
    Length,
    /// The parameters and area give a strength that is not a positive
    /// finite `f64` (e.g. `sigma_0 (A/A0)^(-1/m_a)` overflows).
    Range,
}

impl core::fmt::Display for StrengthError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            StrengthError::Modulus => "`modulus` (m0) must be finite and positive",
            StrengthError::Scale => "`scale` (sigma_0, MPa) must be finite and positive",
            StrengthError::RefArea => "`ref_area` (A0, mm^2) must be finite and positive",
            StrengthError::AreaModulus => "`area_modulus` (m_a) must be finite and non-zero",
            StrengthError::Area => "facet area (mm^2) must be finite and positive",
            StrengthError::Length => "output slice shorter than the facet areas",
            StrengthError::Range => {
                "facet strength not representable: sigma_0 (A/A0)^(-1/m_a) or a sample overflows"
            }
        })
    }
}

impl core::error::Error for StrengthError {}

/// The named parameters of Eq. (8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeibullParams<T> {
    /// Weibull modulus of the strength distribution, m0 (Table 1: 11).
    pub modulus: T,
    /// sigma_0 of Eq. (8), the Weibull characteristic strength in MPa
    /// (Table 1: 440): the scale of every facet's strength. A facet of
    /// area `A` has the scale `sigma_0 (A/A0)^(-1/m_a)`
    /// ([`Weibull::facet_scale`]) and its normal strength is a sample of
    /// Eq. (8) about it. Not the law's sigma_0,
    /// [`crate::LawParams::normal_strength`], a reference strength that
    /// sets no facet's strength (it fixes the shear-to-normal strength
    /// ratio); Table 1 gives both 440 MPa.
    pub scale: T,
    /// Characteristic area A0 in mm^2 (Table 1: 0.013).
    pub ref_area: T,
    /// Weibull modulus of the effective-area modification, m_a (Table 1: -11).
    pub area_modulus: T,
}

impl WeibullParams<f64> {
    /// Table 1 of the paper: m0 = 11, sigma_0 = 440 MPa, A0 = 0.013 mm^2, m_a = -11.
    pub const PAPER: Self = WeibullParams {
        modulus: 11.0,
        scale: 440.0,
        ref_area: 0.013,
        area_modulus: -11.0,
    };
}

/// A validated Eq. (8) distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weibull<T> {
    params: WeibullParams<T>,
    inv_modulus: T,
    /// -1/m_a: the exponent of A/A0 in the strength scale.
    area_exponent: T,
    /// ln sigma_0, computed once.
    ln_scale: f64,
}

/// Converts 64 random bits to a uniform number in the open interval (0, 1).
#[inline(always)]
fn open_unit(bits: u64) -> f64 {
    // 53 significant bits, centred in their cell: never 0, never 1.
    ((bits >> 11) as f64 + 0.5) * (1.0 / 9_007_199_254_740_992.0)
}

impl<T: Real> Weibull<T> {
    /// Validates the parameters of Eq. (8): m0 > 0, sigma_0 > 0, A0 > 0 and
    /// m_a != 0, all finite.
    pub fn new(params: WeibullParams<T>) -> Result<Self, StrengthError> {
        let positive = |x: T| x.is_finite() && x > T::ZERO;
        if !positive(params.modulus) {
            return Err(StrengthError::Modulus);
        }
        if !positive(params.scale) {
            return Err(StrengthError::Scale);
        }
        if !positive(params.ref_area) {
            return Err(StrengthError::RefArea);
        }
        if !params.area_modulus.is_finite() || params.area_modulus == T::ZERO {
            return Err(StrengthError::AreaModulus);
        }
        Ok(Weibull {
            params,
            inv_modulus: T::ONE / params.modulus,
            area_exponent: -T::ONE / params.area_modulus,
            ln_scale: libm::log(params.scale.to_f64()),
        })
    }

    /// The parameters this distribution was built from.
    pub fn params(&self) -> WeibullParams<T> {
        self.params
    }

    fn check_area(area: T) -> Result<(), StrengthError> {
        if area.is_finite() && area > T::ZERO {
            Ok(())
        } else {
            Err(StrengthError::Area)
        }
    }

    /// The effective scale of a facet of area `A`: the strength at which
    /// `F = 1 - 1/e`, `sigma_0 (A/A0)^(-1/m_a)` (from Eq. 8).
    pub fn facet_scale(&self, area: T) -> Result<T, StrengthError> {
        let s = T::from_f64(libm::exp(self.log_scale(area)?));
        if s.is_finite() && s > T::ZERO {
            Ok(s)
        } else {
            Err(StrengthError::Range)
        }
    }

    /// `ln` of the facet scale, `ln sigma_0 - ln(A/A0)/m_a`: finite for
    /// every valid area, so the CDF and density below never overflow.
    fn log_scale(&self, area: T) -> Result<f64, StrengthError> {
        Self::check_area(area)?;
        let p = &self.params;
        let log_area = libm::log(area.to_f64() / p.ref_area.to_f64());
        Ok(self.ln_scale + self.area_exponent.to_f64() * log_area)
    }

    /// The Weibull cumulative hazard `H = (A/A0)^(m0/ma) (s/s0)^m0` of Eq. (8).
    fn hazard(&self, sigma: T, area: T) -> Result<f64, StrengthError> {
        let log_scale = self.log_scale(area)?;
        Ok(libm::exp(
            self.params.modulus.to_f64() * (libm::log(sigma.to_f64()) - log_scale),
        ))
    }

    /// Eq. (8) cumulative distribution with the sign fixed:
    /// `F(s) = 1 - exp(-(A/A0)^(m0/ma) (s/s0)^m0)`; 0 for `s <= 0`.
    pub fn strength_cdf(&self, sigma: T, area: T) -> Result<T, StrengthError> {
        Self::check_area(area)?;
        if sigma.partial_cmp(&T::ZERO) != Some(core::cmp::Ordering::Greater) {
            return Ok(T::ZERO);
        }
        let h = self.hazard(sigma, area)?;
        Ok(T::from_f64(-libm::expm1(-h)))
    }

    /// Eq. (8) density with the sign fixed:
    /// `f(s) = (m0/s0) (A/A0)^(m0/ma) (s/s0)^(m0-1) exp(-(A/A0)^(m0/ma) (s/s0)^m0)`,
    /// evaluated as `(m0/s) H exp(-H)`; 0 for `s <= 0`.
    pub fn strength_pdf(&self, sigma: T, area: T) -> Result<T, StrengthError> {
        Self::check_area(area)?;
        if sigma.partial_cmp(&T::ZERO) != Some(core::cmp::Ordering::Greater) {
            return Ok(T::ZERO);
        }
        let h = self.hazard(sigma, area)?;
        let density = self.params.modulus.to_f64() / sigma.to_f64() * h * libm::exp(-h);
        // H = inf gives inf * 0: the density is 0 there.
        Ok(T::from_f64(if density.is_nan() { 0.0 } else { density }))
    }

    /// Eq. (8) inverse transform of a uniform `v = 1 - u` in (0, 1):
    /// `s = s0 ((-ln(1-u)) / (A/A0)^(m0/ma))^(1/m0)`, evaluated as
    /// `s0 exp(-ln(A/A0)/ma + ln(-ln v)/m0)`: three logarithms and one
    /// exponential, no `pow`.
    #[inline]
    fn quantile(&self, area: T, v: f64) -> Result<T, StrengthError> {
        let log_scale = self.log_scale(area)?;
        let log_e = libm::log(-libm::log(v)); // -ln v > 0 for v in (0, 1)
        let s = T::from_f64(libm::exp(log_scale + self.inv_modulus.to_f64() * log_e));
        if s.is_finite() && s > T::ZERO {
            Ok(s)
        } else {
            Err(StrengthError::Range)
        }
    }

    /// Eq. (8): draws one facet strength (MPa) for a facet of area `area`
    /// (mm^2) by inverse transform of one `u64` from `rng`. The result is
    /// finite and positive, or [`StrengthError::Range`].
    pub fn sample_strength<R: Rng + ?Sized>(&self, area: T, rng: &mut R) -> Result<T, StrengthError> {
        self.quantile(area, open_unit(rng.next_u64()))
    }

    /// Eq. (8) for a whole mesh: `out[i]` is the strength of facet
    /// `first + i`, drawn from `u64` number `first + i` of the ChaCha12
    /// stream of `seed`. Facet `k`'s strength therefore depends only on
    /// `(seed, k, area[k])`, never on thread count or the order in which
    /// facets are visited: a caller may split a mesh into chunks freely.
    pub fn facet_strengths(
        &self,
        seed: u64,
        first: u64,
        areas: &[T],
        out: &mut [T],
    ) -> Result<(), StrengthError> {
        if out.len() < areas.len() {
            return Err(StrengthError::Length);
        }
        let mut rng = ChaCha12Rng::seed_from_u64(seed);
        // Each facet consumes one u64 = two 32-bit words of the stream.
        rng.set_word_pos(u128::from(first) * 2);
        for (area, s) in areas.iter().zip(out.iter_mut()) {
            *s = self.quantile(*area, open_unit(rng.next_u64()))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Weibull<f64> {
        Weibull::new(WeibullParams::PAPER).unwrap()
    }

    #[test]
    fn new_fails_for_bad_parameters() {
        let p = WeibullParams::PAPER;
        let bad = [
            (WeibullParams { modulus: 0.0, ..p }, StrengthError::Modulus),
            (WeibullParams { modulus: -1.0, ..p }, StrengthError::Modulus),
            (WeibullParams { scale: f64::NAN, ..p }, StrengthError::Scale),
            (WeibullParams { ref_area: 0.0, ..p }, StrengthError::RefArea),
            (
                WeibullParams {
                    area_modulus: 0.0,
                    ..p
                },
                StrengthError::AreaModulus,
            ),
        ];
        for (params, err) in bad {
            assert_eq!(Weibull::new(params).unwrap_err(), err);
        }
        let w = paper();
        assert_eq!(w.strength_cdf(300.0, 0.0), Err(StrengthError::Area));
        assert_eq!(w.strength_cdf(300.0, -1.0), Err(StrengthError::Area));
    }

    #[test]
    fn cdf_works_for_figure_5_fraction() {
        // docs/theory.md#eq-8-facet-strengths: m0 = 11, A = 0.01268, 350 MPa -> 7.94 %.
        let f = paper().strength_cdf(350.0, 0.01268).unwrap();
        assert!((f - 0.0794).abs() < 5e-4, "{f}");
    }

    #[test]
    fn pdf_is_derivative_of_cdf() {
        let w = paper();
        for s in [200.0, 350.0, 440.0, 520.0] {
            let h = 1e-4;
            let num =
                (w.strength_cdf(s + h, 0.02).unwrap() - w.strength_cdf(s - h, 0.02).unwrap()) / (2.0 * h);
            let pdf = w.strength_pdf(s, 0.02).unwrap();
            assert!(
                (num - pdf).abs() < 1e-7 * pdf.max(1e-12) + 1e-12,
                "{s}: {num} {pdf}"
            );
        }
    }

    #[test]
    fn facet_strengths_do_not_depend_on_chunking() {
        let w = paper();
        let areas: [f64; 7] = [0.01, 0.02, 0.005, 0.03, 0.012, 0.013, 0.04];
        let mut whole = [0.0; 7];
        w.facet_strengths(42, 0, &areas, &mut whole).unwrap();
        let mut parts = [0.0; 7];
        w.facet_strengths(42, 0, &areas[..3], &mut parts[..3]).unwrap();
        w.facet_strengths(42, 3, &areas[3..], &mut parts[3..]).unwrap();
        assert_eq!(whole, parts);
        assert!(whole.iter().all(|s| s.is_finite() && *s > 0.0));
    }
}
