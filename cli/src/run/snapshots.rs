//! VTU snapshots of a run for its `.pvd` series: strain-spaced ones, the
//! failure snapshot at the first step after the peak whose stress is
//! below half the peak, and the final state.

use std::path::{Path, PathBuf};

use hfdem_kernel::Real;

use super::damage::{fragment_labels, tet_damage};
use super::observer::{Needs, Observer, StepView};
use super::state::StepState;
use crate::Error;
use crate::checkpoint::{Reader, Writer};
use crate::insertion::CohesiveMesh;
use crate::solver::Model;
use crate::vtu::{Encoding, Field, Vtu};

/// The failure snapshot needs a step of its own state, not fused with the
/// next update; the steps after the peak whose previous stress is below
/// this fraction of the peak are taken unfused so that it can fall on
/// any of them. (A fracture sheds the stress over many steps: one step
/// that fell from above this to below half the peak would take the
/// snapshot one step late.)
const FAILURE_WATCH: f64 = 0.75;

/// Observer that writes the snapshots and lists them.
#[derive(Debug, Clone)]
pub struct Snapshots<'a> {
    dir: PathBuf,
    cmesh: &'a CohesiveMesh,
    area: f64,
    /// Strain-spaced snapshots are taken (the scene asks for some).
    spaced: bool,
    /// Strain between strain-spaced snapshots.
    spacing: f64,
    /// Strain at which the next is due.
    next: f64,
    failure_taken: bool,
    /// (time, file name) of each snapshot written.
    list: Vec<(f64, String)>,
}

impl<'a> Snapshots<'a> {
    /// Snapshots in `dir` of a specimen of this cross-section (mm^2):
    /// `count` strain-spaced ones up to `onset_strain` (sigma_0 / E) and
    /// on at that spacing, the failure snapshot and the final one.
    pub fn new(dir: &Path, cmesh: &'a CohesiveMesh, area: f64, onset_strain: f64, count: usize) -> Self {
        let spacing = onset_strain / count.max(1) as f64;
        Snapshots {
            dir: dir.to_path_buf(),
            cmesh,
            area,
            spaced: count > 0,
            spacing,
            next: spacing,
            failure_taken: false,
            list: Vec::new(),
        }
    }

    /// (time, file name) of each snapshot written, in order.
    pub fn into_list(self) -> Vec<(f64, String)> {
        self.list
    }

    fn spaced_due(&self, s: &StepState) -> bool {
        self.spaced && s.strain >= self.next
    }

    fn take<T: Real>(&mut self, time: f64, model: &Model<T>) -> Result<(), Error> {
        let name = write_snapshot(&self.dir, self.list.len(), model, self.cmesh)?;
        self.list.push((time, name));
        Ok(())
    }
}

impl<T: Real> Observer<T> for Snapshots<'_> {
    fn needs(&self, s: &StepState) -> Needs {
        // A snapshot step's energies enter the energy balance (and the
        // row's energy columns if a row falls on it).
        if self.spaced_due(s) {
            return Needs::ENERGY;
        }
        let peak = s.peak;
        Needs::state_if(
            !self.failure_taken
                && peak.stress > 0.0
                && s.strain > peak.strain
                && s.reaction < FAILURE_WATCH * peak.stress * self.area,
        )
    }

    fn observe(&mut self, view: &StepView<'_, T>) -> Result<(), Error> {
        let (s, Some(model)) = (view.state, view.model) else {
            return Ok(());
        };
        if self.spaced_due(s) {
            self.take(s.time, model)?;
            self.next += self.spacing;
        }
        let post_peak = s.peak.stress > 0.0 && s.strain > s.peak.strain;
        if !self.failure_taken && post_peak && s.stress < 0.5 * s.peak.stress {
            self.failure_taken = true;
            self.take(s.time, model)?;
        }
        Ok(())
    }

    fn finish(&mut self, last: &StepView<'_, T>) -> Result<(), Error> {
        match last.model {
            Some(model) => self.take(last.state.time, model),
            None => Ok(()),
        }
    }

    /// The snapshots already written stay on disk: the checkpoint keeps
    /// their list and what is due next.
    fn save(&self, w: &mut Writer) {
        w.f64(self.next);
        w.bool(self.failure_taken);
        w.u64(self.list.len() as u64);
        for (t, name) in &self.list {
            w.f64(*t);
            w.bytes(name.as_bytes());
        }
    }

    fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), Error> {
        self.next = r.f64("next snapshot")?;
        self.failure_taken = r.bool("failure snapshot")?;
        let n = r.usize("snapshots")?;
        self.list.clear();
        for _ in 0..n {
            let t = r.f64("snapshot time")?;
            let name = r.bytes("snapshot name")?;
            let name =
                String::from_utf8(name.to_vec()).map_err(|_| r.mismatch("snapshot name", "not UTF-8"))?;
            self.list.push((t, name));
        }
        Ok(())
    }
}

/// Writes one VTU snapshot; returns its file name.
pub(super) fn write_snapshot<T: Real>(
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
