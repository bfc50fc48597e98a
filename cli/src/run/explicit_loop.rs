//! The explicit loop: step, monitor, observe, stop. Outputs are
//! observers it feeds; it knows nothing of files or formats.

use hfdem_kernel::Real;

use super::checkpoints::Checkpoints;
use super::monitor;
use super::observer::{Needs, Observer};
use super::state::StepState;
use super::stepper::Stepper;
use super::stop::{StopCriteria, StopReason};
use crate::Error;
use crate::solver::Model;

/// Steps `model` until a stop criterion is met, feeding every step to the
/// observers, then the final state; writes the `checkpoints` due on the
/// way.
pub fn explicit_loop<T: Real>(
    model: &mut Model<T>,
    stepper: &mut Stepper,
    criteria: &StopCriteria<'_>,
    observers: &mut [&mut dyn Observer<T>],
    mut checkpoints: Option<&mut Checkpoints>,
) -> Result<StopReason, Error> {
    let stop = loop {
        let view = stepper.step(model, |state| needs(state, criteria, observers))?;
        monitor::stability(view.state)?;
        for observer in observers.iter_mut() {
            observer.observe(&view)?;
        }
        if let Some(stop) = criteria.met(&view) {
            break stop;
        }
        if let Some(c) = checkpoints.as_deref_mut() {
            c.after_step(model, stepper, observers)?;
        }
    };
    let last = stepper.finish(model);
    for observer in observers.iter_mut() {
        observer.finish(&last)?;
    }
    Ok(stop)
}

/// What the stop criteria and the observers need of the step just begun.
fn needs<T: Real>(
    state: &StepState,
    criteria: &StopCriteria<'_>,
    observers: &[&mut dyn Observer<T>],
) -> Needs {
    observers
        .iter()
        .fold(criteria.needs(state), |needs, o| needs | o.needs(state))
}
