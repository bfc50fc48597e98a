//! The named parameters of the cohesive law and their validation errors.

use crate::real::Real;

// For the doc links.
#[cfg(doc)]
use super::CohesiveLaw;

/// Why a set of cohesive-law parameters was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawError {
    /// `normal_stiffness` (K1, N/mm^3) must be finite and > 0.
    NormalStiffness,
    /// `shear_stiffness` (K2 = K3, N/mm^3) must be finite and > 0.
    ShearStiffness,
    /// `normal_strength` (sigma_0, MPa) must be finite and > 0.
    NormalStrength,
    /// `shear_strength` (tau_0, MPa) must be finite and > 0.
    ShearStrength,
    /// `normal_toughness` (G1c, N/mm) must be finite and > 0.
    NormalToughness,
    /// `shear_toughness` (G_shear_c, N/mm) must be finite and > 0.
    ShearToughness,
    /// `exponent` must be finite and >= 1 (gamma of the Eq. 5 power law)
    /// or finite and > 0 (eta of Benzeggagh-Kenane).
    Exponent,
    /// The law does not support this mixed-mode criterion (the extrinsic
    /// law has the power law of Eq. 5 only).
    MixedMode,
    /// The parameters are individually valid but their ratios are not
    /// representable: `K/G` and `sigma_0/K` must be normal floats and the
    /// ratio of the shear to the normal onset opening within
    /// [`MIN_MODE_RATIO`, 1/`MIN_MODE_RATIO`].
    Range,
    /// The final opening would not exceed the onset opening (a snap-back
    /// law): `2 G1c K1 <= sigma_0^2 (1 + MIN_SOFTENING)` or the same in shear.
    SnapBack,
    /// `shear_friction` (mu of the pressure-dependent shear onset) must be
    /// finite and >= 0.
    ShearFriction,
}

impl core::fmt::Display for LawError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            LawError::NormalStiffness => "`normal_stiffness` (K1, N/mm^3) must be finite and positive",
            LawError::ShearStiffness => "`shear_stiffness` (K2 = K3, N/mm^3) must be finite and positive",
            LawError::NormalStrength => "`normal_strength` (sigma_0, MPa) must be finite and positive",
            LawError::ShearStrength => "`shear_strength` (tau_0, MPa) must be finite and positive",
            LawError::NormalToughness => "`normal_toughness` (G1c, N/mm) must be finite and positive",
            LawError::ShearToughness => "`shear_toughness` (G_shear_c, N/mm) must be finite and positive",
            LawError::Exponent => {
                "`exponent` must be finite and at least 1 (gamma of the Eq. 5 power law) or finite and positive (eta of Benzeggagh-Kenane)"
            }
            LawError::MixedMode => {
                "`mixed_mode`: the extrinsic law supports the power law of Eq. 5 only, not Benzeggagh-Kenane"
            }
            LawError::Range => {
                "parameter ratios out of range: K/G and sigma_0/K must be normal numbers and (tau_0/K2)/(sigma_0/K1) within 1e-6..1e6"
            }
            LawError::SnapBack => {
                "final opening not larger than onset opening (snap-back): need 2 G1c K1 > sigma_0^2 and 2 G_shear_c K2 > tau_0^2"
            }
            LawError::ShearFriction => "`shear_friction` (mu of the pressure-dependent shear onset) must be finite and non-negative",
        })
    }
}

impl core::error::Error for LawError {}

/// Relative margin by which the final opening must exceed the onset opening
/// in every mode: `delta_c >= (1 + MIN_SOFTENING) delta_m^0`. Keeps the
/// softening slope finite in `f32` as well as `f64`.
pub const MIN_SOFTENING: f64 = 1e-3;

/// Smallest admissible ratio between the shear and the normal onset
/// openings (and its inverse the largest).
pub const MIN_MODE_RATIO: f64 = 1e-6;

/// Smallest admissible facet strength, as a fraction of
/// [`CohesiveLaw::strength_limit`]; keeps the onset openings normal floats.
pub const MIN_STRENGTH_FRACTION: f64 = 1e-9;

/// The mixed-mode fracture criterion that gives the toughness of a mode
/// mix, and with it the final opening (docs/theory.md#mixed-mode-criteria).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MixedMode {
    /// Eq. (5), the power law: `(G1/G1c)^gamma + (Gs/Gsc)^gamma = 1`
    /// (the paper's, gamma = [`LawParams::exponent`] >= 1).
    #[default]
    PowerLaw,
    /// Benzeggagh-Kenane (1996): `Gc = G1c + (Gsc - G1c) B^eta` with the
    /// shear fraction of the energy `B = Gs/(G1 + Gs)` and eta =
    /// [`LawParams::exponent`] > 0.
    BenzeggaghKenane,
}

/// Named parameters of the cohesive law (Eqs. 1-5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawParams<T> {
    /// K1, normal penalty stiffness (N/mm^3).
    pub normal_stiffness: T,
    /// K2 = K3, shear penalty stiffness (N/mm^3).
    pub shear_stiffness: T,
    /// sigma_0 = sigma_1^0, the law's reference normal strength (MPa).
    ///
    /// No point is integrated at it: every point carries its own normal
    /// strength `s` (in hfdem the facet's Eq. (8) sample, whose scale is
    /// the other sigma_0, [`crate::WeibullParams::scale`]; in the C ABI the
    /// `strength` array). The law uses this value only
    ///
    /// - for the ratio tau_0/sigma_0 ([`Self::shear_to_normal_strength`])
    ///   that gives a point of normal strength `s` its shear strength
    ///   `s tau_0/sigma_0`, and through it for the shear bound of
    ///   [`CohesiveLaw::strength_limit`];
    /// - in [`CohesiveLaw::new`], which rejects a law that would snap back
    ///   at this strength.
    ///
    /// A host code may use it as the strength of points that have none
    /// (the Abaqus VUMAT shim does, for state 7 = 0). Table 1 gives it the
    /// value of the Eq. (8) sigma_0, 440 MPa, and [`LawParams::PAPER`]
    /// keeps them equal; nothing else ties the two.
    pub normal_strength: T,
    /// tau_0 = tau_1^0 = tau_2^0, the law's reference shear strength
    /// (MPa): the shear strength of a point whose normal strength is
    /// [`Self::normal_strength`]. Only the ratio tau_0/sigma_0 enters the
    /// law: a point of normal strength `s` has shear strength
    /// `s tau_0/sigma_0`.
    pub shear_strength: T,
    /// G1c, mode I fracture energy (N/mm).
    pub normal_toughness: T,
    /// G_shear_c = G2c = G3c, shear fracture energy (N/mm).
    pub shear_toughness: T,
    /// The exponent of the mixed-mode criterion: gamma of the Eq. (5)
    /// power law (>= 1) or eta of Benzeggagh-Kenane (> 0).
    pub exponent: T,
    /// The mixed-mode criterion (the paper's: the power law of Eq. 5).
    pub mixed_mode: MixedMode,
}

impl LawParams<f64> {
    /// Table 1 of the paper, with the shear defaults of docs/theory.md#material-table-1-and-shear-defaults
    /// (K2 = K1, tau_0 = sigma_0, G_shear_c = G1c, gamma = 2).
    pub const PAPER: Self = LawParams {
        normal_stiffness: 4.6e7,
        shear_stiffness: 4.6e7,
        normal_strength: 440.0,
        shear_strength: 440.0,
        normal_toughness: 0.04,
        shear_toughness: 0.04,
        exponent: 2.0,
        mixed_mode: MixedMode::PowerLaw,
    };
}

impl<T: Real> LawParams<T> {
    /// tau_0/sigma_0: a point of normal strength `s` has shear strength
    /// `s` times this ratio. The only way [`Self::normal_strength`] and
    /// [`Self::shear_strength`] enter the integration of a point.
    #[inline]
    pub fn shear_to_normal_strength(&self) -> T {
        self.shear_strength / self.normal_strength
    }
}

impl LawParams<f64> {
    /// Converts to another scalar type (rounding to nearest).
    pub fn cast<T: Real>(&self) -> LawParams<T> {
        LawParams {
            normal_stiffness: T::from_f64(self.normal_stiffness),
            shear_stiffness: T::from_f64(self.shear_stiffness),
            normal_strength: T::from_f64(self.normal_strength),
            shear_strength: T::from_f64(self.shear_strength),
            normal_toughness: T::from_f64(self.normal_toughness),
            shear_toughness: T::from_f64(self.shear_toughness),
            exponent: T::from_f64(self.exponent),
            mixed_mode: self.mixed_mode,
        }
    }
}
