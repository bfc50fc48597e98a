//! The choice of facet-strength model, and the flaw model's parameters
//! (docs/theory.md#flaw-model).

use serde::{Deserialize, Serialize};

/// Where the facet strengths come from (`strength_model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StrengthModel {
    /// Eq. (8): each facet draws from the Weibull law of its area (the
    /// paper's; the default).
    #[default]
    Weibull,
    /// The flaw model: penny cracks of a seeded Poisson process in the
    /// specimen weaken the facets they touch (the `[flaws]` section).
    Flaws,
}

impl StrengthModel {
    /// True for the default (Eq. 8), which the scene's TOML and JSON leave
    /// out so that existing scenes write the same bytes.
    pub fn is_default(&self) -> bool {
        *self == StrengthModel::Weibull
    }
}

/// The flaw model's parameters besides those it shares with the scene
/// (m and sigma_0 from `[weibull]`, E and nu from `[material]`, G1c from
/// `cohesive.normal_toughness`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlawScene {
    /// V0 (mm^3): the volume at which the specimen's Weibull scale is
    /// `weibull.scale`; default 1.875, the paper's specimen.
    pub ref_volume: f64,
    /// sigma_i / sigma_0: the strength of flawless facets (and the
    /// Griffith strength of the smallest flaw) over `weibull.scale`;
    /// default 1.25.
    pub intrinsic_ratio: f64,
}

impl Default for FlawScene {
    fn default() -> Self {
        FlawScene {
            ref_volume: 1.5 * 0.5 * 2.5,
            intrinsic_ratio: 1.25,
        }
    }
}

impl FlawScene {
    /// True for the defaults, which the scene's TOML and JSON leave out.
    pub fn is_default(&self) -> bool {
        *self == FlawScene::default()
    }
}
