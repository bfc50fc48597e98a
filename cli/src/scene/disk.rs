//! The Brazilian disk test (`[disk]`, issue 20): a disk of diameter D and
//! thickness t pressed along a diameter between two rigid flat platens
//! (docs/theory.md#brazilian-disk). Its presence makes a scene a disk
//! scene (`hfdem run --disk` runs the built-in one); the material, the
//! cohesive law, the Weibull strengths (Eq. 8), the insertion and the time
//! step are the tension scene's.

use serde::{Deserialize, Serialize};

/// The disk, its mesh size and its platens.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiskScene {
    /// Diameter D (mm); the disk's axis is y, the loaded diameter z.
    pub diameter: f64,
    /// Thickness t along y (mm).
    pub thickness: f64,
    /// Point spacing of the disk mesher (mm); none: D / 16.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub h: Option<f64>,
    /// The platens' closing speed v0 (mm/s): each moves towards the
    /// centre at v0 / 2.
    pub velocity: f64,
    /// Coulomb friction coefficient between platen and disk.
    pub friction: f64,
    /// The platens' penalty factor alpha: a rim node of tributary area A
    /// gets the normal penalty k = alpha E A / h (N/mm).
    pub stiffness_alpha: f64,
    /// The stick penalty over the normal one, k_t / k.
    pub tangent_ratio: f64,
    /// Half-angle of the loading arc (degrees): the rim nodes within it of
    /// a pole (z = +-R) are the ones its platen may touch.
    pub loading_arc_deg: f64,
    /// The platens' face: `"flat"` (default; it first touches the rim
    /// node farthest out, and the contact grows with the load) or
    /// `"conforming"` (a jaw shaped to the rim over the loading arc: every
    /// node of the arc touches from the start, so the load is spread over
    /// the arc as curved jaws spread it).
    #[serde(skip_serializing_if = "Jaw::is_flat")]
    pub jaw: Jaw,
}

/// The shape of a disk platen's face (see [`DiskScene::jaw`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Jaw {
    /// A flat platen.
    #[default]
    Flat,
    /// A jaw conforming to the rim over the loading arc.
    Conforming,
}

impl Jaw {
    fn is_flat(&self) -> bool {
        *self == Jaw::Flat
    }
}

impl Default for DiskScene {
    fn default() -> Self {
        DiskScene {
            diameter: 4.0,
            thickness: 2.0,
            h: None,
            velocity: 100.0,
            friction: 0.1,
            stiffness_alpha: 1.0,
            tangent_ratio: 0.5,
            loading_arc_deg: 15.0,
            jaw: Jaw::Flat,
        }
    }
}

impl DiskScene {
    /// The mesher's spacing: `h`, or D / 16.
    pub fn spacing(&self) -> f64 {
        self.h.unwrap_or(self.diameter / 16.0)
    }
}
