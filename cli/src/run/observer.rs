//! Observers of the explicit loop: what they need of a step, what they
//! are shown of it, and the trait they implement.

use std::ops::BitOr;

use hfdem_kernel::Real;

use super::state::StepState;
use crate::Error;
use crate::checkpoint::{Reader, Writer};
use crate::solver::Model;

/// What a step must keep for its observers.
///
/// A step nobody needs is fused with the next step's node update (one
/// pass over the nodes, bitwise the same): its forces and reactions are
/// measured, but the model's state has moved on by the time it is
/// observed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Needs {
    /// The model as this step left it (not fused with the next update).
    pub state: bool,
    /// The energies as well (which implies `state`).
    pub energy: bool,
}

impl Needs {
    /// Nothing: the step may be fused.
    pub const NOTHING: Needs = Needs {
        state: false,
        energy: false,
    };
    /// The model's state.
    pub const STATE: Needs = Needs {
        state: true,
        energy: false,
    };
    /// The model's state and its energies.
    pub const ENERGY: Needs = Needs {
        state: true,
        energy: true,
    };

    /// [`Needs::STATE`] if `yes`, else [`Needs::NOTHING`].
    pub fn state_if(yes: bool) -> Needs {
        if yes { Needs::STATE } else { Needs::NOTHING }
    }
}

impl BitOr for Needs {
    type Output = Needs;

    fn bitor(self, other: Needs) -> Needs {
        Needs {
            state: self.state || other.state,
            energy: self.energy || other.energy,
        }
    }
}

/// A read-only view of a step.
#[derive(Debug, Clone, Copy)]
pub struct StepView<'a, T = f64> {
    /// The measured state.
    pub state: &'a StepState,
    /// The model as the step left it; `None` on a fused step, whose nodes
    /// have already taken the next update.
    pub model: Option<&'a Model<T>>,
}

/// Something the loop feeds every step: an output, a record, a report.
pub trait Observer<T: Real> {
    /// What this observer needs of the step whose nodes have just moved
    /// (see [`StepState`] for which fields are already this step's).
    fn needs(&self, _state: &StepState) -> Needs {
        Needs::NOTHING
    }

    /// Looks at a step. The view carries the model on every step that
    /// someone needed, so also on the steps this observer asked for.
    fn observe(&mut self, view: &StepView<'_, T>) -> Result<(), Error>;

    /// Looks at the final state after the loop stopped (model and
    /// energies always present).
    fn finish(&mut self, _last: &StepView<'_, T>) -> Result<(), Error> {
        Ok(())
    }

    /// Appends what this observer has gathered to a run's checkpoint
    /// (nothing by default).
    fn save(&self, _w: &mut Writer) {}

    /// Restores what [`Observer::save`] wrote.
    fn restore(&mut self, _r: &mut Reader<'_>) -> Result<(), Error> {
        Ok(())
    }
}
