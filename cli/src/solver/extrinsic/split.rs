//! Node splitting around newly inserted facets
//! (docs/theory.md#extrinsic-insertion): the model rebuilt on the mesh
//! with the inserted facets, its state carried over.
//!
//! The split mesh comes from [`crate::insertion::insert_with`]: the
//! corners of the tets are joined across every facet not inserted, and
//! each class is a node, so a node is duplicated exactly where the tets
//! around it are disconnected through cracked facets. Every node of the
//! new mesh is part of one node of the old one (a split only separates),
//! and takes its displacement, velocity and boundary-condition flags;
//! its lumped mass is the quarter-masses of its own tets, so the masses
//! of the copies sum to the old mass and, with equal velocities, the
//! momentum is the old momentum (both to round-off). The cohesive states
//! follow their facets; new elements start with no history.

use hfdem_kernel::{CohesiveState, Opening, Real};

use super::{Extrinsic, InsertedLaw};
use crate::Error;
use crate::insertion::{CohesiveMesh, insert_with};
use crate::solver::ModelSpec;
use crate::solver::cohesive::{Frame, POINTS};
use crate::solver::model::Model;

impl Extrinsic {
    /// The f64 model of the split mesh `cmesh`, whose cohesive elements
    /// are the candidates `ids` (in order), at rest, with the extrinsic
    /// law and no face assembly; `cohesive.source` names candidates.
    pub(super) fn model_of(&self, cmesh: &CohesiveMesh, ids: &[u32]) -> Result<Model<f64>, Error> {
        let strength: Vec<f64> = ids.iter().map(|k| self.strength[*k as usize]).collect();
        let mut model = Model::new(
            cmesh,
            ModelSpec {
                elastic: self.elastic,
                law: self.intrinsic,
                strength: &strength,
                integration: self.integration,
                scale: &[],
            },
        )?;
        model.extrinsic = Some(self.law);
        model.shifted = self.inserted_law == InsertedLaw::Shifted;
        model.faces = None;
        model.cohesive.elastic.fill(false);
        // The model orders its elements by parallel part; `source` names
        // each one's place in `cmesh`, whose element j is candidate ids[j].
        for s in &mut model.cohesive.source {
            *s = ids[*s as usize];
        }
        Ok(model)
    }

    /// Rebuilds `model` with every inserted candidate: the model of the
    /// split mesh in `T`, with the displacements, velocities, flags,
    /// cohesive states and contributors of the old one carried over (see
    /// the module docs).
    pub(super) fn rebuild<T: Real>(&mut self, model: &mut Model<T>) -> Result<(), Error> {
        let interior = self.candidates.last().map_or(0, |c| c.interior as usize + 1);
        let mut by_interior = vec![false; interior];
        let mut ids = Vec::new();
        for (k, c) in self.candidates.iter().enumerate() {
            if self.inserted[k] {
                by_interior[c.interior as usize] = true;
                ids.push(k as u32);
            }
        }
        let cmesh = insert_with(&self.mesh, &self.facets, |i, _| {
            by_interior.get(i).copied().unwrap_or(false)
        })?;
        let mut new: Model<T> = self.model_of(&cmesh, &ids)?.cast::<T>()?;
        // Nodes: each new node from the old node of any of its corners.
        let mut flags = vec![0u8; new.x0.len()];
        for (nt, ot) in new.tets.iter().zip(&model.tets) {
            for l in 0..4 {
                let (n, o) = (nt[l] as usize, ot[l] as usize);
                new.u[n] = model.u[o];
                new.v[n] = model.v[o];
                flags[n] = model.bc()[o];
            }
        }
        new.set_expansion(model.expansion());
        new.update_bc(|bc| bc.copy_from_slice(&flags));
        // Cohesive states by facet (both models order their elements by
        // part, so through the candidate each names).
        let old = &model.cohesive;
        let mut old_of = vec![u32::MAX; self.candidates.len()];
        for (e, id) in old.source.iter().enumerate() {
            old_of[*id as usize] = e as u32;
        }
        for (e, id) in new.cohesive.source.iter().enumerate() {
            let states = &mut new.cohesive.state[POINTS * e..POINTS * (e + 1)];
            match old_of[*id as usize] as usize {
                o if o < old.len() => states.copy_from_slice(&old.state[POINTS * o..POINTS * (o + 1)]),
                _ => states.fill(CohesiveState::default()),
            }
        }
        new.inserted_energy = model.inserted_energy;
        if new.shifted {
            self.shift(model, &mut new, &old_of);
        } else {
            self.hold_insertion_tractions(&mut new);
        }
        new.contributors = model.contributors.clone();
        *model = new;
        Ok(())
    }

    /// Rigid law: the elements of `new` not yet opened carry the traction
    /// of their insertion ([`crate::solver::cohesive::Cohesive::initial`]).
    fn hold_insertion_tractions<T: Real>(&self, new: &mut Model<T>) {
        let c = &mut new.cohesive;
        c.initial = c
            .source
            .iter()
            .enumerate()
            .map(|(e, id)| {
                let fresh = c.state[POINTS * e..POINTS * (e + 1)]
                    .iter()
                    .all(|s| !(s.max_opening > T::ZERO));
                let t = if fresh {
                    self.insertion_traction(*id as usize)
                } else {
                    [0.0; 3]
                };
                t.map(T::from_f64)
            })
            .collect();
    }

    /// The opening offsets of the shifted elements of `new`
    /// (docs/theory.md#shifted-insertion): an element that could open in
    /// `old` keeps its offset; one that can open now for the first time
    /// gets its insertion traction over the penalty, in its frame, and
    /// books the energy of that offset; one that cannot open yet (every
    /// node pair shared) has none.
    fn shift<T: Real>(&self, old: &Model<T>, new: &mut Model<T>, old_of: &[u32]) {
        let p = self.intrinsic.params();
        let (k1, k2) = (p.normal_stiffness, p.shear_stiffness);
        let c = &new.cohesive;
        let mut offset = vec![[T::ZERO; 3]; c.len()];
        let mut brought = 0.0;
        for (e, id) in c.source.iter().enumerate() {
            let nodes = c.nodes[e];
            if (0..3).all(|k| nodes[k] == nodes[3 + k]) {
                continue;
            }
            let o = old_of[*id as usize] as usize;
            if let Some(kept) = old.cohesive.offset.get(o)
                && kept.iter().any(|x| *x != T::ZERO)
            {
                offset[e] = *kept;
                continue;
            }
            // The frame of the forces' mid-surface (both sides of each
            // pair are still at the same place).
            let x = [0, 1, 2].map(|j| {
                let u = new.u[nodes[j] as usize];
                [0, 1, 2].map(|i| c.x0[e][j][i].to_f64() + u[i])
            });
            let t = Frame::of_triangle(&x).local(self.insertion_traction(*id as usize));
            let shift = Opening {
                normal: t.normal / k1,
                shear1: t.shear1 / k2,
                shear2: t.shear2 / k2,
            };
            offset[e] = [shift.normal, shift.shear1, shift.shear2].map(T::from_f64);
            let w = c.weight[e].to_f64();
            brought += POINTS as f64 * w * self.intrinsic.recoverable_energy(0.0, &shift);
        }
        new.cohesive.offset = offset;
        new.inserted_energy += brought;
    }
}
