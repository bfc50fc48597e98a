//! What a run builds before its loop: the mesh of a scene, the model with
//! its capped facet strengths, the time step and the top-face drive.

use std::time::Instant;

use hfdem_kernel::{CohesiveLaw, Real, Weibull};
use serde::Serialize;

use crate::Error;
use crate::drive::Drive;
use crate::flaws;
use crate::gmsh::read_msh;
use crate::insertion::CohesiveMesh;
use crate::mesh::{BoxMethod, BoxSpec, TetMesh, box_mesh, paper_case};
use crate::scaled_penalty::{PenaltyReport, scaled_penalty};
use crate::scene::{PenaltyModel, Scene, StepRule, StrengthModel};
use crate::solver::extrinsic::{Extrinsic, ExtrinsicSpec};
use crate::solver::{Model, ModelSpec};
use crate::strength::assign_strengths;

/// How the time step was chosen (s).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct TimeStep {
    /// The step used.
    pub dt: f64,
    /// Critical step 2/omega_max from power iteration on M^-1 K (penalty included).
    pub critical: f64,
    /// A guaranteed-stable lower bound on the critical step (Gershgorin).
    pub critical_bound: f64,
    /// The paper's Eq. (9): alpha l_e / c, with l_e the smallest tet altitude.
    pub paper_eq9: f64,
    /// Power iterations used.
    pub power_iterations: usize,
    /// True if Eq. (9) exceeds the critical step on this mesh.
    pub paper_exceeds_critical: bool,
}

/// What the set-up of a run hands to the loop besides the model.
#[derive(Debug)]
pub struct Setup {
    /// When the set-up started.
    pub started: Instant,
    /// The cohesive mesh.
    pub cmesh: CohesiveMesh,
    /// Smallest and largest sampled facet strength (MPa).
    pub facet_strength_range: [f64; 2],
    /// Facet strengths capped to the law's limit.
    pub capped: usize,
    /// The time step (estimated on the f64 model).
    pub time_step: TimeStep,
    /// Extrinsic insertion, if the scene asks for it.
    pub extrinsic: Option<Extrinsic>,
    /// The scaled penalty's report, if the scene asks for it.
    pub penalty: Option<PenaltyReport>,
}

/// Builds the tet mesh a scene asks for.
pub fn scene_mesh(scene: &Scene) -> Result<TetMesh, Error> {
    if let Some(path) = &scene.mesh.file {
        return Ok(read_msh(path)?.mesh);
    }
    let seed = scene.mesh.seed.unwrap_or(scene.seed);
    let method = if scene.mesh.structured {
        BoxMethod::Structured
    } else {
        BoxMethod::Unstructured
    };
    let s = scene.specimen;
    let spec = match scene.mesh.h {
        Some(h) => BoxSpec {
            lx: s.lx,
            ly: s.ly,
            lz: s.lz,
            h,
            seed,
            method,
        },
        None => {
            let paper = paper_case(scene.mesh.case, seed)?;
            BoxSpec {
                lx: s.lx,
                ly: s.ly,
                lz: s.lz,
                method,
                ..paper
            }
        }
    };
    box_mesh(&spec)
}

/// The top-face drive of a scene on its model (the default slow-down
/// lasts two wave transits of the model's height).
pub fn drive<T: Real>(scene: &Scene, model: &Model<T>) -> Drive {
    Drive::new(&scene.loading, model.size[2] / scene.elastic().wave_speed())
}

/// The intrinsic model of a scene and what building it found.
#[derive(Debug)]
pub struct Built {
    /// The model.
    pub model: Model,
    /// Smallest and largest sampled facet strength (MPa).
    pub range: [f64; 2],
    /// Facet strengths capped to the law's limit (at the element's
    /// penalty with the scaled penalty).
    pub capped: usize,
    /// The scaled penalty's report (`cohesive.penalty = "scaled"`).
    pub penalty: Option<PenaltyReport>,
}

/// The model of a scene's cohesive mesh, with the smallest and largest
/// sampled facet strengths, the number capped to the law's limit and,
/// with `cohesive.penalty = "scaled"`, the penalty of each element
/// (docs/theory.md#size-scaled-penalty).
pub fn build_model(scene: &Scene, cmesh: &CohesiveMesh) -> Result<Built, Error> {
    let scaled = match scene.cohesive.penalty {
        PenaltyModel::Table => None,
        PenaltyModel::Scaled => Some(scaled_penalty(
            cmesh,
            scene.cohesive.penalty_alpha,
            scene.material.youngs_modulus,
            scene.cohesive.normal_stiffness,
        )?),
    };
    let scale = scaled.as_ref().map_or(&[][..], |p| &p.scale);
    let (law, strengths) = facet_strengths(scene, cmesh, scale)?;
    let spec = ModelSpec {
        elastic: scene.elastic(),
        law,
        strength: &strengths.strength,
        integration: scene.cohesive.integration.into(),
        scale,
    };
    Ok(Built {
        model: Model::new(cmesh, spec)?,
        range: strengths.range,
        capped: strengths.capped,
        penalty: scaled.map(|p| p.report),
    })
}

/// The strengths of a cohesive mesh's facets (Eq. 8 or the flaw model),
/// capped to the law's admissible range.
#[derive(Debug, Clone, PartialEq)]
pub struct FacetStrengths {
    /// Normal strength of each facet (MPa), capped.
    pub strength: Vec<f64>,
    /// Smallest and largest sampled strength (MPa), before capping.
    pub range: [f64; 2],
    /// Strengths capped.
    pub capped: usize,
}

/// The scene's law and the strengths of `cmesh`'s facets: Eq. (8)
/// (`strength_model = "weibull"`) or the flaw model of the specimen box
/// (`"flaws"`, docs/theory.md#flaw-model); the same for intrinsic and
/// extrinsic insertion with the same seed. Each is capped to the range
/// the law admits at its element's penalty: `scale` holds the factor on
/// the law's penalties of each element (the scaled penalty, whose limit
/// is `sqrt(c)` times the law's), or is empty.
pub fn facet_strengths(
    scene: &Scene,
    cmesh: &CohesiveMesh,
    scale: &[f64],
) -> Result<(CohesiveLaw<f64>, FacetStrengths), Error> {
    let law = scene.cohesive.law()?;
    let mut strength = match scene.strength_model {
        StrengthModel::Weibull => {
            let weibull = Weibull::new(scene.weibull.params())?;
            assign_strengths(cmesh, &weibull, scene.seed)?
        }
        StrengthModel::Flaws => {
            let params = scene.flaw_params().validated()?;
            let s = scene.specimen;
            flaws::facet_strengths(&params, [s.lx, s.ly, s.lz], scene.seed, cmesh).strength
        }
    };
    let range = strength
        .iter()
        .fold([f64::INFINITY, 0.0f64], |r, s| [r[0].min(*s), r[1].max(*s)]);
    let limit = law.strength_limit();
    let floor = limit * hfdem_kernel::MIN_STRENGTH_FRACTION;
    let mut capped = 0;
    for (e, s) in strength.iter_mut().enumerate() {
        let c = scale.get(e).copied().unwrap_or(1.0);
        // c = 1 is exactly `law.admits`.
        let (lo, hi) = (floor * c, limit * c.sqrt());
        if !(*s >= lo && *s <= hi) {
            *s = s.clamp(lo, hi);
            capped += 1;
        }
    }
    Ok((
        law,
        FacetStrengths {
            strength,
            range,
            capped,
        },
    ))
}

/// The extrinsic insertion of a scene (docs/theory.md#extrinsic-insertion)
/// and the conforming model it starts from, with the smallest and largest
/// sampled facet strengths and the number capped. `candidates` is the
/// cohesive mesh of the scene's region (its elements are the facets that
/// may crack).
pub fn build_extrinsic(
    scene: &Scene,
    mesh: &TetMesh,
    candidates: &CohesiveMesh,
) -> Result<(Extrinsic, Model, [f64; 2], usize), Error> {
    let (law, strengths) = facet_strengths(scene, candidates, &[])?;
    let spec = ExtrinsicSpec {
        elastic: scene.elastic(),
        law,
        strength: &strengths.strength,
        integration: scene.cohesive.integration.into(),
        region: scene.cohesive.region,
        inserted_law: scene.cohesive.inserted_law.into(),
    };
    let (x, model) = Extrinsic::start(mesh, candidates, spec)?;
    Ok((x, model, strengths.range, strengths.capped))
}

/// Chooses the time step (see [`TimeStep`]).
pub fn time_step(scene: &Scene, model: &Model) -> TimeStep {
    let (omega2, iterations) = model.omega2_power(5000, 1e-7);
    let critical = 2.0 / omega2.sqrt();
    let critical_bound = 2.0 / model.omega2_bound().sqrt();
    let le = model
        .geo
        .iter()
        .map(|g| g.min_altitude())
        .fold(f64::INFINITY, f64::min);
    let paper_eq9 = scene.time.alpha * le / scene.elastic().wave_speed();
    let safe = scene.time.safety * critical;
    let dt = match scene.time.rule {
        StepRule::Critical => safe,
        StepRule::Paper => paper_eq9.min(safe),
    };
    TimeStep {
        dt,
        critical,
        critical_bound,
        paper_eq9,
        power_iterations: iterations,
        paper_exceeds_critical: paper_eq9 > critical,
    }
}
