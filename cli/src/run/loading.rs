//! The loading of the top face during the loop: the drive, and its
//! adaptation to the first damage (adaptive loading).

use hfdem_kernel::Real;
use serde::Serialize;

use super::damage::count_damage;
use super::observer::Needs;
use super::state::StepState;
use crate::drive::Drive;
use crate::solver::Model;

/// Steps between looks for the first damage while adaptive loading is fast.
pub const DAMAGE_CHECK: u64 = 10;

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

/// The drive of the top face and where it began to slow down.
#[derive(Debug, Clone, Copy)]
pub struct Loading {
    drive: Drive,
    height: f64,
    slow_down: Option<SlowDown>,
}

impl Loading {
    /// The loading of `drive` on a specimen of this height (mm).
    pub fn new(drive: Drive, height: f64) -> Self {
        Loading {
            drive,
            height,
            slow_down: None,
        }
    }

    /// Velocity of the top face at time `t` (mm/s).
    pub fn velocity(&self, t: f64) -> f64 {
        self.drive.velocity(t)
    }

    /// Where the slow-down began, if it did.
    pub fn slow_down(&self) -> Option<SlowDown> {
        self.slow_down
    }

    /// What the next look for the first damage needs of the step just
    /// begun: its state, every `DAMAGE_CHECK` steps while the face is fast.
    pub fn needs(&self, state: &StepState) -> Needs {
        Needs::state_if(self.drive.awaits_damage() && state.step.is_multiple_of(DAMAGE_CHECK))
    }

    /// Before the step after `state`: the first damage (looked for every
    /// `DAMAGE_CHECK` steps) starts the slow-down to v0. Done before a
    /// step, not after, since it sets that step's velocity (and the last
    /// step of a run has no next one to slow down).
    pub fn adapt<T: Real>(&mut self, state: &StepState, model: &Model<T>) {
        if self.drive.awaits_damage() && state.step.is_multiple_of(DAMAGE_CHECK) && count_damage(model).0 > 0
        {
            self.drive.damage_began(state.time);
            self.slow_down = Some(SlowDown {
                time: state.time,
                step: state.step,
                strain: model.u[model.top[0] as usize][2] / self.height,
            });
        }
    }
}
