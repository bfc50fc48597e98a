//! Scenes: everything a run needs, as TOML with the paper's values as
//! defaults (Tables 1 and 2, Section 3.1). `Scene::default()` is the
//! built-in default scene: the paper's specimen, Case 1 mesh, v0 = 1 mm/s,
//! seed 1.
//!
//! Unknown fields are errors naming the field and line (serde
//! `deny_unknown_fields`); impossible values are errors naming the field
//! ([`Scene::validate`]).
//!
//! One file per part: the sections (`precision.rs`, `specimen.rs`,
//! `mesh.rs`, `material.rs`, `cohesive.rs`, `weibull.rs`, `flaws.rs`, `loading.rs`,
//! `time.rs`, `output.rs`), each with its defaults; `validation.rs` (the
//! value checks) and `toml_file.rs` (parsing and reading).

mod cohesive;
mod disk;
mod flaws;
mod loading;
mod material;
mod mesh;
mod output;
mod precision;
mod specimen;
mod time;
mod toml_file;
mod validation;
mod weibull;

use serde::{Deserialize, Serialize};

pub use cohesive::{
    CohesiveScene, InsertedLaw, Insertion, Integration, MixedModeScene, PenaltyModel, SofteningScene,
};
pub use disk::{DiskScene, Jaw};
pub use flaws::{FlawScene, StrengthModel};
pub use loading::{Ends, InitialVelocity, Loading};
pub use material::Material;
pub use mesh::MeshScene;
pub use output::{CheckpointEvery, OutputScene};
pub use precision::Precision;
pub use specimen::Specimen;
pub use time::{StepRule, TimeScene};
pub use weibull::WeibullScene;

use crate::solver::solid::Elastic;

/// A complete scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// Seed of the facet strengths (and of the box mesher unless `mesh.seed` is set).
    pub seed: u64,
    /// Worker threads (0: all cores). Results do not depend on it.
    pub threads: usize,
    /// Scalar type of the explicit loop's element arithmetic: `"f64"`
    /// (default) or `"f32"`.
    pub precision: Precision,
    /// Where the facet strengths come from: `"weibull"` (Eq. 8, the
    /// default) or `"flaws"` (the flaw model, docs/theory.md#flaw-model).
    /// Left out of the written scene when it is the default.
    #[serde(skip_serializing_if = "StrengthModel::is_default")]
    pub strength_model: StrengthModel,
    /// Specimen size.
    pub specimen: Specimen,
    /// Mesh source.
    pub mesh: MeshScene,
    /// Bulk material (Table 1).
    pub material: Material,
    /// Cohesive law (Table 1, shear defaults of docs/theory.md).
    pub cohesive: CohesiveScene,
    /// Facet strengths, Eq. (8) (Table 1).
    pub weibull: WeibullScene,
    /// The flaw model's parameters (used with `strength_model = "flaws"`);
    /// left out of the written scene when they are the defaults.
    #[serde(skip_serializing_if = "FlawScene::is_default")]
    pub flaws: FlawScene,
    /// Loading and stopping.
    pub loading: Loading,
    /// Time step.
    pub time: TimeScene,
    /// Outputs.
    pub output: OutputScene,
    /// The Brazilian disk test (`[disk]`): present, the scene is a disk
    /// scene (docs/theory.md#brazilian-disk); absent (the default), the
    /// direct tension test. Left out of a tension scene's TOML.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub disk: Option<DiskScene>,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            seed: 1,
            threads: 0,
            precision: Precision::F64,
            specimen: Specimen::default(),
            mesh: MeshScene::default(),
            material: Material::default(),
            cohesive: CohesiveScene::default(),
            weibull: WeibullScene::default(),
            strength_model: StrengthModel::default(),
            flaws: FlawScene::default(),
            loading: Loading::default(),
            time: TimeScene::default(),
            output: OutputScene::default(),
            disk: None,
        }
    }
}

/// `cohesive.shear_friction` of the default disk scene (above 1/sqrt(3),
/// docs/theory.md#pressure-dependent-shear-onset).
pub const DISK_SHEAR_FRICTION: f64 = 0.6;

/// The default disk's cohesive slab, |z| <= this x R.
pub const DISK_COHESIVE_SLAB: f64 = 0.8;

impl Scene {
    /// The built-in default disk scene (`hfdem run --disk`): the default
    /// scene's material, law and strengths on the default `[disk]`
    /// (D = 4 mm, t = 2 mm, h = D / 16, v0 = 100 mm/s), stopping when
    /// the load has fallen to half its peak (`loading.stop_fraction =
    /// 0.5`), results in `out-disk`.
    pub fn default_disk() -> Self {
        let disk = DiskScene::default();
        let mut s = Scene {
            disk: Some(disk),
            ..Scene::default()
        };
        s.output.dir = "out-disk".into();
        // The paper's law breaks a disk in shear, at the contact and at the
        // centre (docs/theory.md#pressure-dependent-shear-onset): tau_0 =
        // 2 sigma_0 and the Mohr-Coulomb onset with mu = 0.6 let the
        // centre split in tension, and the tets under the platens (|z| >
        // 0.8 R, where the platens load single rim nodes) stay elastic, as
        // bearing strips or curved jaws spread the load in the test.
        s.cohesive.shear_strength = 2.0 * s.cohesive.normal_strength;
        s.cohesive.shear_friction = DISK_SHEAR_FRICTION;
        let r = 0.5 * disk.diameter;
        s.cohesive.region = crate::insertion::Region::Slab {
            axis: 2,
            lo: -DISK_COHESIVE_SLAB * r,
            hi: DISK_COHESIVE_SLAB * r,
        };
        // The split halves stay pressed by the platens: the load falls
        // to about half its peak once the disk has split, not to 5 %.
        s.loading.stop_fraction = 0.5;
        s
    }

    /// The onset strain sigma_0/E with sigma_0 the Eq. (8) scale
    /// (`weibull.scale`): the strain at which a facet of the characteristic
    /// strength starts to soften under uniaxial stress, the unit of the
    /// output spacing (`output.rows_per_onset_strain`, `output.snapshots`),
    /// of the ramps of `hfdem study pareto` and of the progress bar of
    /// `hfdem run`. The law's `cohesive.normal_strength` sets no facet's
    /// strength and is not used here.
    pub fn onset_strain(&self) -> f64 {
        self.weibull.scale / self.material.youngs_modulus
    }

    /// The flaw model's parameters (docs/theory.md#flaw-model): m and
    /// sigma_0 from `[weibull]`, V0 and sigma_i/sigma_0 from `[flaws]`,
    /// K_IC = sqrt(E G1c/(1 - nu^2)) from `[material]` and
    /// `cohesive.normal_toughness`. Not validated (see [`Scene::validate`]).
    pub fn flaw_params(&self) -> crate::flaws::FlawParams {
        crate::flaws::FlawParams {
            modulus: self.weibull.modulus,
            scale: self.weibull.scale,
            ref_volume: self.flaws.ref_volume,
            intrinsic_strength: self.flaws.intrinsic_ratio * self.weibull.scale,
            toughness: crate::flaws::FlawParams::toughness_of(
                self.material.youngs_modulus,
                self.material.poisson_ratio,
                self.cohesive.normal_toughness,
            ),
        }
    }

    /// The elastic material as the model sees it: the density is
    /// `material.density x time.mass_scaling`.
    pub fn elastic(&self) -> Elastic {
        Elastic {
            youngs: self.material.youngs_modulus,
            poisson: self.material.poisson_ratio,
            density: self.material.density * self.time.mass_scaling,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn onset_strain_reads_weibull_scale_works() {
        let mut s = Scene::default();
        assert_eq!(s.onset_strain(), 440.0 / s.material.youngs_modulus);
        s.cohesive.normal_strength = 300.0;
        assert_eq!(s.onset_strain(), 440.0 / s.material.youngs_modulus);
        s.weibull.scale = 400.0;
        assert_eq!(s.onset_strain(), 400.0 / s.material.youngs_modulus);
    }
}
