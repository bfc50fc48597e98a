//! The specimen's size.

use serde::{Deserialize, Serialize};

/// Specimen size (mm): 1.5 x 0.5 x 2.5 in the paper, load along z.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Specimen {
    /// Along x (mm).
    pub lx: f64,
    /// Along y (mm).
    pub ly: f64,
    /// Along z, the loading direction (mm).
    pub lz: f64,
}

impl Default for Specimen {
    fn default() -> Self {
        Specimen {
            lx: 1.5,
            ly: 0.5,
            lz: 2.5,
        }
    }
}
