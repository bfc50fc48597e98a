//! Monitors of the explicit loop: a step whose reaction or energy is not
//! finite, or whose energy grows with no work to feed it, ends the run
//! as unstable.

use super::state::StepState;
use crate::Error;

/// Checks a measured step for instability.
pub fn stability(state: &StepState) -> Result<(), Error> {
    let unstable = |reason: String| Error::Unstable {
        step: state.step,
        time: state.time,
        reason,
    };
    if !state.stress.is_finite() {
        return Err(unstable("non-finite top reaction".into()));
    }
    let Some(energy) = &state.energy else {
        return Ok(());
    };
    let total = energy.total();
    if !total.is_finite() {
        return Err(unstable("non-finite energy".into()));
    }
    // Energy growing with no work to feed it: instability.
    let (work, scale) = (energy.supplied(state.work), state.energy_scale);
    if scale > 0.0
        && total > 2.0 * work.abs() + 1e-6 * scale
        && state.step > 100
        && state.balance_error < -0.5
    {
        return Err(unstable(format!(
            "energy {total:.3e} N mm exceeds twice the energy supplied (external work, \
             and insertion's if any) {work:.3e} N mm"
        )));
    }
    Ok(())
}
