//! Where the mesh comes from: a Table 2 case, a target size, or a Gmsh file.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// Where the mesh comes from: a Table 2 case, a target size, or a Gmsh file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshScene {
    /// Table 2 case 1..4 (ignored when `h` or `file` is set).
    pub case: u8,
    /// Target size of the box mesher (mm); overrides `case`.
    pub h: Option<f64>,
    /// Gmsh file (MSH 4.1 or 2.2); overrides `case` and `h`. The specimen
    /// size is then read from the mesh's bounding box.
    pub file: Option<PathBuf>,
    /// Cubes split into tets instead of the unstructured mesh.
    pub structured: bool,
    /// Seed of the box mesher (default: the scene seed).
    pub seed: Option<u64>,
}

impl Default for MeshScene {
    fn default() -> Self {
        MeshScene {
            case: 1,
            h: None,
            file: None,
            structured: false,
            seed: None,
        }
    }
}
