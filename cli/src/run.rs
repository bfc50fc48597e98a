//! A direct tension run (the paper's Section 3.1), from scene to results:
//! scene -> mesh -> insertion -> strengths -> explicit loop -> outputs.

use std::path::Path;
use std::time::Instant;

use hfdem_kernel::{CohesiveLaw, Real, Weibull};
use serde::Serialize;

use crate::Error;
use crate::drive::Drive;
use crate::fragments;
use crate::gmsh::read_msh;
use crate::insertion::{CohesiveMesh, insert};
use crate::mesh::{BoxMethod, BoxSpec, TetMesh, box_mesh, paper_case};
use crate::output::{self, Curve, EnergyRow, PlotSpec, Row};
use crate::scene::{Precision, Scene, StepRule};
use crate::solver::{Energy, Model, ModelSpec};
use crate::strength::assign_strengths;
use crate::vtu::{Encoding, Field, Vtu};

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

/// Why the loop stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The stress fell below `stop_fraction` of the peak after it.
    PostPeakDrop,
    /// `end_strain` reached.
    EndStrain,
    /// `end_time` reached.
    EndTime,
}

/// Everything a run reports (`summary.json`).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Tets.
    pub tets: usize,
    /// Nodes after splitting.
    pub nodes: usize,
    /// Cohesive elements.
    pub cohesive: usize,
    /// Mean cohesive facet area (mm^2).
    pub mean_facet_area: f64,
    /// Specimen size from the mesh (mm).
    pub size: [f64; 3],
    /// Time step.
    pub time_step: TimeStep,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Why the loop stopped.
    pub stop: StopReason,
    /// Adaptive loading: where the slow-down to v0 began (none without a
    /// fast phase, or if nothing was damaged).
    pub slow_down: Option<SlowDown>,
    /// Tensile strength: the peak engineering stress (MPa).
    pub strength: f64,
    /// Strain at the peak.
    pub strain_at_peak: f64,
    /// Elastic modulus (MPa): least-squares slope between 10 % and 50 % of the peak stress, before the peak.
    pub modulus: Option<f64>,
    /// How the modulus was fitted.
    pub modulus_fit: &'static str,
    /// Cohesive elements with some damage at the end.
    pub damaged: usize,
    /// Cohesive elements failed at the end.
    pub failed: usize,
    /// Failed facets whose reference normal lies within 30 degrees of z.
    pub failed_within_30deg_of_z: usize,
    /// Where the failed facets are: the crack pattern in numbers.
    pub crack: Crack,
    /// Fragments at the end.
    pub fragments: usize,
    /// Fragment volumes (mm^3), largest first (at most 20).
    pub fragment_volumes: Vec<f64>,
    /// Sum of all fragment volumes (mm^3).
    pub fragment_volume_total: f64,
    /// Specimen volume (mm^3).
    pub volume: f64,
    /// Facet strengths: smallest and largest sampled (MPa).
    pub strength_range: [f64; 2],
    /// Facet strengths above the law's limit (snap-back), capped to it.
    pub capped_strengths: usize,
    /// The cap (MPa).
    pub strength_limit: f64,
    /// Energies at the end (N mm).
    pub energy: Energy,
    /// External work at the end (N mm).
    pub external_work: f64,
    /// Largest |external work - (stored + kinetic + dissipated)| over the
    /// energy rows, relative to the largest of those energies in the run.
    pub max_balance_error: f64,
    /// Cohesive points the kernel rejected (non-finite openings).
    pub rejected_points: usize,
    /// Wall time of the explicit loop (s).
    pub loop_seconds: f64,
    /// Wall time of mesh, insertion, strengths, time step and (in f32)
    /// the conversion of the model (s).
    pub setup_seconds: f64,
    /// Loop wall time per tet per step (ns), cohesive elements included.
    pub ns_per_tet_step: f64,
    /// Worker threads.
    pub threads: usize,
    /// Scalar type of the element arithmetic (see [`Precision`]).
    pub precision: Precision,
    /// Memory of the model's arrays (bytes).
    pub memory_bytes: usize,
}

/// Geometry of the failed facets: one main crack perpendicular to z shows
/// as a thin band in z whose facets, projected on the x-y plane, cover the
/// cross-section about once.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Crack {
    /// Area-weighted mean z of the failed facets' centroids (mm).
    pub mean_z: f64,
    /// Area-weighted standard deviation of those z (mm).
    pub std_z: f64,
    /// Sum over failed facets of area x |n_z|, divided by Lx Ly.
    pub projected_area_ratio: f64,
    /// Area-weighted mean |n_z| of the failed facets (1 for a flat crack
    /// perpendicular to z).
    pub mean_abs_nz: f64,
}

/// What a finished run hands back.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The stress-strain record.
    pub rows: Vec<Row>,
    /// The summary.
    pub summary: Summary,
}

/// Observer of a running loop (progress bars, quiet runs).
pub trait Progress {
    /// Called now and then with the current strain, stress (MPa) and step.
    fn update(&mut self, strain: f64, stress: f64, step: u64);
}

/// A progress observer that does nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Progress for Quiet {
    fn update(&mut self, _: f64, _: f64, _: u64) {}
}

/// Steps between fragment counts while the specimen is unloaded after the peak.
const FRAGMENT_CHECK: u64 = 50;

/// Steps between looks for the first damage while adaptive loading is fast.
pub const DAMAGE_CHECK: u64 = 10;

/// The failure snapshot (at the first step after the peak whose stress is
/// below half the peak) needs a step of its own state, not fused with the
/// next update; the steps after the peak whose previous stress is below
/// this fraction of the peak are taken unfused so that it can fall on
/// any of them. (A fracture sheds the stress over many steps: one step
/// that fell from above this to below half the peak would take the
/// snapshot one step late.)
const FAILURE_WATCH: f64 = 0.75;

/// Where adaptive loading began to slow down: the first damage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SlowDown {
    /// Time (s).
    pub time: f64,
    /// Step.
    pub step: u64,
    /// Engineering strain.
    pub strain: f64,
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

/// The model of a scene's cohesive mesh, with its capped strengths.
pub fn build_model(scene: &Scene, cmesh: &CohesiveMesh) -> Result<(Model, [f64; 2], usize), Error> {
    let law = CohesiveLaw::new(scene.cohesive.params(), scene.cohesive.softening())?;
    let weibull = Weibull::new(scene.weibull.params())?;
    let mut strength = assign_strengths(cmesh, &weibull, scene.seed)?;
    let range = strength
        .iter()
        .fold([f64::INFINITY, 0.0f64], |r, s| [r[0].min(*s), r[1].max(*s)]);
    let limit = law.strength_limit();
    let floor = limit * hfdem_kernel::MIN_STRENGTH_FRACTION;
    let mut capped = 0;
    for s in &mut strength {
        if !law.admits(*s) {
            *s = s.clamp(floor, limit);
            capped += 1;
        }
    }
    let spec = ModelSpec {
        elastic: scene.elastic(),
        law,
        strength: &strength,
        integration: scene.cohesive.integration.into(),
    };
    Ok((Model::new(cmesh, spec)?, range, capped))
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

/// Tet-wise largest damage of its cohesive faces.
fn tet_damage<T: Real>(model: &Model<T>, cmesh: &CohesiveMesh) -> Vec<f64> {
    let mut d = vec![0.0f64; model.tets.len()];
    for (e, source) in model.cohesive.source.iter().enumerate() {
        let de = model.cohesive.damage(e);
        for t in cmesh.cohesive[*source as usize].tets {
            d[t as usize] = d[t as usize].max(de);
        }
    }
    d
}

/// Fragment label of every tet and the fragment count.
fn fragment_labels<T: Real>(model: &Model<T>, cmesh: &CohesiveMesh) -> (Vec<u32>, usize) {
    let c = &model.cohesive;
    let links = (0..c.len())
        .filter(|e| !c.failed(*e))
        .map(|e| cmesh.cohesive[c.source[e] as usize].tets);
    fragments::label(model.tets.len(), &model.tets, model.x0.len(), links)
}

/// Writes one VTU snapshot; returns its file name.
fn snapshot<T: Real>(
    dir: &Path,
    index: usize,
    model: &Model<T>,
    cmesh: &CohesiveMesh,
) -> Result<String, Error> {
    let name = format!("snapshot_{index:04}.vtu");
    let u3: Vec<f64> = model.u.iter().map(|u| u[2]).collect();
    let damage = tet_damage(model, cmesh);
    let (labels, _) = fragment_labels(model, cmesh);
    let labels: Vec<i32> = labels.iter().map(|l| *l as i32).collect();
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    Vtu::new(&model.x0, &model.tets)
        .point("displacement", Field::Vector(&model.u))
        .point("U3", Field::Scalar(&u3))
        .cell("damage", Field::Scalar(&damage))
        .cell("fragment", Field::Int(&labels))
        .cell("tag", Field::Int(&cmesh.tags))
        .write(&dir.join(&name), Encoding::Base64)?;
    Ok(name)
}

/// What the set-up of a run hands to the loop besides the model.
#[derive(Debug)]
struct Setup {
    /// When the set-up started.
    started: Instant,
    /// The cohesive mesh.
    cmesh: CohesiveMesh,
    /// Smallest and largest sampled facet strength (MPa).
    strength_range: [f64; 2],
    /// Facet strengths capped to the law's limit.
    capped: usize,
    /// The time step (estimated on the f64 model).
    time_step: TimeStep,
}

/// Runs a scene to the end, writing its outputs to `scene.output.dir`
/// (unless `write` is false). The model is built and its time step
/// chosen in f64, then the loop runs in `scene.precision`.
pub fn run(scene: &Scene, progress: &mut dyn Progress, write: bool) -> Result<RunResult, Error> {
    scene.validate()?;
    let started = Instant::now();
    let mesh = scene_mesh(scene)?;
    let cmesh = insert(&mesh, &scene.cohesive.region)?;
    let (model, strength_range, capped) = build_model(scene, &cmesh)?;
    let setup = Setup {
        started,
        time_step: time_step(scene, &model),
        cmesh,
        strength_range,
        capped,
    };
    match scene.precision {
        Precision::F64 => simulate(scene, model, setup, progress, write),
        Precision::F32 => simulate(scene, model.cast::<f32>()?, setup, progress, write),
    }
}

/// The explicit loop of [`run`] on a model in scalar type `T`, and its
/// outputs.
fn simulate<T: Real>(
    scene: &Scene,
    mut model: Model<T>,
    setup: Setup,
    progress: &mut dyn Progress,
    write: bool,
) -> Result<RunResult, Error> {
    let Setup {
        started,
        cmesh,
        strength_range,
        capped,
        time_step: ts,
    } = setup;
    let dt = ts.dt;
    let [lx, ly, lz] = model.size;
    let area = lx * ly;
    let setup_seconds = started.elapsed().as_secs_f64();
    let dir = scene.output.dir.clone();
    let onset_strain = scene.cohesive.normal_strength / scene.material.youngs_modulus;
    let row_strain = onset_strain / scene.output.rows_per_onset_strain as f64;
    let snap_strain = onset_strain / scene.output.snapshots.max(1) as f64;
    let vtu = write && scene.output.vtu;
    let mut snapshots: Vec<(f64, String)> = Vec::new();
    let mut rows: Vec<Row> = Vec::new();

    let timer = Instant::now();
    let (_, mut rejected) = model.compute_forces(true);
    let mut t = 0.0;
    let mut step: u64 = 0;
    // The top face starts at its prescribed velocity (v0, or 0 with a
    // ramp): an initial condition, whose kinetic energy counts as work
    // done on the specimen, not an impulse in the first step's reaction.
    let mut drive = drive(scene, &model);
    let mut slow_down: Option<SlowDown> = None;
    let v_start = drive.velocity(0.0);
    for i in &model.top {
        model.v[*i as usize][2] = v_start;
    }
    let mut work = model.kinetic(dt);
    let mut reaction_prev = 0.0;
    let mut v_prev = v_start;
    let mut peak = (0.0f64, 0.0f64, 0usize); // stress, strain, row index
    let mut next_row = 0.0;
    let mut next_snap = snap_strain;
    let mut failure_snapped = false;
    let mut max_residual = 0.0f64;
    let mut scale = 0.0f64;
    // The node update of this step was taken by the last one's forces.
    let mut advanced = false;
    let stop;
    loop {
        // Adaptive loading: the first damage (looked for every
        // DAMAGE_CHECK steps) starts the slow-down to v0.
        if drive.awaits_damage() && step.is_multiple_of(DAMAGE_CHECK) && count_damage(&model).0 > 0 {
            drive.damage_began(t);
            slow_down = Some(SlowDown {
                time: t,
                step,
                strain: model.u[model.top[0] as usize][2] / lz,
            });
        }
        let v_top = drive.velocity(t + 0.5 * dt);
        if !advanced {
            model.advance(dt, v_top);
        }
        t += dt;
        step += 1;
        let u_top = model.u[model.top[0] as usize][2];
        let strain = u_top / lz;
        let row_due = strain >= next_row;
        let snap_due = vtu && scene.output.snapshots > 0 && strain >= next_snap;
        let energy_due = row_due && rows.len().is_multiple_of(scene.output.energy_every);
        // A step that neither outputs, nor snaps, nor checks for damage,
        // failure or the end takes the next step's node update together
        // with its forces (bitwise the same, one pass over the nodes): the
        // rest of this step reads only the forces, not the state.
        let checks = row_due
            || snap_due
            || step.is_multiple_of(FRAGMENT_CHECK)
            || (drive.awaits_damage() && step.is_multiple_of(DAMAGE_CHECK))
            || (vtu
                && !failure_snapped
                && peak.0 > 0.0
                && strain > peak.1
                && reaction_prev < FAILURE_WATCH * peak.0 * area)
            || strain >= scene.loading.end_strain
            || (scene.loading.end_time > 0.0 && t >= scene.loading.end_time);
        advanced = !checks;
        let (mut energy, r) = if advanced {
            let next_v_top = drive.velocity(t + 0.5 * dt);
            (Energy::default(), model.forces_then_advance(dt, next_v_top))
        } else {
            model.compute_forces(energy_due || snap_due)
        };
        rejected += r;
        // Top reaction, with the inertia of the driven nodes during a ramp.
        let accel = (v_top - v_prev) / dt;
        v_prev = v_top;
        let inertia: f64 = if accel != 0.0 {
            model.top.iter().map(|i| model.mass[*i as usize]).sum::<f64>() * accel
        } else {
            0.0
        };
        let reaction = model.force_z(&model.top) + inertia;
        work += 0.5 * (reaction + reaction_prev) * v_top * dt;
        reaction_prev = reaction;
        let stress = reaction / area;
        if !stress.is_finite() {
            return Err(Error::Unstable {
                step,
                time: t,
                reason: "non-finite top reaction".into(),
            });
        }
        if row_due || snap_due {
            let bottom = -model.force_z(&model.bottom) / area;
            let (damaged, failed) = count_damage(&model);
            let energy_row = if energy_due || snap_due {
                energy.kinetic = model.kinetic(dt);
                let total = energy.total();
                if !total.is_finite() {
                    return Err(Error::Unstable {
                        step,
                        time: t,
                        reason: "non-finite energy".into(),
                    });
                }
                scale = scale.max(work.abs()).max(total);
                let error = if scale > 0.0 { (work - total) / scale } else { 0.0 };
                max_residual = max_residual.max((work - total).abs());
                // Energy growing with no work to feed it: instability.
                if scale > 0.0 && total > 2.0 * work.abs() + 1e-6 * scale && step > 100 && error < -0.5 {
                    return Err(Error::Unstable {
                        step,
                        time: t,
                        reason: format!(
                            "energy {total:.3e} N mm exceeds twice the external work {work:.3e} N mm"
                        ),
                    });
                }
                Some(EnergyRow {
                    external: work,
                    tets: energy.tets,
                    cohesive: energy.cohesive,
                    kinetic: energy.kinetic,
                    dissipated: energy.dissipated,
                    balance_error: error,
                })
            } else {
                None
            };
            if row_due {
                rows.push(Row {
                    step,
                    time: t,
                    strain,
                    stress,
                    bottom_stress: bottom,
                    damaged,
                    failed,
                    energy: energy_row,
                });
                next_row = strain + row_strain;
                if stress > peak.0 {
                    peak = (stress, strain, rows.len() - 1);
                }
                progress.update(strain, stress, step);
            }
            if snap_due {
                snapshots.push((t, snapshot(&dir, snapshots.len(), &model, &cmesh)?));
                next_snap += snap_strain;
            }
        }
        let post_peak = peak.0 > 0.0 && strain > peak.1;
        if vtu && !failure_snapped && !advanced && post_peak && stress < 0.5 * peak.0 {
            failure_snapped = true;
            snapshots.push((t, snapshot(&dir, snapshots.len(), &model, &cmesh)?));
        }
        // Broken: both faces unloaded (the bottom lags the top by a wave
        // transit) and the specimen in two pieces, checked every
        // FRAGMENT_CHECK steps while unloaded; past twice the peak strain
        // every crack link has opened far beyond delta_c, so stop anyway.
        if post_peak
            && scene.loading.stop_fraction > 0.0
            && stress < scene.loading.stop_fraction * peak.0
            && (-model.force_z(&model.bottom) / area) < scene.loading.stop_fraction * peak.0
            && step.is_multiple_of(FRAGMENT_CHECK)
            && count_damage(&model).1 > 0
            && (strain > 2.0 * peak.1 || fragment_labels(&model, &cmesh).1 >= 2)
        {
            stop = StopReason::PostPeakDrop;
            break;
        }
        if strain >= scene.loading.end_strain {
            stop = StopReason::EndStrain;
            break;
        }
        if scene.loading.end_time > 0.0 && t >= scene.loading.end_time {
            stop = StopReason::EndTime;
            break;
        }
    }
    // Final state: energy, row, snapshot.
    let (mut energy, _) = model.compute_forces(true);
    energy.kinetic = model.kinetic(dt);
    let scale_end = scale.max(work.abs()).max(energy.total());
    let error = if scale_end > 0.0 {
        (work - energy.total()) / scale_end
    } else {
        0.0
    };
    max_residual = max_residual.max((work - energy.total()).abs());
    // Relative to the largest energy of the run, as explicit codes report it.
    let max_error = if scale_end > 0.0 {
        max_residual / scale_end
    } else {
        0.0
    };
    let (damaged, failed) = count_damage(&model);
    let u_top = model.u[model.top[0] as usize][2];
    let stress = reaction_prev / area;
    rows.push(Row {
        step,
        time: t,
        strain: u_top / lz,
        stress,
        bottom_stress: -model.force_z(&model.bottom) / area,
        damaged,
        failed,
        energy: Some(EnergyRow {
            external: work,
            tets: energy.tets,
            cohesive: energy.cohesive,
            kinetic: energy.kinetic,
            dissipated: energy.dissipated,
            balance_error: error,
        }),
    });
    let loop_seconds = timer.elapsed().as_secs_f64();
    if vtu {
        snapshots.push((t, snapshot(&dir, snapshots.len(), &model, &cmesh)?));
    }
    let (labels, count) = fragment_labels(&model, &cmesh);
    let volumes = fragments::volumes(&labels, count, model.geo.iter().map(|g| g.volume.to_f64()));
    let cos30 = 30f64.to_radians().cos();
    let failed_z = (0..model.cohesive.len())
        .filter(|e| model.cohesive.failed(*e))
        .filter(|e| cmesh.cohesive[model.cohesive.source[*e] as usize].normal[2].abs() >= cos30)
        .count();
    let crack = {
        let (mut a, mut az, mut azz, mut proj) = (0.0, 0.0, 0.0, 0.0);
        for e in (0..model.cohesive.len()).filter(|e| model.cohesive.failed(*e)) {
            let c = &cmesh.cohesive[model.cohesive.source[e] as usize];
            let z = c.nodes_a.iter().map(|v| cmesh.nodes[*v as usize][2]).sum::<f64>() / 3.0;
            a += c.area;
            az += c.area * z;
            azz += c.area * z * z;
            proj += c.area * c.normal[2].abs();
        }
        if a > 0.0 {
            let mean_z = az / a;
            Crack {
                mean_z,
                std_z: (azz / a - mean_z * mean_z).max(0.0).sqrt(),
                projected_area_ratio: proj / area,
                mean_abs_nz: proj / a,
            }
        } else {
            Crack::default()
        }
    };
    let summary = Summary {
        crack,
        tets: model.tets.len(),
        nodes: model.x0.len(),
        cohesive: model.cohesive.len(),
        mean_facet_area: if cmesh.cohesive.is_empty() {
            0.0
        } else {
            cmesh.cohesive.iter().map(|c| c.area).sum::<f64>() / cmesh.cohesive.len() as f64
        },
        size: model.size,
        time_step: ts,
        steps: step,
        time: t,
        stop,
        slow_down,
        strength: peak.0,
        strain_at_peak: peak.1,
        modulus: output::fit_modulus(&rows, peak.2, 0.1, 0.5),
        modulus_fit: "least-squares slope of stress against strain, rows before the peak with stress in [10 %, 50 %] of the peak",
        damaged,
        failed,
        failed_within_30deg_of_z: failed_z,
        fragments: count,
        fragment_volume_total: volumes.iter().sum(),
        fragment_volumes: volumes.iter().take(20).copied().collect(),
        volume: model.geo.iter().map(|g| g.volume.to_f64()).sum(),
        strength_range,
        capped_strengths: capped,
        strength_limit: model.law.strength_limit().to_f64(),
        energy,
        external_work: work,
        max_balance_error: max_error,
        rejected_points: rejected,
        loop_seconds,
        setup_seconds,
        ns_per_tet_step: 1e9 * loop_seconds / (step.max(1) as f64 * model.tets.len().max(1) as f64),
        threads: model.threads_used(),
        precision: scene.precision,
        memory_bytes: model.memory_bytes(),
    };
    if write {
        write_outputs(&dir, scene, &rows, &summary, &snapshots)?;
    }
    Ok(RunResult { rows, summary })
}

/// Damaged and failed cohesive elements.
fn count_damage<T: Real>(model: &Model<T>) -> (usize, usize) {
    let c = &model.cohesive;
    let mut damaged = 0;
    let mut failed = 0;
    for e in 0..c.len() {
        damaged += usize::from(c.damaged(e));
        failed += usize::from(c.failed(e));
    }
    (damaged, failed)
}

fn write_outputs(
    dir: &Path,
    scene: &Scene,
    rows: &[Row],
    summary: &Summary,
    snapshots: &[(f64, String)],
) -> Result<(), Error> {
    output::write_text(dir, "stress_strain.csv", &output::rows_csv(rows))?;
    #[derive(Serialize)]
    struct Doc<'a> {
        scene: &'a Scene,
        summary: &'a Summary,
    }
    let json = serde_json::to_string_pretty(&Doc { scene, summary })
        .map_err(|e| Error::io(dir, std::io::Error::other(e)))?;
    output::write_text(dir, "summary.json", &json)?;
    if !snapshots.is_empty() {
        let list: Vec<(f64, &str)> = snapshots.iter().map(|(t, n)| (*t, n.as_str())).collect();
        crate::vtu::write_pvd(&dir.join("snapshots.pvd"), &list)?;
    }
    if scene.output.plot {
        let curve = Curve {
            label: String::new(),
            points: rows.iter().map(|r| (r.strain * 1e3, r.stress)).collect(),
        };
        let bottom = Curve {
            label: "bottom reaction".into(),
            points: rows.iter().map(|r| (r.strain * 1e3, r.bottom_stress)).collect(),
        };
        let top = Curve {
            label: "top reaction".into(),
            ..curve
        };
        output::plot_curves(
            dir,
            "stress_strain",
            &PlotSpec {
                title: "Direct tension: engineering stress-strain",
                x_label: "strain (10^-3)",
                y_label: "stress (MPa)",
            },
            &[top, bottom],
        )?;
    }
    Ok(())
}
