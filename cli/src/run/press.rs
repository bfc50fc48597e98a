//! The Brazilian disk test's run (issue 20, docs/theory.md#brazilian-disk):
//! the disk of a `[disk]` scene, every node free, pressed along its z
//! diameter between two rigid flat platens ([`Platen`], pushed as model
//! contributors) closing at v0, each at v0 / 2 towards the centre.
//!
//! Each platen may touch the rim nodes within the loading arc of its pole
//! (z = +R for the upper one, -R for the lower), each with the normal
//! penalty `k = alpha E A / h` (A its tributary area of the rim's faces in
//! the arc, a third of each face's; h the mesh spacing), so that the
//! platen's stiffness per unit area, `alpha E / h`, does not depend on
//! the mesh's node count. A platen starts touching the node of its arc
//! nearest the centre's plane (gap 0 there, positive elsewhere).
//!
//! Per step: the load `P` (the mean of the two platens' reactions), the
//! approach `delta` (the sum of their travels), the indirect tensile
//! stress `sigma = 2 P / (pi D t)` and the strain `delta / D`. The
//! platens' work (`Contributor::work`) is the supplied side of the energy
//! balance. The run stops once the stress has fallen below
//! `loading.stop_fraction` of its peak after it, or at `loading.end_strain`
//! (on `delta / D`) or `loading.end_time`.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::time::Instant;

use serde::Serialize;

use crate::disk_stress;

use super::damage::count_damage;
use super::fracture::fracture;
use super::progress::Progress;
use super::setup::{build_model, time_step};
use super::snapshots::write_snapshot;
use super::stop::StopReason;
use super::summary;
use super::summary::Summary;
use crate::Error;
use crate::insertion::{CohesiveMesh, insert};
use crate::mesh::{DiskSpec, FACE_NODES, disk_mesh, on_rim, triangle_area_normal};
use crate::output::{self, Curve, EnergyRow, PlotSpec};
use crate::scene::{DiskScene, Jaw, Scene};
use crate::solver::Model;
use crate::solver::platen::{Platen, PlatenSpec};

/// One row of the load-displacement record.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct DiskRow {
    /// Step number.
    pub step: u64,
    /// Time (s).
    pub time: f64,
    /// The platens' approach, the sum of their travels (mm).
    pub approach: f64,
    /// The load P, the mean of the two platens' reactions (N).
    pub load: f64,
    /// The indirect tensile stress 2 P / (pi D t) (MPa).
    pub sigma: f64,
    /// The upper platen's reaction (N).
    pub upper: f64,
    /// The lower platen's reaction (N).
    pub lower: f64,
    /// Damaged cohesive elements.
    pub damaged: usize,
    /// Failed cohesive elements.
    pub failed: usize,
    /// The energy account (N mm; `external` the platens' work), when
    /// computed at this row.
    pub energy: Option<EnergyRow>,
}

/// Rings of the polar grid of the Weibull effective volume (converged to
/// 1e-3 at 200, `disk_stress` tests).
const WEIBULL_RINGS: usize = 400;

/// What a disk run reports besides the tension summary's fields
/// (`summary.json`, block `disk`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct DiskReport {
    /// Diameter D (mm).
    pub diameter: f64,
    /// Thickness t (mm).
    pub thickness: f64,
    /// Mesh spacing h (mm).
    pub h: f64,
    /// The platens' closing speed v0 (mm/s).
    pub velocity: f64,
    /// Half-angle of the loading arc (degrees).
    pub loading_arc_deg: f64,
    /// Nodes each platen may touch (upper, lower).
    pub platen_nodes: [usize; 2],
    /// Sum of each platen's node penalties (N/mm; upper, lower).
    pub platen_stiffness: [f64; 2],
    /// What the platens hold at the end, their penalties' energy and
    /// their friction's dissipation (N mm).
    pub platen_energy: f64,
    /// The largest load P of any step (N).
    pub peak_load: f64,
    /// The indirect tensile strength sigma_t = 2 P_max / (pi D t) (MPa).
    pub tensile_strength: f64,
    /// The approach at the peak load (mm).
    pub approach_at_peak: f64,
    /// The platens' booked work at the end (N mm).
    pub platen_work: f64,
    /// The integral of P d(approach) over the steps, trapezoid rule (N mm).
    pub load_work: f64,
    /// Failed cohesive elements at the end.
    pub failed: usize,
    /// The diametral-crack measure: the mean distance of the failed
    /// facets' centroids from the loaded diameter's plane x = 0, over R
    /// (0 for a crack on the diameter; 4 / (3 pi) = 0.42 for failed facets
    /// spread evenly over the disk's face).
    pub diametral_offset: f64,
    /// Failed facets within R / 4 of the plane x = 0.
    pub failed_near_diameter: usize,
    /// Failed facets with |z| > 0.8 R, under the platens.
    pub failed_under_platens: usize,
    /// The disk's Weibull effective volume over its volume at the scene's
    /// `weibull.modulus` m (the Hertz field, [`crate::disk_stress`]).
    pub weibull_effective_volume: f64,
    /// What weakest-link scaling with that m predicts for sigma_t over
    /// the direct-tension strength of the scene's `[specimen]` bar,
    /// `(V_bar / V_eff)^(1/m)`.
    pub weibull_ratio_to_bar: f64,
}

/// What a finished disk run hands back.
#[derive(Debug, Clone)]
pub struct DiskResult {
    /// The load-displacement record.
    pub rows: Vec<DiskRow>,
    /// The summary (its `disk` block set).
    pub summary: Summary,
}

/// The disk mesh of a scene's `[disk]` (seed `mesh.seed`, else `seed`).
pub fn disk_spec(scene: &Scene, disk: &DiskScene) -> DiskSpec {
    DiskSpec {
        diameter: disk.diameter,
        thickness: disk.thickness,
        h: disk.spacing(),
        seed: scene.mesh.seed.unwrap_or(scene.seed),
    }
}

/// The two platens of a disk model (upper, lower): each on the rim nodes
/// within the loading arc of its pole, with the penalties of the module
/// doc, at rest against the node nearest the centre's plane.
/// Also returns the sum of each one's node penalties (N/mm).
fn platens(
    model: &Model,
    spec: &DiskSpec,
    disk: &DiskScene,
    youngs: f64,
) -> Result<([Platen; 2], [f64; 2]), Error> {
    let arc = disk.loading_arc_deg.to_radians();
    let rim: Vec<bool> = model.x0.iter().map(|x| on_rim(spec, *x)).collect();
    // Pole side of a rim node: +1 upper, -1 lower, 0 outside both arcs.
    let side = |x: [f64; 3]| {
        let from_pole = x[0].abs().atan2(x[2].abs());
        if from_pole <= arc { x[2].signum() } else { 0.0 }
    };
    let mut area = vec![0.0; model.x0.len()];
    for tet in &model.tets {
        for f in FACE_NODES {
            let v = f.map(|k| tet[k] as usize);
            if v.iter().all(|&i| rim[i]) {
                let p = v.map(|i| model.x0[i]);
                let (a, _) = triangle_area_normal(p[0], p[1], p[2]);
                for i in v {
                    area[i] += a / 3.0;
                }
            }
        }
    }
    let make = |sign: f64| {
        let nodes: Vec<u32> = (0..model.x0.len())
            .filter(|&i| rim[i] && area[i] > 0.0 && side(model.x0[i]) == sign)
            .map(|i| i as u32)
            .collect();
        let x0: Vec<[f64; 3]> = nodes.iter().map(|&i| model.x0[i as usize]).collect();
        let k: Vec<f64> = nodes
            .iter()
            .map(|&i| disk.stiffness_alpha * youngs * area[i as usize] / spec.h)
            .collect();
        // The plane n . x = c with n = (0, 0, -sign): touching the
        // outermost node.
        let offset = x0.iter().map(|x| -sign * x[2]).fold(f64::INFINITY, f64::min);
        // A conforming jaw: each node's reference height moved onto the
        // plane, so that every node of the arc starts at gap 0 (the jaw's
        // face follows the rim; the tangential positions are kept).
        let x0: Vec<[f64; 3]> = match disk.jaw {
            Jaw::Flat => x0,
            Jaw::Conforming => x0.iter().map(|x| [x[0], x[1], -sign * offset]).collect(),
        };
        let platen_spec = PlatenSpec {
            normal: [0.0, 0.0, -sign],
            offset,
            velocity: 0.5 * disk.velocity,
            tangent_ratio: disk.tangent_ratio,
            friction: disk.friction,
        };
        if nodes.is_empty() {
            return Err(Error::InvalidValue {
                field: "disk.loading_arc_deg".into(),
                reason: format!(
                    "{} degrees holds no rim node of the mesh: widen it or refine disk.h",
                    disk.loading_arc_deg
                ),
            });
        }
        let total = k.iter().sum::<f64>();
        let platen = Platen::new(platen_spec, nodes, x0, k).map_err(|e| Error::InvalidValue {
            field: "disk".into(),
            reason: e.to_string(),
        })?;
        Ok((platen, total))
    };
    let (upper, ku) = make(1.0)?;
    let (lower, kl) = make(-1.0)?;
    Ok(([upper, lower], [ku, kl]))
}

/// The failed facets' diametral measures: (mean |x| / R, count within
/// R / 4 of x = 0, count with |z| > 0.8 R).
fn diametral(model: &Model, cmesh: &CohesiveMesh, r: f64) -> (f64, usize, usize) {
    let (mut sum, mut n, mut near, mut under) = (0.0, 0usize, 0usize, 0usize);
    for e in (0..model.cohesive.len()).filter(|e| model.cohesive.failed(*e)) {
        let c = &cmesh.cohesive[model.cohesive.source[e] as usize];
        let centroid: [f64; 3] =
            std::array::from_fn(|d| c.nodes_a.iter().map(|v| cmesh.nodes[*v as usize][d]).sum::<f64>() / 3.0);
        sum += centroid[0].abs() / r;
        n += 1;
        near += usize::from(centroid[0].abs() <= 0.25 * r);
        under += usize::from(centroid[2].abs() > 0.8 * r);
    }
    (if n > 0 { sum / n as f64 } else { 0.0 }, near, under)
}

/// Runs the Brazilian disk test of a `[disk]` scene to its end, writing
/// its outputs to `scene.output.dir` unless `write` is false: the
/// load-displacement record `load_displacement.csv` and its plot,
/// `summary.json` (the scene and the summary, with its `disk` block) and
/// a VTU snapshot of the final state with the damage per tet.
pub fn run_disk(scene: &Scene, progress: &mut dyn Progress, write: bool) -> Result<DiskResult, Error> {
    scene.validate()?;
    let Some(disk) = scene.disk else {
        return Err(Error::InvalidValue {
            field: "disk".into(),
            reason: "the scene has no [disk] section".into(),
        });
    };
    let started = Instant::now();
    let spec = disk_spec(scene, &disk);
    let mesh = disk_mesh(&spec)?;
    let cmesh = insert(&mesh, &scene.cohesive.region)?;
    let built = build_model(scene, &cmesh)?;
    let mut model = built.model;
    model.update_bc(|flags| flags.fill(0));
    let ([upper, lower], stiffness) = platens(&model, &spec, &disk, scene.material.youngs_modulus)?;
    let platen_nodes = [upper.nodes(), lower.nodes()];
    model.contributors.push(Box::new(upper));
    model.contributors.push(Box::new(lower));
    let ts = time_step(scene, &model);
    let dt = ts.dt;
    let setup_seconds = started.elapsed().as_secs_f64();
    let loop_started = Instant::now();

    let (d, t) = (disk.diameter, disk.thickness);
    let to_sigma = 2.0 / (PI * d * t);
    let out = &scene.output;
    let sample = scene.onset_strain() / out.rows_per_onset_strain as f64;
    let l = &scene.loading;

    let loads = |model: &Model| {
        let mut it = model.contributors.loads();
        let (a, b) = (it.next().unwrap_or_default(), it.next().unwrap_or_default());
        (a.0, b.0, a.1 + b.1)
    };
    // The forces at rest, for the first node update.
    let (_, mut rejected) = model.compute_forces(false);
    let mut rows = Vec::new();
    let (mut step, mut time) = (0u64, 0.0f64);
    let mut next_sample = 0.0;
    let (mut peak, mut peak_approach, mut peak_balance) = (0.0f64, 0.0f64, 0.0f64);
    let (mut scale, mut max_residual) = (0.0f64, 0.0f64);
    let mut load_work = 0.0;
    let mut last_load = 0.0;
    let mut last_approach = 0.0;
    let stop = loop {
        model.advance(dt, 0.0);
        step += 1;
        time += dt;
        let approach = disk.velocity * time;
        let strain = approach / d;
        let sampled = strain >= next_sample;
        let with_energy = sampled && rows.len().is_multiple_of(out.energy_every);
        let (mut e, r) = model.compute_forces(with_energy);
        rejected += r;
        let (upper, lower, travel) = loads(&model);
        let load = 0.5 * (upper + lower);
        let sigma = load * to_sigma;
        load_work += 0.5 * (load + last_load) * (travel - last_approach);
        last_load = load;
        last_approach = travel;
        let mut energy_row = None;
        if with_energy {
            e.kinetic = model.kinetic(dt);
            let (total, supplied) = (e.total(), e.supplied(0.0));
            scale = scale.max(supplied.abs()).max(total);
            let balance = if scale > 0.0 {
                (supplied - total) / scale
            } else {
                0.0
            };
            max_residual = max_residual.max((supplied - total).abs());
            energy_row = Some(EnergyRow {
                external: e.driven,
                tets: e.tets,
                cohesive: e.cohesive,
                kinetic: e.kinetic,
                dissipated: e.dissipated,
                balance_error: balance,
                damaged_closed: e.damaged_closed,
            });
        }
        let balance_now = if scale > 0.0 { max_residual / scale } else { 0.0 };
        if sigma > peak {
            peak = sigma;
            peak_approach = travel;
            peak_balance = balance_now;
        }
        if sampled {
            next_sample = strain + sample;
            let (damaged, failed) = count_damage(&model);
            rows.push(DiskRow {
                step,
                time,
                approach: travel,
                load,
                sigma,
                upper,
                lower,
                damaged,
                failed,
                energy: energy_row,
            });
            progress.update(strain, sigma, step);
        }
        if peak > 0.0
            && l.stop_fraction > 0.0
            && travel > peak_approach
            && sigma < l.stop_fraction * peak
            && count_damage(&model).1 > 0
        {
            break StopReason::PostPeakDrop;
        }
        if strain >= l.end_strain {
            break StopReason::EndStrain;
        }
        if l.end_time > 0.0 && time >= l.end_time {
            break StopReason::EndTime;
        }
    };
    // The final state's energy account.
    let (mut e, _) = model.compute_forces(true);
    e.kinetic = model.kinetic(dt);
    let (total, supplied) = (e.total(), e.supplied(0.0));
    scale = scale.max(supplied.abs()).max(total);
    max_residual = max_residual.max((supplied - total).abs());
    let loop_seconds = loop_started.elapsed().as_secs_f64();

    let r = 0.5 * d;
    let (offset, near, under) = diametral(&model, &cmesh, r);
    let m = scene.weibull.modulus;
    let bar = scene.specimen.lx * scene.specimen.ly * scene.specimen.lz;
    let (damaged, failed) = count_damage(&model);
    let report = DiskReport {
        diameter: d,
        thickness: t,
        h: spec.h,
        velocity: disk.velocity,
        loading_arc_deg: disk.loading_arc_deg,
        platen_nodes,
        platen_stiffness: stiffness,
        platen_energy: e.other,
        peak_load: peak / to_sigma,
        tensile_strength: peak,
        approach_at_peak: peak_approach,
        platen_work: e.driven,
        load_work,
        failed,
        diametral_offset: offset,
        failed_near_diameter: near,
        failed_under_platens: under,
        weibull_effective_volume: disk_stress::effective_volume_ratio(m, WEIBULL_RINGS),
        weibull_ratio_to_bar: disk_stress::strength_ratio(m, PI * r * r * t, bar, WEIBULL_RINGS),
    };
    let area = d * t;
    let fracture = fracture(&model, &cmesh, area, dt);
    let volumes = fracture.volumes();
    let summary = Summary {
        crack: fracture.crack,
        tets: model.tets.len(),
        nodes: model.x0.len(),
        cohesive: model.cohesive.len(),
        mean_facet_area: summary::mean_facet_area(&cmesh),
        size: model.size,
        time_step: ts,
        steps: step,
        time,
        stop,
        slow_down: None,
        peak_stress: peak,
        strain_at_peak: peak_approach / d,
        modulus: None,
        modulus_fit: "none for a disk",
        damaged,
        failed,
        failed_within_30deg_of_z: fracture.failed_within_30deg_of_z,
        fragments: fracture.fragments.len(),
        fragment_volume_total: volumes.iter().sum(),
        fragment_volumes: volumes.iter().take(20).copied().collect(),
        volume: model.geo.iter().map(|g| g.volume).sum(),
        facet_strength_range: built.range,
        capped_strengths: built.capped,
        strength_limit: model.law.strength_limit(),
        energy: e,
        external_work: e.driven,
        max_balance_error: if scale > 0.0 { max_residual / scale } else { 0.0 },
        max_balance_error_to_peak: peak_balance,
        rejected_points: rejected,
        loop_seconds,
        setup_seconds,
        ns_per_tet_step: 1e9 * loop_seconds / (step.max(1) as f64 * model.tets.len().max(1) as f64),
        threads: model.threads_used(),
        precision: scene.precision,
        memory_bytes: model.memory_bytes(),
        insertion: None,
        final_dt: None,
        penalty: built.penalty,
        checkpoints: None,
        disk: Some(report),
    };
    if write {
        write_disk_outputs(scene, &rows, &summary, &model, &cmesh, time)?;
        output::write_text(
            &out.dir,
            "fragments.csv",
            &crate::fragments::csv(&fracture.fragments),
        )?;
    }
    Ok(DiskResult { rows, summary })
}

/// The load-displacement record as CSV (energy columns empty where not
/// computed).
pub fn disk_csv(rows: &[DiskRow]) -> String {
    let mut out = String::from(
        "step,time_s,approach_mm,load_n,sigma_mpa,upper_load_n,lower_load_n,damaged_facets,failed_facets,\
         platen_work_nmm,tet_energy_nmm,cohesive_energy_nmm,kinetic_energy_nmm,dissipated_nmm,balance_error\n",
    );
    for r in rows {
        let _ = write!(
            out,
            "{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{},{}",
            r.step, r.time, r.approach, r.load, r.sigma, r.upper, r.lower, r.damaged, r.failed
        );
        match r.energy {
            Some(e) => {
                let _ = writeln!(
                    out,
                    ",{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e}",
                    e.external, e.tets, e.cohesive, e.kinetic, e.dissipated, e.balance_error
                );
            }
            None => out.push_str(",,,,,,\n"),
        }
    }
    out
}

/// Writes a disk run's files (see [`run_disk`]).
fn write_disk_outputs(
    scene: &Scene,
    rows: &[DiskRow],
    summary: &Summary,
    model: &Model,
    cmesh: &CohesiveMesh,
    time: f64,
) -> Result<(), Error> {
    let dir = &scene.output.dir;
    output::write_text(dir, "load_displacement.csv", &disk_csv(rows))?;
    summary::write_summary_json(dir, scene, summary)?;
    if scene.output.vtu {
        let name = write_snapshot(dir, 0, model, cmesh)?;
        crate::vtu::write_pvd(&dir.join("snapshots.pvd"), &[(time, name.as_str())])?;
    }
    if scene.output.plot {
        let curve = Curve {
            label: "P, mean of the platens".into(),
            points: rows.iter().map(|r| (r.approach * 1e3, r.load)).collect(),
        };
        output::plot_curves(
            dir,
            "load_displacement",
            &PlotSpec {
                title: "Brazilian disk: load against the platens' approach",
                x_label: "approach (um)",
                y_label: "load P (N)",
            },
            &[curve],
        )?;
    }
    Ok(())
}
