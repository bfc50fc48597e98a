//! When the loop stops: the specimen broken after the peak, the end
//! strain, the end time.

use hfdem_kernel::Real;
use serde::Serialize;

use super::damage::{count_damage, fragment_labels};
use super::observer::{Needs, StepView};
use super::state::StepState;
use crate::insertion::CohesiveMesh;
use crate::scene::Loading;
use crate::solver::Model;

/// Steps between fragment counts while the specimen is unloaded after the peak.
pub(super) const FRAGMENT_CHECK: u64 = 50;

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

/// The stop criteria of a scene's loading.
#[derive(Debug, Clone, Copy)]
pub struct StopCriteria<'a> {
    cmesh: &'a CohesiveMesh,
    area: f64,
    stop_fraction: f64,
    post_peak_strain: f64,
    end_strain: f64,
    end_time: f64,
}

impl<'a> StopCriteria<'a> {
    /// The criteria of `loading` on a specimen of this cross-section (mm^2).
    pub fn new(loading: &Loading, cmesh: &'a CohesiveMesh, area: f64) -> Self {
        StopCriteria {
            cmesh,
            area,
            stop_fraction: loading.stop_fraction,
            post_peak_strain: loading.post_peak_strain,
            end_strain: loading.end_strain,
            end_time: loading.end_time,
        }
    }

    /// The steps that are checked need their state: every
    /// `FRAGMENT_CHECK`-th, and those at the end strain or time.
    pub fn needs(&self, state: &StepState) -> Needs {
        Needs::state_if(
            state.step.is_multiple_of(FRAGMENT_CHECK) || self.at_end_strain(state) || self.at_end_time(state),
        )
    }

    /// Why the loop stops after this step, if it does.
    pub fn met<T: Real>(&self, view: &StepView<'_, T>) -> Option<StopReason> {
        let state = view.state;
        if view.model.is_some_and(|model| self.broken(state, model)) {
            Some(StopReason::PostPeakDrop)
        } else if self.at_end_strain(state) {
            Some(StopReason::EndStrain)
        } else if self.at_end_time(state) {
            Some(StopReason::EndTime)
        } else {
            None
        }
    }

    /// Broken: both faces unloaded (the bottom lags the top by a wave
    /// transit) and the specimen in two pieces, checked every
    /// FRAGMENT_CHECK steps while unloaded; past twice the peak strain
    /// every crack link has opened far beyond delta_c, so stop anyway;
    /// never before `post_peak_strain` times the strain at the peak.
    fn broken<T: Real>(&self, s: &StepState, model: &Model<T>) -> bool {
        let (peak, fraction) = (s.peak, self.stop_fraction);
        peak.stress > 0.0
            && s.strain > peak.strain
            && s.strain >= self.post_peak_strain * peak.strain
            && fraction > 0.0
            && s.stress < fraction * peak.stress
            && (-model.force_z(&model.bottom) / self.area) < fraction * peak.stress
            && s.step.is_multiple_of(FRAGMENT_CHECK)
            && count_damage(model).1 > 0
            && (s.strain > 2.0 * peak.strain || fragment_labels(model, self.cmesh).1 >= 2)
    }

    fn at_end_strain(&self, state: &StepState) -> bool {
        state.strain >= self.end_strain
    }

    fn at_end_time(&self, state: &StepState) -> bool {
        self.end_time > 0.0 && state.time >= self.end_time
    }
}
