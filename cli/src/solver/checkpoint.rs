//! The model's share of a run's checkpoint ([`crate::checkpoint`]): what
//! changes as the loop runs (displacements, velocities, the last forces,
//! the cohesive points' histories and elastic flags, the face assembly's
//! slow-face bits), not what the scene rebuilds the same way every time
//! (mesh, masses, geometry, strengths, parts).

use hfdem_kernel::{CohesiveState, Real};

use super::model::Model;
use crate::Error;
use crate::checkpoint::{Reader, Writer};

impl<T: Real> Model<T> {
    /// Appends the model's changing state to a checkpoint.
    pub fn save_state(&self, w: &mut Writer) {
        let flat = |x: &[[f64; 3]]| x.iter().flatten().copied().collect::<Vec<f64>>();
        w.f64s(flat(&self.u).into_iter());
        w.f64s(flat(&self.v).into_iter());
        w.f64s(
            self.force
                .iter()
                .flatten()
                .map(|x| x.to_f64())
                .collect::<Vec<_>>()
                .into_iter(),
        );
        let states = &self.cohesive.state;
        w.f64s(
            states
                .iter()
                .flat_map(|s| [s.max_opening, s.damage, s.dissipated])
                .map(|x| x.to_f64())
                .collect::<Vec<_>>()
                .into_iter(),
        );
        w.bytes(
            &self
                .cohesive
                .elastic
                .iter()
                .map(|e| u8::from(*e))
                .collect::<Vec<u8>>(),
        );
        match &self.faces {
            Some(f) => w.bytes(&f.slow),
            None => w.bytes(&[]),
        }
        w.f64(self.inserted_energy);
    }

    /// Restores what [`Model::save_state`] wrote into this model, built
    /// from the checkpoint's own scene; fails, naming the section, if the
    /// sizes differ.
    pub fn restore_state(&mut self, r: &mut Reader<'_>) -> Result<(), Error> {
        let n = self.u.len();
        let u = &mut self.u;
        r.f64s("node displacements", 3 * n, |i, x| u[i / 3][i % 3] = x)?;
        let v = &mut self.v;
        r.f64s("node velocities", 3 * n, |i, x| v[i / 3][i % 3] = x)?;
        let f = &mut self.force;
        let nf = f.len();
        r.f64s("node forces", 3 * nf, |i, x| f[i / 3][i % 3] = T::from_f64(x))?;
        let states = &mut self.cohesive.state;
        let ns = states.len();
        let mut values = vec![0.0; 3 * ns];
        r.f64s("cohesive point states", 3 * ns, |i, x| values[i] = x)?;
        for (s, x) in states.iter_mut().zip(values.chunks_exact(3)) {
            *s = CohesiveState {
                max_opening: T::from_f64(x[0]),
                damage: T::from_f64(x[1]),
                dissipated: T::from_f64(x[2]),
            };
        }
        let elastic = r.bytes("cohesive elastic flags")?;
        if elastic.len() != self.cohesive.elastic.len() || elastic.iter().any(|b| *b > 1) {
            return Err(r.mismatch(
                "cohesive elastic flags",
                &format!(
                    "{} flags where the model has {}",
                    elastic.len(),
                    self.cohesive.elastic.len()
                ),
            ));
        }
        for (e, b) in self.cohesive.elastic.iter_mut().zip(elastic) {
            *e = *b == 1;
        }
        let slow = r.bytes("slow-face bits")?;
        let expected = self.faces.as_ref().map_or(0, |f| f.slow.len());
        if slow.len() != expected {
            return Err(r.mismatch(
                "slow-face bits",
                &format!(
                    "{} tets where the model's face assembly has {expected}",
                    slow.len()
                ),
            ));
        }
        if let Some(f) = self.faces.as_mut() {
            f.slow.copy_from_slice(slow);
        }
        self.inserted_energy = r.f64("inserted energy")?;
        Ok(())
    }
}
