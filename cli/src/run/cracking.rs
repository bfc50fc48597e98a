//! Extrinsic insertion in the loop (docs/theory.md#extrinsic-insertion):
//! the facets due are inserted each step before its forces, and the step
//! is cut to the one bounded by the inserted facets at the first
//! insertion (or the first closed crack, if earlier).

use hfdem_kernel::Real;

use crate::Error;
use crate::solver::Model;
use crate::solver::extrinsic::{Extrinsic, InsertionReport};

/// Extrinsic insertion over a run, with the step rule it needs.
#[derive(Debug, Clone)]
pub struct Cracking {
    extrinsic: Extrinsic,
    /// The fraction of the critical step the run uses (`time.safety`).
    safety: f64,
    /// The step bounded by the inserted facets is in use.
    bounded: bool,
}

impl Cracking {
    /// Insertion by `extrinsic`, the step a fraction `safety` of the
    /// critical one.
    pub fn new(extrinsic: Extrinsic, safety: f64) -> Self {
        Cracking {
            extrinsic,
            safety,
            bounded: false,
        }
    }

    /// Inserts the facets due at the model's displacements. Returns the
    /// new, smaller step (s) at the first insertion (or closed crack) if
    /// the inserted facets bound the step below `dt` (see
    /// [`Extrinsic::bounded_critical_step`]).
    pub fn step<T: Real>(&mut self, model: &mut Model<T>, dt: f64) -> Result<Option<f64>, Error> {
        let done = self.extrinsic.step(model)?;
        if self.bounded || (done.inserted == 0 && !done.contact) {
            return Ok(None);
        }
        self.bounded = true;
        let critical = self.extrinsic.bounded_critical_step()?;
        self.extrinsic.bounded_step_began(critical);
        let bounded = self.safety * critical;
        Ok((bounded < dt).then_some(bounded))
    }

    /// What insertion did.
    pub fn report(&self) -> InsertionReport {
        self.extrinsic.report()
    }
}
