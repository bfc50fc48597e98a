//! The facet strengths' Weibull distribution, Eq. (8) (Table 1).

use hfdem_kernel::WeibullParams;
use serde::{Deserialize, Serialize};

/// Eq. (8) parameters (Table 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WeibullScene {
    /// m0.
    pub modulus: f64,
    /// sigma_0 of Eq. (8), the Weibull characteristic strength (MPa): the
    /// scale of every facet's normal strength (a facet of area A draws
    /// about `scale (A/A0)^(-1/m_a)`), and the stress of the onset strain
    /// [`Scene::onset_strain`](super::Scene::onset_strain). Not `cohesive.normal_strength`, the law's
    /// reference strength, which sets no facet's strength.
    pub scale: f64,
    /// A0 (mm^2).
    pub ref_area: f64,
    /// m_a (paper -11; weakest link +m0).
    pub area_modulus: f64,
}

impl Default for WeibullScene {
    fn default() -> Self {
        let p = WeibullParams::PAPER;
        WeibullScene {
            modulus: p.modulus,
            scale: p.scale,
            ref_area: p.ref_area,
            area_modulus: p.area_modulus,
        }
    }
}

impl WeibullScene {
    /// The kernel's parameters.
    pub fn params(&self) -> WeibullParams<f64> {
        WeibullParams {
            modulus: self.modulus,
            scale: self.scale,
            ref_area: self.ref_area,
            area_modulus: self.area_modulus,
        }
    }
}
