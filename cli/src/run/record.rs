//! The stress-strain record: a row at every curve sample (top and bottom
//! stress, damage counts, the energy account every `energy_every` rows)
//! and one at the final state.

use hfdem_kernel::Real;

use super::damage::count_damage;
use super::observer::{Needs, Observer, StepView};
use super::state::StepState;
use crate::Error;
use crate::output::{EnergyRow, Row};
use crate::solver::Model;

/// Observer that keeps the stress-strain record.
#[derive(Debug, Clone, Default)]
pub struct StressStrain {
    area: f64,
    energy_every: usize,
    rows: Vec<Row>,
}

impl StressStrain {
    /// An empty record of a specimen of this cross-section (mm^2), with
    /// the energies every `energy_every` rows.
    pub fn new(area: f64, energy_every: usize) -> Self {
        StressStrain {
            area,
            energy_every,
            rows: Vec::new(),
        }
    }

    /// The rows.
    pub fn into_rows(self) -> Vec<Row> {
        self.rows
    }

    fn push<T: Real>(&mut self, s: &StepState, model: &Model<T>) {
        let bottom_stress = -model.force_z(&model.bottom) / self.area;
        let (damaged, failed) = count_damage(model);
        // The energies of any step that computed them, asked for by this
        // record or not.
        let energy = s.energy.map(|e| EnergyRow {
            external: s.work,
            tets: e.tets,
            cohesive: e.cohesive,
            kinetic: e.kinetic,
            dissipated: e.dissipated,
            balance_error: s.balance_error,
        });
        self.rows.push(Row {
            step: s.step,
            time: s.time,
            strain: s.strain,
            stress: s.stress,
            bottom_stress,
            damaged,
            failed,
            energy,
        });
    }
}

impl<T: Real> Observer<T> for StressStrain {
    fn needs(&self, state: &StepState) -> Needs {
        if !state.sampled {
            Needs::NOTHING
        } else if self.rows.len().is_multiple_of(self.energy_every) {
            Needs::ENERGY
        } else {
            Needs::STATE
        }
    }

    fn observe(&mut self, view: &StepView<'_, T>) -> Result<(), Error> {
        if let (true, Some(model)) = (view.state.sampled, view.model) {
            self.push(view.state, model);
        }
        Ok(())
    }

    fn finish(&mut self, last: &StepView<'_, T>) -> Result<(), Error> {
        if let Some(model) = last.model {
            self.push(last.state, model);
        }
        Ok(())
    }
}
