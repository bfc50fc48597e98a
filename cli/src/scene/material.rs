//! The bulk material (Table 1).

use serde::{Deserialize, Serialize};

use crate::solver::solid::Elastic;

/// Bulk material (Table 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Material {
    /// Young's modulus (MPa).
    pub youngs_modulus: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
    /// Density (tonne/mm^3).
    pub density: f64,
}

impl Default for Material {
    fn default() -> Self {
        let e = Elastic::ALUMINA;
        Material {
            youngs_modulus: e.youngs,
            poisson_ratio: e.poisson,
            density: e.density,
        }
    }
}
