//! Which contributor computes which forces: element by element (tets
//! through [`solid`], cohesive facets through [`cohesive::forces`], the
//! elements crossing parts through slots), or by the face assembly
//! ([`faces`]) where it applies; and the step `forces -> node update`.

use hfdem_kernel::{CohesiveState, Real};
use rayon::prelude::*;

use super::central_difference::{self, NodeUpdate};
use super::cohesive::Rule;
use super::cohesive::{self, CohesiveChunk, NodeForces, POINTS, PointLaw, Scatter, SlotForces};
use super::constraints::Constraints;
use super::faces::{self, CohesiveData, ElementShare, PartFinish, PartPass, PassResult, Shared};
use super::lanes::LANES;
use super::layout::{Energy, PARALLEL_PARTS, Part, split_front};
use super::model::Model;
use super::solid;

impl<T: Real> Model<T> {
    /// Assembles the internal (resisting) forces of every tet and
    /// cohesive element at the current displacements into `force` (parts
    /// in parallel, the crossing elements into their slots; then every
    /// part gathers its slots, in parallel); with `energy`, also the
    /// elastic and dissipated energies (kinetic left at 0). Returns the
    /// energies and the number of cohesive points the kernel rejected.
    pub fn compute_forces(&mut self, energy: bool) -> (Energy, usize) {
        let (mut e, rejected) = if self.faces.is_some() {
            self.compute_forces_by_faces(energy, None)
        } else {
            self.compute_forces_by_elements(energy)
        };
        if !self.contributors.is_empty() {
            e.other = self.contributors.add_forces(&self.u, &mut self.force, energy);
            if energy {
                e.driven = self.contributors.work();
            }
        }
        e.inserted = self.inserted_energy;
        (e, rejected)
    }

    /// [`Model::compute_forces`] of the tets and facets element by
    /// element (see the module docs).
    fn compute_forces_by_elements(&mut self, energy: bool) -> (Energy, usize) {
        let (lambda, mu) = self.elastic.lame();
        let (lambda, mu) = (T::from_f64(lambda), T::from_f64(mu));
        let u = &self.u;
        let tets = &self.tets;
        let geo = &self.geo;
        let law = match &self.extrinsic {
            Some(_) if self.shifted => PointLaw::Shifted(&self.law),
            Some(x) => PointLaw::Extrinsic(x),
            None => PointLaw::Intrinsic(&self.law),
        };
        let cross_tets = self.cross_tets.as_slice();
        let c = &mut self.cohesive;
        let integration = c.integration;
        let arrays = CohesiveArrays {
            nodes: &c.nodes,
            x0: &c.x0,
            weight: &c.weight,
            strength: &c.strength,
            limit2: &c.limit2,
            initial: &c.initial,
            offset: &c.offset,
            scale: &c.scale,
            integration,
        };
        // Disjoint slices per part: node forces, slots, and the states and
        // flags of its own and of its crossing cohesive elements (these
        // follow all the own ones).
        let (state_own, state_cross) = c.state.split_at_mut(POINTS * self.cross_cohesive);
        let (elastic_own, elastic_cross) = c.elastic.split_at_mut(self.cross_cohesive);
        let mut force_rest: &mut [[T; 3]] = &mut self.force;
        let mut slots_rest: &mut [[T; 3]] = &mut self.slots;
        let mut own_rest = (state_own, elastic_own);
        let mut cross_rest = (state_cross, elastic_cross);
        let mut work = Vec::with_capacity(self.parts.len());
        for part in &self.parts {
            work.push(PartWork {
                part,
                force: split_front(&mut force_rest, part.nodes.len()),
                slots: split_front(&mut slots_rest, part.slots.len()),
                own: (
                    split_front(&mut own_rest.0, POINTS * part.cohesive.len()),
                    split_front(&mut own_rest.1, part.cohesive.len()),
                ),
                cross: (
                    split_front(&mut cross_rest.0, POINTS * part.cross_cohesive.len()),
                    split_front(&mut cross_rest.1, part.cross_cohesive.len()),
                ),
            });
        }
        let tet_force = |t: usize| {
            let tet = &tets[t];
            let corners = tet.map(|v| u[v as usize].map(T::from_f64));
            let (f, e) = solid::internal_force(&geo[t], lambda, mu, &corners);
            (tet, f, e.to_f64())
        };
        let assemble = |w: PartWork<'_, T>| {
            let part = w.part;
            w.force.fill([T::ZERO; 3]);
            let mut forces = NodeForces {
                f: w.force,
                offset: part.nodes.start as u32,
            };
            let (tet_slots, cohesive_slots) = w
                .slots
                .split_at_mut((4 * part.cross_tets.len()).min(w.slots.len()));
            let mut tet_slots = SlotForces { f: tet_slots };
            let mut out = Energy::default();
            let cross = &cross_tets[part.cross_tets.clone()];
            let mut next_cross = 0;
            for t in part.tets.clone() {
                if cross.get(next_cross) == Some(&(t as u32)) {
                    next_cross += 1;
                    continue;
                }
                let (tet, f, e) = tet_force(t);
                forces.add(0, tet, &f);
                out.tets += e;
            }
            for (k, t) in cross.iter().enumerate() {
                let (tet, f, e) = tet_force(*t as usize);
                tet_slots.add(k, tet, &f);
                out.tets += e;
            }
            let (e, own) =
                cohesive::forces(law, arrays.chunk(part.cohesive.clone(), w.own), u, forces, energy);
            out.cohesive = e.elastic;
            out.dissipated = e.dissipated;
            out.damaged_closed = e.damaged_closed;
            let (e, crossing) = cohesive::forces(
                law,
                arrays.chunk(part.cross_cohesive.clone(), w.cross),
                u,
                SlotForces { f: cohesive_slots },
                energy,
            );
            out.cohesive += e.elastic;
            out.dissipated += e.dissipated;
            out.damaged_closed += e.damaged_closed;
            (out, own.rejected + crossing.rejected)
        };
        let parallel = self.parts.len() >= PARALLEL_PARTS;
        // Threads only pay off beyond a few parts; the result is the same.
        let results: Vec<(Energy, usize)> = if parallel {
            work.into_par_iter().map(assemble).collect()
        } else {
            work.into_iter().map(assemble).collect()
        };
        // Every part adds the slots of its nodes, in slot order.
        let slots = self.slots.as_slice();
        let gather = self.gather.as_slice();
        let mut force_rest: &mut [[T; 3]] = &mut self.force;
        let mut gathers = Vec::with_capacity(self.parts.len());
        for part in &self.parts {
            gathers.push((
                split_front(&mut force_rest, part.nodes.len()),
                &gather[part.gather.clone()],
            ));
        }
        let add = |(f, g): (&mut [[T; 3]], &[[u32; 2]])| {
            for [node, slot] in g {
                if let (Some(f), Some(s)) = (f.get_mut(*node as usize), slots.get(*slot as usize)) {
                    f[0] += s[0];
                    f[1] += s[1];
                    f[2] += s[2];
                }
            }
        };
        if parallel {
            gathers.into_par_iter().for_each(add);
        } else {
            gathers.into_iter().for_each(add);
        }
        let mut total = Energy::default();
        let mut rejected = 0;
        for (e, r) in &results {
            total.tets += e.tets;
            total.cohesive += e.cohesive;
            total.dissipated += e.dissipated;
            total.damaged_closed += e.damaged_closed;
            rejected += r;
        }
        if !energy {
            total = Energy::default();
        }
        (total, rejected)
    }

    /// [`Model::compute_forces`] by the face assembly
    /// ([`crate::solver::faces`]): a first pass in parallel over the parts,
    /// and a second one only if some face took the slow path.
    /// The face assembly's forces; with `update: Some((dt, v_top))`, the
    /// node update fused in (velocities, and displacements into
    /// `Faces::u_next`, prescribed components set with the driven
    /// velocity `v_top`).
    fn compute_forces_by_faces(&mut self, energy: bool, update: Option<(f64, f64)>) -> (Energy, usize) {
        let Some(faces) = self.faces.as_mut() else {
            return (Energy::default(), 0);
        };
        let (lambda, mu) = self.elastic.lame();
        let c = &mut self.cohesive;
        let shared = Shared {
            u: &self.u,
            lambda: T::from_f64(lambda),
            mu: T::from_f64(mu),
            law: &self.law,
            cohesive: CohesiveData {
                nodes: &c.nodes,
                x0: &c.x0,
                weight: &c.weight,
                strength: &c.strength,
                limit2: &c.limit2,
                scale: &c.scale,
            },
        };
        let isa = faces.isa;
        let nc = self.cross_cohesive;
        let (state_own, state_cross) = c.state.split_at_mut(POINTS * nc);
        let (elastic_own, elastic_cross) = c.elastic.split_at_mut(nc);
        let (forces_own, forces_cross) = faces.element_forces.split_at_mut(faces::ELEMENT_NODES * nc);
        let mut own_rest: ElementRest<'_, T> = (state_own, elastic_own, forces_own);
        let mut cross_rest: ElementRest<'_, T> = (state_cross, elastic_cross, forces_cross);
        let mut force_rest: &mut [[T; 3]] = &mut self.force;
        let mut slow_rest: &mut [u8] = &mut faces.slow;
        let mut nodes_rest = NodeRest {
            u: &self.u,
            v: &mut self.v,
            inv_mass: &self.inv_mass,
            u_next: &mut faces.u_next,
        };
        let mut work = Vec::with_capacity(self.parts.len());
        for part in &self.parts {
            let blocks = part.tets.start / LANES..part.tets.end.div_ceil(LANES);
            let nodes = nodes_rest.split_front(part.nodes.len());
            let bcs = part_bc(&self.bc, &self.constraints, part);
            work.push(PartPass {
                part,
                blocks: &faces.blocks[blocks.clone()],
                max_partner: faces.max_partner,
                links: &faces.links[part.tets.clone()],
                slow: split_front(&mut slow_rest, part.tets.len()),
                keep_force: &faces.keep_force[blocks.clone()],
                force: split_front(&mut force_rest, part.nodes.len()),
                own: element_share(&mut own_rest, &part.cohesive),
                cross: element_share(&mut cross_rest, &part.cross_cohesive),
                update: update.map(|(dt, v_top)| nodes.update(dt, v_top, bcs)),
            });
        }
        let parallel = self.parts.len() >= PARALLEL_PARTS;
        let pass = |w: PartPass<'_, T>| faces::first_pass(w, shared, energy, isa);
        let mut team = parallel.then(|| self.team.get(rayon::current_num_threads()));
        let results: Vec<PassResult> = match team.as_mut() {
            Some(team) => team.map(work, pass),
            None => work.into_iter().map(pass).collect(),
        };
        let mut total = Energy::default();
        let mut rejected = 0;
        for r in &results {
            total.tets += r.energy.tets;
            total.cohesive += r.energy.cohesive;
            total.dissipated += r.energy.dissipated;
            total.damaged_closed += r.energy.damaged_closed;
            rejected += r.rejected;
        }
        if results.iter().any(|r| r.slow_tets > 0) {
            let mut force_rest: &mut [[T; 3]] = &mut self.force;
            let mut blocks_rest: &mut [faces::TetBlock<T>] = &mut faces.blocks;
            let mut nodes_rest = NodeRest {
                u: &self.u,
                v: &mut self.v,
                inv_mass: &self.inv_mass,
                u_next: &mut faces.u_next,
            };
            let mut finish = Vec::with_capacity(self.parts.len());
            for (part, r) in self.parts.iter().zip(&results) {
                let blocks = split_front(&mut blocks_rest, part.tets.len().div_ceil(LANES));
                let force = split_front(&mut force_rest, part.nodes.len());
                let nodes = nodes_rest.split_front(part.nodes.len());
                let bcs = part_bc(&self.bc, &self.constraints, part);
                // Every part an item (none where nothing is slow), so that
                // each stays with its team member's home range.
                finish.push((r.slow_tets > 0).then(|| PartFinish {
                    part,
                    blocks,
                    links: &faces.links[part.tets.clone()],
                    slow: &faces.slow[part.tets.clone()],
                    force,
                    update: update.map(|(dt, v_top)| nodes.update(dt, v_top, bcs)),
                }));
            }
            let (element_forces, elastic, limit2) = (&faces.element_forces, &c.elastic, &c.limit2);
            let second = |w: Option<PartFinish<'_, T>>| {
                if let Some(w) = w {
                    faces::second_pass(w, element_forces, elastic, limit2);
                }
            };
            match team.as_mut() {
                Some(team) => {
                    team.map(finish, second);
                }
                None => finish.into_iter().for_each(second),
            }
        }
        (total, rejected)
    }

    /// [`Model::compute_forces`] without energies, then
    /// [`Model::advance`] with those forces: bitwise the same result,
    /// in one pass over the nodes where the face assembly applies (each
    /// tet's nodes are updated as soon as their forces are complete, into
    /// a second displacement buffer, since the other tets still read the
    /// old displacements; not with [`Model::contributors`]). Where it
    /// applies, the forces are stored only
    /// for the `top` and `bottom` nodes and the tets with slow faces (see
    /// [`Model::force`]). Returns the points the kernel rejected.
    pub fn forces_then_advance(&mut self, dt: f64, v_top: f64) -> usize {
        // The fused update applies the flags block by block, without the
        // node scales of a uniform expansion.
        if self.faces.is_none() || !self.contributors.is_empty() || self.constraints.expansion.is_some() {
            let (_, rejected) = self.compute_forces(false);
            self.advance(dt, v_top);
            return rejected;
        }
        let (_, rejected) = self.compute_forces_by_faces(false, Some((dt, v_top)));
        if let Some(faces) = self.faces.as_mut() {
            core::mem::swap(&mut self.u, &mut faces.u_next);
        }
        rejected
    }

    /// Central-difference update of every node with the assembled
    /// forces ([`central_difference::advance`]): `v += dt (-f/m)`,
    /// `u += dt v`; fixed components stay at zero and the top face moves
    /// with `v_top`. In f64 whatever `T`.
    pub fn advance(&mut self, dt: f64, v_top: f64) {
        let nodes = central_difference::Nodes {
            u: &mut self.u,
            v: &mut self.v,
            inv_mass: &self.inv_mass,
            force: &self.force,
        };
        let parallel = self.parts.len() >= PARALLEL_PARTS;
        central_difference::advance(nodes, &mut self.constraints, dt, v_top, parallel);
        self.contributors.advance(dt);
    }
}

impl<T: Real> Model<T> {
    /// The step changes from `dt_old` to `dt_new` after the forces just
    /// computed ([`central_difference::change_step`]); the next
    /// [`Model::advance`] takes `dt_new`.
    pub fn change_step(&mut self, dt_old: f64, dt_new: f64) {
        let nodes = central_difference::Nodes {
            u: &mut self.u,
            v: &mut self.v,
            inv_mass: &self.inv_mass,
            force: &self.force,
        };
        central_difference::change_step(nodes, &self.bc, dt_old, dt_new);
    }
}

/// One part's share of a force evaluation: its nodes' forces, its
/// slots, and the states and elastic flags of its own and of its
/// crossing cohesive elements.
struct PartWork<'a, T> {
    part: &'a Part,
    force: &'a mut [[T; 3]],
    slots: &'a mut [[T; 3]],
    own: (&'a mut [CohesiveState<T>], &'a mut [bool]),
    cross: (&'a mut [CohesiveState<T>], &'a mut [bool]),
}

/// The states, flags and slots of `range` split off the fronts of `rest`.
fn element_share<'a, T>(
    rest: &mut ElementRest<'a, T>,
    range: &std::ops::Range<usize>,
) -> ElementShare<'a, T> {
    ElementShare {
        range: range.clone(),
        state: split_front(&mut rest.0, POINTS * range.len()),
        elastic: split_front(&mut rest.1, range.len()),
        forces: split_front(&mut rest.2, faces::ELEMENT_NODES * range.len()),
    }
}

/// What is left to split of the states, flags and slots of the elements.
type ElementRest<'a, T> = (&'a mut [CohesiveState<T>], &'a mut [bool], &'a mut [[T; 3]]);

/// The flags `bc` of `part`'s nodes and, per block of its tets, whether
/// any is set (for the fused node update).
fn part_bc<'a>(bc: &'a [u8], c: &'a Constraints, part: &Part) -> (&'a [u8], &'a [bool]) {
    let blocks = part.tets.start / LANES..part.tets.end.div_ceil(LANES);
    (
        bc.get(part.nodes.clone()).unwrap_or(&[]),
        c.blocks.get(blocks).unwrap_or(&[]),
    )
}

/// The node arrays not yet split among the parts.
struct NodeRest<'a> {
    u: &'a [[f64; 3]],
    v: &'a mut [[f64; 3]],
    inv_mass: &'a [f64],
    u_next: &'a mut [[f64; 3]],
}

/// One part's node arrays.
struct PartNodes<'a> {
    u: &'a [[f64; 3]],
    v: &'a mut [[f64; 3]],
    inv_mass: &'a [f64],
    u_next: &'a mut [[f64; 3]],
}

impl<'a> NodeRest<'a> {
    /// The next `n` nodes.
    fn split_front(&mut self, n: usize) -> PartNodes<'a> {
        let n = n
            .min(self.u.len())
            .min(self.v.len())
            .min(self.inv_mass.len())
            .min(self.u_next.len());
        let (u, u_rest) = self.u.split_at(n);
        let (im, im_rest) = self.inv_mass.split_at(n);
        self.u = u_rest;
        self.inv_mass = im_rest;
        PartNodes {
            u,
            v: split_front(&mut self.v, n),
            inv_mass: im,
            u_next: split_front(&mut self.u_next, n),
        }
    }
}

impl<'a> PartNodes<'a> {
    /// Their fused update with step `dt`, driven velocity `v_top` and
    /// the flags ([`part_bc`]).
    fn update(self, dt: f64, v_top: f64, (bc, constrained): (&'a [u8], &'a [bool])) -> NodeUpdate<'a> {
        NodeUpdate {
            dt,
            v_top,
            bc,
            constrained,
            u: self.u,
            v: self.v,
            inv_mass: self.inv_mass,
            u_next: self.u_next,
        }
    }
}

/// The read-only cohesive arrays of a model, to cut into work units.
#[derive(Debug, Clone, Copy)]
struct CohesiveArrays<'a, T> {
    nodes: &'a [[u32; 6]],
    x0: &'a [[[T; 3]; 3]],
    weight: &'a [T],
    strength: &'a [T],
    limit2: &'a [T],
    initial: &'a [[T; 3]],
    offset: &'a [[T; 3]],
    scale: &'a [T],
    integration: Rule,
}

impl<'a, T: Real> CohesiveArrays<'a, T> {
    /// The elements `r` with their states and flags, as a work unit.
    fn chunk(
        &self,
        r: std::ops::Range<usize>,
        (state, elastic): (&'a mut [CohesiveState<T>], &'a mut [bool]),
    ) -> CohesiveChunk<'a, T> {
        CohesiveChunk {
            nodes: &self.nodes[r.clone()],
            x0: &self.x0[r.clone()],
            weight: &self.weight[r.clone()],
            strength: &self.strength[POINTS * r.start..POINTS * r.end],
            state,
            elastic,
            limit2: &self.limit2[r.clone()],
            initial: self.initial.get(r.clone()).unwrap_or(&[]),
            offset: self.offset.get(r.clone()).unwrap_or(&[]),
            scale: self.scale.get(r).unwrap_or(&[]),
            integration: self.integration,
        }
    }
}
