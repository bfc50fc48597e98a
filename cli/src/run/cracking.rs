//! Extrinsic insertion in the loop (docs/theory.md#extrinsic-insertion):
//! the facets due are inserted each step before its forces, and the step
//! is cut to the one bounded by the inserted facets at the first
//! insertion (or the first closed crack, if earlier), for good.

use hfdem_kernel::Real;

use crate::Error;
use crate::solver::Model;
use crate::solver::extrinsic::{Extrinsic, InsertionReport};

/// Extrinsic insertion over a run, with the step rule it needs: the
/// bulk step until a facet that can open is inserted (or a crack
/// closes); from then on the step bounded by the inserted facets
/// ([`Extrinsic::bounded_critical_step`], computed once), failed facets
/// or not; a fraction of it while some facet is young
/// (docs/theory.md#extrinsic-insertion).
#[derive(Debug, Clone)]
pub struct Cracking {
    extrinsic: Extrinsic,
    /// The fraction of the critical step the run uses (`time.safety`).
    safety: f64,
    /// The fraction of the bounded step while a facet is young
    /// (`time.young_fraction`).
    young_fraction: f64,
    /// The step of the conforming model (s), set at the first step.
    bulk: Option<f64>,
    /// The bounded step (s), once computed.
    bounded: Option<f64>,
    /// The critical step it comes from (s).
    critical: f64,
}

impl Cracking {
    /// Insertion by `extrinsic`, the step a fraction `safety` of the
    /// critical one, and `young_fraction` of that while a facet is young.
    pub fn new(extrinsic: Extrinsic, safety: f64, young_fraction: f64) -> Self {
        Cracking {
            extrinsic,
            safety,
            young_fraction,
            bulk: None,
            bounded: None,
            critical: 0.0,
        }
    }

    /// Inserts the facets due at the model's displacements, and says which
    /// step comes next: `Some` new step (s) if it changes from `dt`, to
    /// the bounded one (from the first inserted facet that can act on), or
    /// a fraction of it (a facet young) and back.
    pub fn step<T: Real>(&mut self, model: &mut Model<T>, dt: f64) -> Result<Option<f64>, Error> {
        let bulk = *self.bulk.get_or_insert(dt);
        let done = self.extrinsic.step(model)?;
        // Once a node pair has split, the model is no longer the
        // conforming mesh whose bulk step it started with: a split node
        // keeps only its side's mass, and a tet whose facets have failed
        // vibrates faster than any mode of the conforming mesh. The
        // bounded step (every candidate facet inserted) bounds every
        // split state, failed facets included (removing a spring, or a
        // tie between nodes, lowers no Rayleigh quotient's bound), so it
        // stays from the first insertion on.
        let bounded = done.active || done.contact || self.bounded.is_some();
        let next = if bounded {
            let b = match self.bounded {
                Some(b) => b,
                None => {
                    self.critical = self.extrinsic.bounded_critical_step()?;
                    let b = (self.safety * self.critical).min(bulk);
                    self.bounded = Some(b);
                    b
                }
            };
            if done.young { self.young_fraction * b } else { b }
        } else {
            bulk
        };
        let changed = next != dt;
        self.extrinsic
            .record_step(bounded, done.young, changed, self.critical);
        Ok(changed.then_some(next))
    }

    /// What insertion did.
    pub fn report(&self) -> InsertionReport {
        self.extrinsic.report()
    }

    /// The insertion it drives.
    pub fn extrinsic(&self) -> &Extrinsic {
        &self.extrinsic
    }
}
