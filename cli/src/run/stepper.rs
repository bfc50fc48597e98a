//! The explicit step of a run and its measured state: time, strain, the
//! top reaction, the external work, the curve samples and their peak, the
//! energy balance. It knows nothing of outputs: it asks what a step must
//! keep, and fuses the step with the next node update when nothing.

use std::time::Instant;

use hfdem_kernel::Real;

use super::cracking::Cracking;
use super::loading::{Loading, SlowDown};
use super::observer::{Needs, StepView};
use super::state::{Peak, StepState};
use crate::Error;
use crate::checkpoint::{Reader, Writer};
use crate::scene::Ends;
use crate::solver::Model;
use crate::solver::extrinsic::InsertionReport;

/// The explicit time stepper of a run.
#[derive(Debug)]
pub struct Stepper {
    dt: f64,
    height: f64,
    area: f64,
    loading: Loading,
    /// Strain between curve samples.
    sample_strain: f64,
    /// Strain at which the next sample is due.
    next_sample: f64,
    /// Top-face velocity of the last step.
    v_prev: f64,
    /// The bottom face's reaction (N) at the last step when both ends
    /// are driven, under uniform expansion the driven nodes' reaction on
    /// their drive ([`Model::expansion_reaction`]); else 0.
    bottom_reaction: f64,
    /// The last step's forces took this step's node update (the last
    /// step was fused).
    fused: bool,
    /// Largest |work - total energy| seen.
    max_residual: f64,
    /// [`Stepper::max_balance_error`] as it stood at the peak stress.
    peak_balance: f64,
    /// Cohesive points the kernel rejected.
    rejected: usize,
    started: Instant,
    /// Loop wall time of the run before a resume (s).
    seconds_before: f64,
    seconds: f64,
    state: StepState,
    /// Extrinsic insertion, if the run has it.
    cracking: Option<Cracking>,
}

impl Stepper {
    /// The initial state: forces at rest, the top face at its starting
    /// velocity (v0, or 0 with a ramp), an initial condition whose
    /// kinetic energy counts as work done on the specimen, not an impulse
    /// in the first step's reaction. Curve samples are `sample_strain`
    /// apart, the first one at the first step.
    pub fn start<T: Real>(
        model: &mut Model<T>,
        loading: Loading,
        dt: f64,
        sample_strain: f64,
        cracking: Option<Cracking>,
    ) -> Self {
        let started = Instant::now();
        let (_, rejected) = model.compute_forces(true);
        let v_start = loading.start(model);
        let work = model.kinetic(dt);
        Stepper {
            dt,
            height: model.size[2],
            area: model.size[0] * model.size[1],
            loading,
            sample_strain,
            next_sample: 0.0,
            v_prev: v_start,
            bottom_reaction: 0.0,
            fused: false,
            max_residual: 0.0,
            peak_balance: 0.0,
            rejected,
            started,
            seconds_before: 0.0,
            seconds: 0.0,
            state: StepState {
                work,
                ..StepState::default()
            },
            cracking,
        }
    }

    /// One explicit step: the nodes move (unless the last step's forces
    /// moved them), the facets due are inserted (extrinsic insertion),
    /// `needs` says what the step must keep, the forces are computed (with
    /// the next node update if nothing), then the top reaction, the work
    /// and, if asked, the energies are measured. Fails only if an
    /// insertion cannot rebuild the model.
    pub fn step<'a, T: Real>(
        &'a mut self,
        model: &'a mut Model<T>,
        needs: impl FnOnce(&StepState) -> Needs,
    ) -> Result<StepView<'a, T>, Error> {
        let dt = self.dt;
        self.loading.adapt(&self.state, model);
        let v_top = self.loading.velocity(self.state.time + 0.5 * dt);
        if !self.fused {
            model.advance(dt, v_top);
        }
        // The displacements are this step's: insert, before its forces.
        let new_dt = match self.cracking.as_mut() {
            Some(c) => c.step(model, dt)?,
            None => None,
        };
        let s = &mut self.state;
        s.time += dt;
        s.step += 1;
        s.strain = model.elongation() / self.height;
        s.sampled = s.strain >= self.next_sample;
        s.energy = None;
        let needs = needs(s) | self.loading.needs(s);
        // A change of step needs this step's forces before the update.
        self.fused = !needs.state && new_dt.is_none();
        let (energy, rejected) = if self.fused {
            let next_v_top = self.loading.velocity(s.time + 0.5 * dt);
            (None, model.forces_then_advance(dt, next_v_top))
        } else {
            let (energy, rejected) = model.compute_forces(needs.energy);
            (needs.energy.then_some(energy), rejected)
        };
        self.rejected += rejected;
        // Top reaction, with the inertia of the driven nodes during a ramp.
        let accel = (v_top - self.v_prev) / dt;
        self.v_prev = v_top;
        let inertia: f64 = if accel != 0.0 {
            model.top.iter().map(|i| model.mass[*i as usize]).sum::<f64>() * accel
        } else {
            0.0
        };
        let reaction = model.force_z(&model.top) + inertia;
        if self.loading.ends() == Ends::Expansion {
            // Every driven component works.
            let driven = model.expansion_reaction(accel);
            s.work += 0.5 * (driven + self.bottom_reaction) * v_top * dt;
            self.bottom_reaction = driven;
        } else {
            s.work += 0.5 * (reaction + s.reaction) * v_top * dt;
        }
        if self.loading.ends() == Ends::Both {
            // The bottom face moves at -v_top: its reaction's work.
            let mass: f64 = model.bottom.iter().map(|i| model.mass[*i as usize]).sum();
            let bottom = model.force_z(&model.bottom) - mass * accel;
            s.work -= 0.5 * (bottom + self.bottom_reaction) * v_top * dt;
            self.bottom_reaction = bottom;
        }
        s.reaction = reaction;
        s.stress = reaction / self.area;
        if let Some(mut energy) = energy {
            energy.kinetic = model.kinetic(dt);
            self.account(energy);
        }
        if self.state.stress > self.state.peak.stress {
            self.peak_balance = self.max_balance_error();
        }
        let s = &mut self.state;
        // The peak from every step, not only the samples: its row is this
        // step's if sampled, else the last one written before it.
        if s.stress > s.peak.stress {
            s.peak = Peak {
                stress: s.stress,
                strain: s.strain,
                sample: if s.sampled {
                    s.samples
                } else {
                    s.samples.saturating_sub(1)
                },
            };
        }
        if s.sampled {
            self.next_sample = s.strain + self.sample_strain;
            s.samples += 1;
        }
        if let Some(new_dt) = new_dt {
            model.change_step(dt, new_dt);
            self.dt = new_dt;
        }
        Ok(StepView {
            state: &self.state,
            model: (!self.fused).then_some(&*model),
        })
    }

    /// What extrinsic insertion did, if the run has it.
    pub fn insertion(&self) -> Option<InsertionReport> {
        self.cracking.as_ref().map(Cracking::report)
    }

    /// The step in use (s): the initial one, or the one bounded by the inserted facets
    /// once a crack closed.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The final state after the last step: its forces and energies
    /// computed again, the balance closed, the loop's wall time taken.
    pub fn finish<'a, T: Real>(&'a mut self, model: &'a mut Model<T>) -> StepView<'a, T> {
        let (mut energy, _) = model.compute_forces(true);
        energy.kinetic = model.kinetic(self.dt);
        self.account(energy);
        let s = &mut self.state;
        s.sampled = false;
        s.strain = model.elongation() / self.height;
        self.seconds = self.seconds_before + self.started.elapsed().as_secs_f64();
        StepView {
            state: &self.state,
            model: Some(&*model),
        }
    }

    /// Books the step's energies against the external work.
    fn account(&mut self, energy: crate::solver::Energy) {
        let s = &mut self.state;
        let total = energy.total();
        let supplied = energy.supplied(s.work);
        s.energy_scale = s.energy_scale.max(supplied.abs()).max(total);
        s.balance_error = if s.energy_scale > 0.0 {
            (supplied - total) / s.energy_scale
        } else {
            0.0
        };
        self.max_residual = self.max_residual.max((supplied - total).abs());
        s.energy = Some(energy);
    }

    /// The latest measured state.
    pub fn state(&self) -> &StepState {
        &self.state
    }

    /// Where adaptive loading began to slow down, if it did.
    pub fn slow_down(&self) -> Option<SlowDown> {
        self.loading.slow_down()
    }

    /// Cohesive points the kernel rejected over the run (the final
    /// evaluation aside).
    pub fn rejected(&self) -> usize {
        self.rejected
    }

    /// Largest |external work - (stored + kinetic + dissipated)| over the
    /// energy evaluations, relative to the largest energy of the run, as
    /// explicit codes report it.
    pub fn max_balance_error(&self) -> f64 {
        let scale = self.state.energy_scale;
        if scale > 0.0 {
            self.max_residual / scale
        } else {
            0.0
        }
    }

    /// [`Stepper::max_balance_error`] over the energy evaluations up to
    /// the step of the peak stress (before the post-peak phase, whose
    /// contact of damaged facets has an energy error of its own:
    /// docs/theory.md#why-the-rate-study-stops-at-the-post-peak-drop).
    pub fn max_balance_error_to_peak(&self) -> f64 {
        self.peak_balance
    }

    /// Wall time from [`Stepper::start`] to [`Stepper::finish`] (s),
    /// summed over the pieces of a resumed run.
    pub fn seconds(&self) -> f64 {
        self.seconds
    }

    /// The last step's forces took the next node update: the model has
    /// moved on from the step just observed.
    pub fn fused(&self) -> bool {
        self.fused
    }

    /// Appends the stepper's state after an unfused step to a checkpoint
    /// (the loop writes checkpoints only there: [`Stepper::fused`]).
    pub fn save(&self, w: &mut Writer) {
        w.f64(self.dt);
        w.f64(self.next_sample);
        w.f64(self.v_prev);
        w.f64(self.bottom_reaction);
        w.f64(self.max_residual);
        w.f64(self.peak_balance);
        w.u64(self.rejected as u64);
        w.f64(self.seconds_before + self.started.elapsed().as_secs_f64());
        self.state.save(w);
        self.loading.save(w);
    }

    /// Restores what [`Stepper::save`] wrote, in a stepper started on the
    /// same scene; fails on a run with extrinsic insertion, which has no
    /// checkpoints.
    pub fn restore(&mut self, r: &mut Reader<'_>) -> Result<(), Error> {
        if self.cracking.is_some() {
            return Err(r.mismatch(
                "stepper",
                "a run with extrinsic insertion, which has no checkpoints",
            ));
        }
        self.dt = r.f64("time step")?;
        self.next_sample = r.f64("next sample")?;
        self.v_prev = r.f64("top velocity")?;
        self.bottom_reaction = r.f64("bottom reaction")?;
        self.max_residual = r.f64("balance residual")?;
        self.peak_balance = r.f64("balance at the peak")?;
        self.rejected = r.usize("rejected points")?;
        self.seconds_before = r.f64("loop seconds")?;
        self.started = Instant::now();
        self.fused = false;
        self.state = StepState::restore(r)?;
        self.loading.restore(r)
    }
}
