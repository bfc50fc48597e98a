//! The loading of the top face during the loop: the drive, and its
//! adaptation to the first damage (adaptive loading).

use hfdem_kernel::Real;
use serde::Serialize;

use super::damage::count_damage;
use super::observer::Needs;
use super::state::StepState;
use crate::Error;
use crate::checkpoint::{Reader, Writer};
use crate::drive::Drive;
use crate::scene::{Ends, InitialVelocity};
use crate::solver::Model;
use crate::solver::constraints::{Component, component};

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
    ends: Ends,
    initial: InitialVelocity,
    slow_down: Option<SlowDown>,
}

impl Loading {
    /// The loading of `drive` on a specimen of this height (mm), on the
    /// driven `ends`, from the `initial` velocity field.
    pub fn new(drive: Drive, height: f64, ends: Ends, initial: InitialVelocity) -> Self {
        Loading {
            drive,
            height,
            ends,
            initial,
            slow_down: None,
        }
    }

    /// Velocity of the top face at time `t` (mm/s): the drive's, or half
    /// of it when both ends are driven (the bottom moves at minus it).
    pub fn velocity(&self, t: f64) -> f64 {
        self.drive.velocity(t) * self.ends.top_share()
    }

    /// Which ends are driven.
    pub fn ends(&self) -> Ends {
        self.ends
    }

    /// Sets the starting velocities: the driven faces' (the bottom's only
    /// when both ends are driven), and with `initial = linear` every free
    /// node's z between them, linear in its reference z. Returns the top
    /// face's.
    pub fn start<T: Real>(&self, model: &mut Model<T>) -> f64 {
        let v_top = self.velocity(0.0);
        if let Some(e) = model.expansion() {
            let linear = self.initial == InitialVelocity::Linear;
            for i in 0..model.v.len() {
                let g = e.scale(&model.x0[i]);
                let flag = model.bc()[i];
                for (d, g) in g.iter().enumerate() {
                    if linear || component(flag, d) != Component::Free {
                        model.v[i][d] = v_top * g;
                    }
                }
            }
            return v_top;
        }
        let v_bottom = match self.ends {
            Ends::Top => 0.0,
            Ends::Both | Ends::Expansion => -v_top,
        };
        if self.initial == InitialVelocity::Linear {
            let z0 = model.bottom.first().map_or(0.0, |i| model.x0[*i as usize][2]);
            for i in 0..model.v.len() {
                if component(model.bc()[i], 2) == Component::Free {
                    let s = (model.x0[i][2] - z0) / self.height;
                    model.v[i][2] = v_bottom + (v_top - v_bottom) * s;
                }
            }
        }
        for i in &model.top {
            model.v[*i as usize][2] = v_top;
        }
        if self.ends != Ends::Top {
            for i in &model.bottom {
                model.v[*i as usize][2] = v_bottom;
            }
        }
        v_top
    }

    /// Where the slow-down began, if it did.
    pub fn slow_down(&self) -> Option<SlowDown> {
        self.slow_down
    }

    /// Appends what the loading has learnt during the run (the slow-down)
    /// to a checkpoint.
    pub fn save(&self, w: &mut Writer) {
        w.opt_f64(self.drive.slow_start());
        w.bool(self.slow_down.is_some());
        let s = self.slow_down.unwrap_or(SlowDown {
            time: 0.0,
            step: 0,
            strain: 0.0,
        });
        w.f64(s.time);
        w.u64(s.step);
        w.f64(s.strain);
    }

    /// Restores what [`Loading::save`] wrote.
    pub fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), Error> {
        if let Some(t) = r.opt_f64("slow-down start")? {
            self.drive.damage_began(t);
        }
        let some = r.bool("slow-down")?;
        let s = SlowDown {
            time: r.f64("slow-down time")?,
            step: r.u64("slow-down step")?,
            strain: r.f64("slow-down strain")?,
        };
        self.slow_down = some.then_some(s);
        Ok(())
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
                strain: model.elongation() / self.height,
            });
        }
    }
}
