//! Progress reports of a running loop (progress bars, quiet runs).

use hfdem_kernel::Real;

use super::observer::{Observer, StepView};
use crate::Error;

/// Observer of a running loop (progress bars, quiet runs).
pub trait Progress {
    /// Called now and then with the current strain, stress (MPa) and step.
    fn update(&mut self, strain: f64, stress: f64, step: u64);
}

/// A progress observer that does nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Progress for Quiet {
    fn update(&mut self, _: f64, _: f64, _: u64) {}
}

/// Observer that reports every curve sample to a [`Progress`].
pub struct Reporter<'a>(pub &'a mut dyn Progress);

impl std::fmt::Debug for Reporter<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Reporter")
    }
}

impl<T: Real> Observer<T> for Reporter<'_> {
    fn observe(&mut self, view: &StepView<'_, T>) -> Result<(), Error> {
        let s = view.state;
        if s.sampled {
            self.0.update(s.strain, s.stress, s.step);
        }
        Ok(())
    }
}
