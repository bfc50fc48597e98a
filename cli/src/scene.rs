//! Scenes: everything a run needs, as TOML with the paper's values as
//! defaults (Tables 1 and 2, Section 3.1). `Scene::default()` is the
//! built-in default scene: the paper's specimen, Case 1 mesh, v0 = 1 mm/s,
//! seed 1.
//!
//! Unknown fields are errors naming the field and line (serde
//! `deny_unknown_fields`); impossible values are errors naming the field
//! ([`Scene::validate`]).

use std::path::{Path, PathBuf};

use hfdem_kernel::{LawParams, Softening, WeibullParams};
use serde::{Deserialize, Serialize};

use crate::Error;
use crate::insertion::Region;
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
    /// Loading and stopping.
    pub loading: Loading,
    /// Time step.
    pub time: TimeScene,
    /// Outputs.
    pub output: OutputScene,
}

/// Scalar type of the explicit loop (`precision = "f64"` or `"f32"`).
///
/// With `F32`, everything the loop stores per element and per point is
/// f32, and so is the element arithmetic: tet gradients and volumes,
/// strains, stresses and tet node forces; cohesive reference positions,
/// weights, strengths, fast-path limits and kernel states (damage,
/// largest opening, dissipation); jumps, frames, openings, the point law
/// itself (`CohesiveLaw<f32>`) and tractions; the node force array.
///
/// Always f64: the node displacements and velocities (the accumulators
/// of the central-difference update: a step's increment `dt v`, about
/// 1e-9 mm on the default scene, is a few f32 units in the last place of
/// a top-face displacement of a few 1e-3 mm, and rounds the same way
/// every step: stored in f32, the default run's top-face strain drifted
/// by 1.1 % and its energy balance error grew from 0.08 % to 2.4 %), each
/// cohesive jump `u_B - u_A` and mid-surface position
/// (formed in f64, then rounded), masses, reference node positions, the
/// set-up (mesh, geometry, masses, strengths, time step, all built in
/// f64 and rounded once), and every sum over the model: top and bottom
/// reactions, strain, external work, energies (each element's energy is
/// computed in f32 and summed in f64).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// Double precision throughout (default).
    #[default]
    F64,
    /// Single-precision elements and forces, f64 node state and sums.
    F32,
}

impl Precision {
    /// The scene-file spelling: `"f64"` or `"f32"`.
    pub fn name(&self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }
}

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
    /// ([`Scene::validate`]). Changing it alone changes every facet's shear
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
    /// Exponent gamma of Eq. (5).
    pub exponent: f64,
    /// Softening branch.
    pub softening: SofteningScene,
    /// Facet integration rule.
    pub integration: Integration,
    /// Where cohesive elements are inserted.
    pub region: Region,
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
            softening: SofteningScene::Linear,
            integration: Integration::Nodal,
            region: Region::All,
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
        }
    }

    /// The kernel's softening.
    pub fn softening(&self) -> Softening {
        match self.softening {
            SofteningScene::Linear => Softening::Linear,
            SofteningScene::PrintedEq2 => Softening::PrintedEq2,
        }
    }
}

/// Eq. (8) parameters (Table 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WeibullScene {
    /// m0.
    pub modulus: f64,
    /// sigma_0 of Eq. (8), the Weibull characteristic strength (MPa): the
    /// scale of every facet's normal strength (a facet of area A draws
    /// about `scale (A/A0)^(-1/m_a)`), and the stress of the onset strain
    /// [`Scene::onset_strain`]. Not `cohesive.normal_strength`, the law's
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

/// Loading (Section 3.1) and when to stop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Loading {
    /// Top-face velocity v0 along z (mm/s).
    pub velocity: f64,
    /// Smooth (cosine) ramp of the velocity from 0 over this time (s); 0 = none.
    pub ramp_time: f64,
    /// Adaptive loading: the top moves at this velocity (mm/s) while no
    /// cohesive element is damaged, then slows down to `velocity` along a
    /// cosine over `slow_down_time`; 0 = off (v0 throughout).
    pub fast_velocity: f64,
    /// Duration of the slow-down (s); 0 = two dilatational wave transits
    /// of the specimen height (see `drive::SLOW_DOWN_TRANSITS`).
    pub slow_down_time: f64,
    /// Stop when the stress after the peak falls below this fraction of
    /// the peak (at both faces); 0 = never (run to `end_strain`/`end_time`).
    pub stop_fraction: f64,
    /// Stop at this engineering strain at the latest.
    pub end_strain: f64,
    /// Stop at this time at the latest (s); 0 = no limit.
    pub end_time: f64,
}

impl Default for Loading {
    fn default() -> Self {
        Loading {
            velocity: 1.0,
            ramp_time: 0.0,
            fast_velocity: 0.0,
            slow_down_time: 0.0,
            stop_fraction: 0.05,
            end_strain: 0.01,
            end_time: 0.0,
        }
    }
}

/// How the time step is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StepRule {
    /// `safety x` the critical step 2/omega_max of M^-1 K (penalty included).
    #[default]
    Critical,
    /// The paper's Eq. (9), `alpha l_e / c`, capped at `safety x` the critical step.
    Paper,
}

/// Time step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeScene {
    /// Rule.
    pub rule: StepRule,
    /// Fraction of the critical step (0 < safety <= 1).
    pub safety: f64,
    /// alpha of Eq. (9).
    pub alpha: f64,
    /// Mass scaling: every lumped mass (and so the density the model and
    /// Eq. (9) see) times this factor, which lengthens the critical step
    /// by its square root; 1 = none. Quasi-statically it acts like loading
    /// sqrt(factor) times faster at the same number of steps.
    pub mass_scaling: f64,
}

impl Default for TimeScene {
    fn default() -> Self {
        TimeScene {
            rule: StepRule::Critical,
            safety: 0.9,
            alpha: 0.1,
            mass_scaling: 1.0,
        }
    }
}

/// Outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputScene {
    /// Output folder.
    pub dir: PathBuf,
    /// Rows of `stress_strain.csv` per unit of the onset strain sigma_0/E
    /// ([`Scene::onset_strain`]).
    pub rows_per_onset_strain: usize,
    /// VTU snapshots spread evenly up to the onset strain sigma_0/E
    /// ([`Scene::onset_strain`]), on top of the ones at the peak, just
    /// after failure and at the end.
    pub snapshots: usize,
    /// Write VTU snapshots at all.
    pub vtu: bool,
    /// Write the PNG/SVG stress-strain plot.
    pub plot: bool,
    /// Energy account every this many CSV rows (1 = every row); the
    /// balance is always checked at the snapshots and at the end.
    pub energy_every: usize,
}

impl Default for OutputScene {
    fn default() -> Self {
        OutputScene {
            dir: PathBuf::from("out"),
            rows_per_onset_strain: 400,
            snapshots: 4,
            vtu: true,
            plot: true,
            energy_every: 1,
        }
    }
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
            loading: Loading::default(),
            time: TimeScene::default(),
            output: OutputScene::default(),
        }
    }
}

fn invalid(field: &str, reason: impl Into<String>) -> Error {
    Error::InvalidValue {
        field: field.into(),
        reason: reason.into(),
    }
}

fn positive(field: &str, x: f64) -> Result<(), Error> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{x} must be finite and positive")))
    }
}

impl Scene {
    /// Parses a TOML scene; unknown fields are errors naming the field and line.
    pub fn from_toml(text: &str, path: &Path) -> Result<Self, Error> {
        let scene: Scene = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1)
                .unwrap_or(0);
            Error::SceneFile {
                path: path.to_path_buf(),
                line,
                reason: e.message().to_string(),
            }
        })?;
        scene.validate()?;
        Ok(scene)
    }

    /// Reads a TOML scene file.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_toml(&text, path)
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

    /// The elastic material as the model sees it: the density is
    /// `material.density x time.mass_scaling`.
    pub fn elastic(&self) -> Elastic {
        Elastic {
            youngs: self.material.youngs_modulus,
            poisson: self.material.poisson_ratio,
            density: self.material.density * self.time.mass_scaling,
        }
    }

    /// Rejects impossible values, naming the field.
    pub fn validate(&self) -> Result<(), Error> {
        let s = &self.specimen;
        positive("specimen.lx", s.lx)?;
        positive("specimen.ly", s.ly)?;
        positive("specimen.lz", s.lz)?;
        if self.mesh.file.is_none() {
            if let Some(h) = self.mesh.h {
                positive("mesh.h", h)?;
                if h > s.lx.min(s.ly).min(s.lz) {
                    return Err(invalid(
                        "mesh.h",
                        format!("{h} mm is larger than the specimen's smallest side"),
                    ));
                }
            } else if !(1..=4).contains(&self.mesh.case) {
                return Err(invalid(
                    "mesh.case",
                    format!("{} is not a Table 2 case (1..4)", self.mesh.case),
                ));
            }
        }
        let m = &self.material;
        positive("material.youngs_modulus", m.youngs_modulus)?;
        positive("material.density", m.density)?;
        if !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5) {
            return Err(invalid(
                "material.poisson_ratio",
                format!("{} must lie in (-1, 0.5)", m.poisson_ratio),
            ));
        }
        hfdem_kernel::CohesiveLaw::new(self.cohesive.params(), self.cohesive.softening())
            .map_err(|e| invalid("cohesive", e.to_string()))?;
        hfdem_kernel::Weibull::new(self.weibull.params()).map_err(|e| invalid("weibull", e.to_string()))?;
        let l = &self.loading;
        if !l.velocity.is_finite() || l.velocity == 0.0 {
            return Err(invalid(
                "loading.velocity",
                format!("{} must be finite and non-zero", l.velocity),
            ));
        }
        if !(l.ramp_time.is_finite() && l.ramp_time >= 0.0) {
            return Err(invalid("loading.ramp_time", "must be finite and >= 0"));
        }
        if !l.fast_velocity.is_finite() || (l.fast_velocity != 0.0 && l.fast_velocity * l.velocity < 0.0) {
            return Err(invalid(
                "loading.fast_velocity",
                format!(
                    "{} must be finite and 0 (off) or of the sign of loading.velocity",
                    l.fast_velocity
                ),
            ));
        }
        if !(l.slow_down_time.is_finite() && l.slow_down_time >= 0.0) {
            return Err(invalid("loading.slow_down_time", "must be finite and >= 0"));
        }
        if !(l.stop_fraction >= 0.0 && l.stop_fraction < 1.0) {
            return Err(invalid("loading.stop_fraction", "must lie in [0, 1)"));
        }
        positive("loading.end_strain", l.end_strain)?;
        if !(l.end_time.is_finite() && l.end_time >= 0.0) {
            return Err(invalid("loading.end_time", "must be finite and >= 0"));
        }
        let t = &self.time;
        if !(t.safety > 0.0 && t.safety <= 1.0) {
            return Err(invalid("time.safety", format!("{} must lie in (0, 1]", t.safety)));
        }
        positive("time.alpha", t.alpha)?;
        positive("time.mass_scaling", t.mass_scaling)?;
        if self.output.rows_per_onset_strain == 0 {
            return Err(invalid("output.rows_per_onset_strain", "must be at least 1"));
        }
        if self.output.energy_every == 0 {
            return Err(invalid("output.energy_every", "must be at least 1"));
        }
        if let Region::Slab { axis, .. } = self.cohesive.region
            && axis > 2
        {
            return Err(invalid("cohesive.region.axis", "must be 0, 1 or 2"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_round_trips_works() {
        let s = Scene::default();
        s.validate().unwrap();
        let text = toml::to_string(&s).unwrap();
        assert_eq!(Scene::from_toml(&text, Path::new("x.toml")).unwrap(), s);
    }

    #[test]
    fn onset_strain_reads_weibull_scale_works() {
        let mut s = Scene::default();
        assert_eq!(s.onset_strain(), 440.0 / s.material.youngs_modulus);
        s.cohesive.normal_strength = 300.0;
        assert_eq!(s.onset_strain(), 440.0 / s.material.youngs_modulus);
        s.weibull.scale = 400.0;
        assert_eq!(s.onset_strain(), 400.0 / s.material.youngs_modulus);
    }

    #[test]
    fn precision_round_trips_works() {
        let s = Scene::from_toml("precision = \"f32\"\n", Path::new("p.toml")).unwrap();
        assert_eq!(s.precision, Precision::F32);
        let text = toml::to_string(&s).unwrap();
        assert!(text.contains("precision = \"f32\""), "{text}");
        assert_eq!(Scene::from_toml(&text, Path::new("p.toml")).unwrap(), s);
        assert_eq!(Scene::default().precision, Precision::F64);
        let e = Scene::from_toml("precision = \"f16\"\n", Path::new("p.toml")).unwrap_err();
        assert!(e.to_string().contains("p.toml:1"), "{e}");
    }

    #[test]
    fn unknown_field_fails_with_line() {
        let e = Scene::from_toml("seed = 2\n[material]\nyoungs = 3\n", Path::new("s.toml")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("s.toml:3") && msg.contains("youngs"), "{msg}");
    }

    #[test]
    fn impossible_values_fail_naming_field() {
        let cases = [
            ("[material]\npoisson_ratio = 0.5\n", "material.poisson_ratio"),
            ("[material]\nyoungs_modulus = -1.0\n", "material.youngs_modulus"),
            ("[mesh]\nh = 3.0\n", "mesh.h"),
            ("[loading]\nvelocity = nan\n", "loading.velocity"),
            ("[time]\nsafety = 1.5\n", "time.safety"),
            ("[time]\nmass_scaling = 0.0\n", "time.mass_scaling"),
            ("[loading]\nfast_velocity = -5.0\n", "loading.fast_velocity"),
            ("[cohesive]\nnormal_strength = 5000.0\n", "cohesive"),
        ];
        for (text, field) in cases {
            let msg = Scene::from_toml(text, Path::new("s.toml"))
                .unwrap_err()
                .to_string();
            assert!(msg.contains(field), "{text}: {msg}");
        }
    }
}
