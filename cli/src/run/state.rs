//! What the loop measures at each step: the state every observer,
//! monitor and stop criterion reads, whatever it writes.

use crate::Error;
use crate::checkpoint::{Reader, Writer};
use crate::solver::Energy;

/// The largest stress of any step and where it was.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Peak {
    /// Engineering stress (MPa); 0 before the first positive stress.
    pub stress: f64,
    /// Engineering strain.
    pub strain: f64,
    /// Index of the row of the stress-strain record at or last before
    /// it (the modulus fit uses the rows up to it).
    pub sample: usize,
}

/// The measured state of the latest step.
///
/// The loop asks what is needed of a step once the nodes have moved but
/// before the forces are computed: then `step`, `time`, `strain` and
/// `sampled` are this step's, while `reaction`, `stress`, `work`, `peak`
/// and the energies are still the previous step's. Observers, monitors
/// and stop criteria see it whole, after the forces.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepState {
    /// Steps taken.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Engineering strain: top displacement / Lz.
    pub strain: f64,
    /// Top reaction (N), with the inertia of the driven nodes during a ramp.
    pub reaction: f64,
    /// Engineering stress: `reaction` / (Lx Ly) (MPa).
    pub stress: f64,
    /// External work done by the top face (N mm), by the trapezoid rule;
    /// it starts at the top face's initial kinetic energy.
    pub work: f64,
    /// This step is a sample of the stress-strain curve: the first step
    /// at least one sample spacing of strain past the last sample.
    pub sampled: bool,
    /// Samples taken before this one (this one's index if `sampled`).
    pub samples: usize,
    /// The largest stress of any step so far (this step's included).
    pub peak: Peak,
    /// This step's energies (kinetic included), when something asked
    /// for them.
    pub energy: Option<Energy>,
    /// With `energy`: `(work - total) / energy_scale`.
    pub balance_error: f64,
    /// With `energy`: the largest of |work| and the total energy measured
    /// so far in the run, which the balance error is relative to.
    pub energy_scale: f64,
}

impl StepState {
    /// Appends the state to a checkpoint.
    pub fn save(&self, w: &mut Writer) {
        w.u64(self.step);
        w.f64(self.time);
        w.f64(self.strain);
        w.f64(self.reaction);
        w.f64(self.stress);
        w.f64(self.work);
        w.bool(self.sampled);
        w.u64(self.samples as u64);
        w.f64(self.peak.stress);
        w.f64(self.peak.strain);
        w.u64(self.peak.sample as u64);
        save_energy(w, self.energy);
        w.f64(self.balance_error);
        w.f64(self.energy_scale);
    }

    /// The state [`StepState::save`] wrote.
    pub fn restore(r: &mut Reader<'_>) -> Result<Self, Error> {
        Ok(StepState {
            step: r.u64("step")?,
            time: r.f64("time")?,
            strain: r.f64("strain")?,
            reaction: r.f64("reaction")?,
            stress: r.f64("stress")?,
            work: r.f64("work")?,
            sampled: r.bool("sampled")?,
            samples: r.usize("samples")?,
            peak: Peak {
                stress: r.f64("peak stress")?,
                strain: r.f64("peak strain")?,
                sample: r.usize("peak sample")?,
            },
            energy: restore_energy(r)?,
            balance_error: r.f64("balance error")?,
            energy_scale: r.f64("energy scale")?,
        })
    }
}

/// Appends an optional energy account to a checkpoint.
pub fn save_energy(w: &mut Writer, e: Option<Energy>) {
    w.bool(e.is_some());
    let e = e.unwrap_or_default();
    for x in [
        e.tets,
        e.cohesive,
        e.kinetic,
        e.dissipated,
        e.other,
        e.inserted,
        e.driven,
    ] {
        w.f64(x);
    }
    w.u64(e.damaged_closed as u64);
}

/// The optional energy account [`save_energy`] wrote.
pub fn restore_energy(r: &mut Reader<'_>) -> Result<Option<Energy>, Error> {
    let some = r.bool("energy")?;
    let e = Energy {
        tets: r.f64("tet energy")?,
        cohesive: r.f64("cohesive energy")?,
        kinetic: r.f64("kinetic energy")?,
        dissipated: r.f64("dissipated energy")?,
        other: r.f64("other energy")?,
        inserted: r.f64("inserted energy")?,
        driven: r.f64("contributors' work")?,
        damaged_closed: r.usize("damaged points in contact")?,
    };
    Ok(some.then_some(e))
}
