//! The cohesive law (Table 1) and where and how its elements are integrated.

use hfdem_kernel::{CohesiveLaw, LawError, LawParams, MixedMode, Softening};
use serde::{Deserialize, Serialize};

use crate::insertion::Region;

/// Integration rule over a cohesive facet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Integration {
    /// Newton-Cotes: one point at each node pair (default: decouples the
    /// node pairs, so the stiff penalty produces no spurious traction
    /// oscillations, and costs 3 law calls with no interpolation).
    #[default]
    Nodal,
    /// 3-point Gauss rule inside the facet.
    Gauss,
}

impl From<Integration> for crate::solver::cohesive::Rule {
    fn from(i: Integration) -> Self {
        match i {
            Integration::Nodal => Self::Nodal,
            Integration::Gauss => Self::Gauss,
        }
    }
}

/// When cohesive elements enter the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Insertion {
    /// Before the run, on every facet of the region, with the intrinsic
    /// law (the paper's model; default).
    #[default]
    Intrinsic,
    /// During the run: the specimen starts conforming, and a facet of the
    /// region gets an element with the extrinsic law in the step its
    /// traction reaches its strength (docs/theory.md#extrinsic-insertion).
    Extrinsic,
}

/// The law of the facets extrinsic insertion inserts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InsertedLaw {
    /// The kernel's extrinsic law: no elastic branch, the traction starts
    /// at the facet's strength (default; docs/theory.md#extrinsic-law).
    #[default]
    Rigid,
    /// The paper's intrinsic law (Eqs. 1-6) with each element's opening
    /// shifted by its insertion traction over the penalty, so that it
    /// starts on its elastic branch at that traction: its stiffness never
    /// exceeds the penalty, at the price of an energy `t^2/(2 K)` per unit
    /// area brought in at insertion (docs/theory.md#shifted-insertion).
    Shifted,
}

impl From<InsertedLaw> for crate::solver::extrinsic::InsertedLaw {
    fn from(l: InsertedLaw) -> Self {
        match l {
            InsertedLaw::Rigid => Self::Rigid,
            InsertedLaw::Shifted => Self::Shifted,
        }
    }
}

/// The penalty stiffnesses of the cohesive elements (`cohesive.penalty`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PenaltyModel {
    /// Every element has `normal_stiffness` and `shear_stiffness` (Table
    /// 1; default).
    #[default]
    Table,
    /// Size-scaled: an element of height `h` (the mean of its two tets'
    /// heights over it, `3 V / A`) has `K1 = penalty_alpha E / h` and
    /// `K2 = K1 shear_stiffness / normal_stiffness`, so the compliance it
    /// adds per unit length does not grow as the mesh is refined
    /// (docs/theory.md#size-scaled-penalty). Intrinsic insertion only.
    Scaled,
}

impl PenaltyModel {
    fn is_table(&self) -> bool {
        *self == PenaltyModel::Table
    }
}

/// Default `cohesive.penalty_alpha`: see docs/theory.md#size-scaled-penalty.
pub const PENALTY_ALPHA: f64 = 50.0;

fn is_default_alpha(a: &f64) -> bool {
    *a == PENALTY_ALPHA
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// Softening branch, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SofteningScene {
    /// Energy-consistent linear softening (default).
    #[default]
    Linear,
    /// Eq. (2) as printed (dissipates 6.69 G1c with Table 1; comparison only).
    PrintedEq2,
}

/// Mixed-mode criterion, by name (docs/theory.md#mixed-mode-criteria).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MixedModeScene {
    /// The power law of Eq. (5), exponent gamma (default, the paper's).
    #[default]
    PowerLaw,
    /// Benzeggagh-Kenane, exponent eta (intrinsic insertion only).
    BenzeggaghKenane,
}

impl MixedModeScene {
    fn is_power_law(&self) -> bool {
        *self == MixedModeScene::PowerLaw
    }
}

/// Cohesive law and elements.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CohesiveScene {
    /// K1 (N/mm^3).
    pub normal_stiffness: f64,
    /// K2 = K3 (N/mm^3).
    pub shear_stiffness: f64,
    /// sigma_0 of the law, the reference normal strength (MPa). It sets
    /// no facet's strength: each facet's normal strength is its Eq. (8)
    /// sample, whose scale is the other sigma_0, `weibull.scale`. This
    /// value fixes, with `shear_strength`, the ratio tau_0/sigma_0 that
    /// gives a facet of normal strength `s` its shear strength
    /// `s tau_0/sigma_0`, and the law must not snap back at it
    /// ([`Scene::validate`](super::Scene::validate)). Changing it alone changes every facet's shear
    /// strength, not its normal strength. Table 1: 440 MPa, like
    /// `weibull.scale`.
    pub normal_strength: f64,
    /// tau_0 of the law, the reference shear strength (MPa): the shear
    /// strength of a facet whose normal strength is `normal_strength`.
    /// Only the ratio tau_0/sigma_0 matters: a facet of Eq. (8) normal
    /// strength `s` has shear strength `s tau_0/sigma_0`.
    pub shear_strength: f64,
    /// G1c (N/mm).
    pub normal_toughness: f64,
    /// G_shear_c (N/mm).
    pub shear_toughness: f64,
    /// Exponent of the mixed-mode criterion: gamma of the Eq. (5) power
    /// law (>= 1) or eta of Benzeggagh-Kenane (> 0).
    pub exponent: f64,
    /// `"power_law"` (default, Eq. 5) or `"benzeggagh_kenane"`.
    #[serde(skip_serializing_if = "MixedModeScene::is_power_law")]
    pub mixed_mode: MixedModeScene,
    /// Softening branch.
    pub softening: SofteningScene,
    /// Facet integration rule.
    pub integration: Integration,
    /// Where cohesive elements are inserted (with extrinsic insertion:
    /// the facets that may crack).
    pub region: Region,
    /// `"intrinsic"` (default) or `"extrinsic"`.
    pub insertion: Insertion,
    /// With extrinsic insertion, the law of the inserted facets:
    /// `"rigid"` (default) or `"shifted"`.
    pub inserted_law: InsertedLaw,
    /// `"table"` (default: `normal_stiffness`, `shear_stiffness`) or
    /// `"scaled"` (`K1 = penalty_alpha E / h` per element).
    #[serde(skip_serializing_if = "PenaltyModel::is_table")]
    pub penalty: PenaltyModel,
    /// alpha of the scaled penalty `K1 = alpha E / h` (dimensionless,
    /// used with `penalty = "scaled"`).
    #[serde(skip_serializing_if = "is_default_alpha")]
    pub penalty_alpha: f64,
    /// mu of the pressure-dependent (Mohr-Coulomb) shear onset: a closed
    /// facet under contact pressure p has shear strength tau_s + mu p, its
    /// shear law stretched to match (docs/theory.md#pressure-dependent-shear-onset).
    /// 0 (default): the paper's law. Intrinsic insertion only.
    #[serde(skip_serializing_if = "is_zero")]
    pub shear_friction: f64,
}

impl Default for CohesiveScene {
    fn default() -> Self {
        let p = LawParams::PAPER;
        CohesiveScene {
            normal_stiffness: p.normal_stiffness,
            shear_stiffness: p.shear_stiffness,
            normal_strength: p.normal_strength,
            shear_strength: p.shear_strength,
            normal_toughness: p.normal_toughness,
            shear_toughness: p.shear_toughness,
            exponent: p.exponent,
            mixed_mode: MixedModeScene::PowerLaw,
            softening: SofteningScene::Linear,
            integration: Integration::Nodal,
            region: Region::All,
            insertion: Insertion::Intrinsic,
            inserted_law: InsertedLaw::Rigid,
            penalty: PenaltyModel::Table,
            penalty_alpha: PENALTY_ALPHA,
            shear_friction: 0.0,
        }
    }
}

impl CohesiveScene {
    /// The kernel's parameters.
    pub fn params(&self) -> LawParams<f64> {
        LawParams {
            normal_stiffness: self.normal_stiffness,
            shear_stiffness: self.shear_stiffness,
            normal_strength: self.normal_strength,
            shear_strength: self.shear_strength,
            normal_toughness: self.normal_toughness,
            shear_toughness: self.shear_toughness,
            exponent: self.exponent,
            mixed_mode: match self.mixed_mode {
                MixedModeScene::PowerLaw => MixedMode::PowerLaw,
                MixedModeScene::BenzeggaghKenane => MixedMode::BenzeggaghKenane,
            },
        }
    }

    /// The kernel's law of these parameters, with the shear friction.
    pub fn law(&self) -> Result<CohesiveLaw<f64>, LawError> {
        CohesiveLaw::new(self.params(), self.softening())?.with_shear_friction(self.shear_friction)
    }

    /// The kernel's softening.
    pub fn softening(&self) -> Softening {
        match self.softening {
            SofteningScene::Linear => Softening::Linear,
            SofteningScene::PrintedEq2 => Softening::PrintedEq2,
        }
    }
}
