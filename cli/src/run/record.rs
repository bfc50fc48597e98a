//! The stress-strain record: a row at every curve sample (top and bottom
//! stress, damage counts, the energy account every `energy_every` rows)
//! and one at the final state.

use hfdem_kernel::Real;

use super::damage::count_damage;
use super::observer::{Needs, Observer, StepView};
use super::state::StepState;
use crate::Error;
use crate::checkpoint::{Reader, Writer};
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
            damaged_closed: e.damaged_closed,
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

    fn save(&self, w: &mut Writer) {
        w.u64(self.rows.len() as u64);
        for r in &self.rows {
            w.u64(r.step);
            w.f64(r.time);
            w.f64(r.strain);
            w.f64(r.stress);
            w.f64(r.bottom_stress);
            w.u64(r.damaged as u64);
            w.u64(r.failed as u64);
            w.bool(r.energy.is_some());
            let e = r.energy.unwrap_or_default();
            for x in [
                e.external,
                e.tets,
                e.cohesive,
                e.kinetic,
                e.dissipated,
                e.balance_error,
            ] {
                w.f64(x);
            }
            w.u64(e.damaged_closed as u64);
        }
    }

    fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), Error> {
        let n = r.usize("curve rows")?;
        self.rows.clear();
        for _ in 0..n {
            let mut row = Row {
                step: r.u64("row step")?,
                time: r.f64("row time")?,
                strain: r.f64("row strain")?,
                stress: r.f64("row stress")?,
                bottom_stress: r.f64("row bottom stress")?,
                damaged: r.usize("row damaged")?,
                failed: r.usize("row failed")?,
                energy: None,
            };
            let some = r.bool("row energy")?;
            let e = EnergyRow {
                external: r.f64("row external work")?,
                tets: r.f64("row tet energy")?,
                cohesive: r.f64("row cohesive energy")?,
                kinetic: r.f64("row kinetic energy")?,
                dissipated: r.f64("row dissipated energy")?,
                balance_error: r.f64("row balance error")?,
                damaged_closed: r.usize("row damaged points in contact")?,
            };
            row.energy = some.then_some(e);
            self.rows.push(row);
        }
        Ok(())
    }
}
