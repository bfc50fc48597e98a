//! What a run reports (`summary.json`) and the files it writes:
//! `stress_strain.csv`, `summary.json`, `snapshots.pvd` and the plot.

use std::path::Path;

use serde::Serialize;

use super::loading::SlowDown;
use super::setup::TimeStep;
use super::stop::StopReason;
use crate::Error;
use crate::output::{self, Curve, PlotSpec, Row};
use crate::scene::{Precision, Scene};
use crate::solver::Energy;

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
    /// Tensile strength: the peak engineering stress (MPa). Called
    /// `strength` in summaries written before the rename.
    pub peak_stress: f64,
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
    /// Facet strengths: smallest and largest sampled (MPa). Called
    /// `strength_range` in summaries written before the rename.
    pub facet_strength_range: [f64; 2],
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
    /// The same, over the energy rows up to the peak stress: the post-peak
    /// phase adds the energy error of damaged facets in contact
    /// (docs/theory.md#why-the-rate-study-stops-at-the-post-peak-drop).
    pub max_balance_error_to_peak: f64,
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
    /// With extrinsic insertion: what it did (the facets of the mesh
    /// that could crack, those inserted, when, and what it cost).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub insertion: Option<crate::solver::extrinsic::InsertionReport>,
    /// The step at the end of the run (s): `time_step.dt`, or the
    /// contact-bounded step once a crack closed (extrinsic insertion).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_dt: Option<f64>,
    /// With `cohesive.penalty = "scaled"`: alpha, the element heights and
    /// the penalties they gave.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penalty: Option<crate::scaled_penalty::PenaltyReport>,
    /// With `output.checkpoint_every`: what the checkpoints cost, and the
    /// step the run last resumed from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoints: Option<super::checkpoints::CheckpointReport>,
    /// The Brazilian disk test's results, for a disk run only
    /// (docs/theory.md#brazilian-disk).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub disk: Option<super::press::DiskReport>,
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

/// `summary.json` in `dir`: the scene and the summary (tension and disk
/// runs alike).
pub(crate) fn write_summary_json(dir: &Path, scene: &Scene, summary: &Summary) -> Result<(), Error> {
    #[derive(Serialize)]
    struct Doc<'a> {
        scene: &'a Scene,
        summary: &'a Summary,
    }
    let json = serde_json::to_string_pretty(&Doc { scene, summary })
        .map_err(|e| Error::io(dir, std::io::Error::other(e)))?;
    output::write_text(dir, "summary.json", &json)?;
    Ok(())
}

/// The mean area of the cohesive mesh's facets (mm^2; 0 without any).
pub(crate) fn mean_facet_area(cmesh: &crate::insertion::CohesiveMesh) -> f64 {
    if cmesh.cohesive.is_empty() {
        0.0
    } else {
        cmesh.cohesive.iter().map(|c| c.area).sum::<f64>() / cmesh.cohesive.len() as f64
    }
}

/// Writes a run's files to `dir`: the stress-strain CSV, `summary.json`
/// (scene and summary), the `.pvd` series of `snapshots` (time, file
/// name) if any, and the stress-strain plot if the scene asks for it.
pub fn write_outputs(
    dir: &Path,
    scene: &Scene,
    rows: &[Row],
    summary: &Summary,
    snapshots: &[(f64, String)],
) -> Result<(), Error> {
    output::write_text(dir, "stress_strain.csv", &output::rows_csv(rows))?;
    write_summary_json(dir, scene, summary)?;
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

#[cfg(test)]
mod tests {
    use super::fixture::example;

    #[test]
    fn summary_names_say_what_they_are() {
        let v = serde_json::to_value(example()).unwrap();
        assert_eq!(v["peak_stress"], 421.5);
        assert_eq!(v["facet_strength_range"][1], 570.2);
        assert!(v.get("strength").is_none() && v.get("strength_range").is_none());
    }
}

/// A summary for tests.
#[cfg(test)]
pub(crate) mod fixture {
    use super::*;

    /// A summary with round values, for the tests of its readers.
    pub(crate) fn example() -> Summary {
        Summary {
            tets: 1,
            nodes: 4,
            cohesive: 0,
            mean_facet_area: 0.0,
            size: [1.0; 3],
            time_step: TimeStep::default(),
            steps: 10,
            time: 1e-8,
            stop: StopReason::EndStrain,
            slow_down: None,
            peak_stress: 421.5,
            strain_at_peak: 1.3e-3,
            modulus: None,
            modulus_fit: "",
            damaged: 0,
            failed: 0,
            failed_within_30deg_of_z: 0,
            crack: Crack::default(),
            fragments: 1,
            fragment_volumes: vec![1.0],
            fragment_volume_total: 1.0,
            volume: 1.0,
            facet_strength_range: [207.5, 570.2],
            capped_strengths: 0,
            strength_limit: 1917.0,
            energy: Energy::default(),
            external_work: 0.0,
            max_balance_error: 0.0,
            max_balance_error_to_peak: 0.0,
            rejected_points: 0,
            loop_seconds: 0.0,
            setup_seconds: 0.0,
            ns_per_tet_step: 0.0,
            threads: 1,
            precision: Precision::F64,
            memory_bytes: 0,
            insertion: None,
            final_dt: None,
            penalty: None,
            checkpoints: None,
            disk: None,
        }
    }
}
