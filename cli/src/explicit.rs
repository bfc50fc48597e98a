//! The explicit loop: lumped mass, central differences (velocity Verlet),
//! the paper's boundary conditions, and the energy account.
//!
//! The model is cut into a fixed number of *parts* (set by the mesh size,
//! never by the thread count): contiguous ranges of tets that own a
//! contiguous range of nodes. A part's tets and cohesive elements that
//! touch only its own nodes are assembled in parallel with the other
//! parts, each into its own slice of the force array. An element that
//! crosses parts belongs to the lowest part it touches, which computes
//! its node forces into the element's own *slots*; a second parallel pass
//! then has every part gather the slots of its nodes, in slot order.
//! Every node's force is therefore summed in the same order on any number
//! of threads, and the result is bitwise the same, with no serial phase.
//! Sums over the model (reactions, energies) are taken per part and then
//! in part order.
//!
//! The model is generic over the scalar type `T` of its elements
//! ([`Model<f32>`] for `precision = "f32"`, see
//! [`crate::scene::Precision`]): tet geometry, cohesive data and states,
//! the point law and the node forces are in `T`; the node displacements
//! and velocities, the masses, and every sum over the model are f64. The
//! model is built, and its time step estimated, in f64; [`Model::cast`]
//! then rounds it to `T`.

use hfdem_kernel::{CohesiveLaw, CohesiveState, MIN_STRENGTH_FRACTION, Real};
use rayon::prelude::*;

use crate::Error;
use crate::cohesive::{self, Cohesive, CohesiveChunk, NodeForces, POINTS, Scatter, SlotForces};
use crate::face_assembly::{
    self, CohesiveData, ElementShare, Faces, NodeUpdate, PartFinish, PartPass, PassResult, Shared,
};
use crate::insertion::CohesiveMesh;
use crate::lanes::LANES;
use crate::scene::Integration;
use crate::solid::{self, Elastic, TetGeometry};
use crate::team::TeamSlot;

/// Nodes per parallel task in the node update (fixed).
pub const CHUNK: usize = 2048;

/// Tets per part (about; fixed, so results do not depend on threads).
/// Larger parts leave fewer elements crossing parts (10.6 % of the
/// cohesive elements on Case 4 at 1024), which go through slots.
pub const PART_TETS: usize = 1024;

/// Models with fewer parts run on one thread: below it the cost of
/// waking the pool exceeds the work.
pub const PARALLEL_PARTS: usize = 3;

/// A contiguous range of tets and the nodes they own, with the cohesive
/// elements that touch only those nodes and the crossing elements it
/// computes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Part {
    /// Tets.
    pub tets: std::ops::Range<usize>,
    /// Nodes owned.
    pub nodes: std::ops::Range<usize>,
    /// Cohesive elements on its own nodes only (model order).
    pub cohesive: std::ops::Range<usize>,
    /// Its tets that use nodes of other parts (indices into `Model::cross_tets`).
    pub cross_tets: std::ops::Range<usize>,
    /// Cohesive elements crossing parts whose lowest part it is (model order).
    pub cross_cohesive: std::ops::Range<usize>,
    /// Slots of its crossing elements in `Model::slots`: 4 per tet, then 6
    /// per cohesive element.
    pub slots: std::ops::Range<usize>,
    /// Its entries of `Model::gather`.
    pub gather: std::ops::Range<usize>,
}

/// Boundary-condition flags of a node.
pub mod bc {
    /// u_x = 0.
    pub const FIX_X: u8 = 1;
    /// u_y = 0.
    pub const FIX_Y: u8 = 2;
    /// u_z = 0.
    pub const FIX_Z: u8 = 4;
    /// v_z prescribed (the loaded top face).
    pub const DRIVE_Z: u8 = 8;
}

/// The mechanical model: nodes, tets, cohesive elements and their
/// connectivity, laid out for the explicit loop, with element data and
/// node forces in `T` (see the module documentation for what is f64).
#[derive(Debug, Clone)]
pub struct Model<T = f64> {
    /// Reference node positions (mm).
    pub x0: Vec<[f64; 3]>,
    /// Lumped nodal mass (tonne).
    pub mass: Vec<f64>,
    /// 1/mass, 0 for massless nodes.
    pub inv_mass: Vec<f64>,
    /// Boundary-condition flags ([`bc`]), read by [`Model::bc`] and set
    /// by [`Model::update_bc`] (which keeps `constraints` in step).
    bc: Vec<u8>,
    /// What [`Model::advance`] reads of `bc`.
    constraints: Constraints,
    /// Displacement (mm), f64 whatever `T`: the increments `dt v` of a
    /// step are far below the f32 resolution of `u` (see
    /// [`crate::scene::Precision`]).
    pub u: Vec<[f64; 3]>,
    /// Velocity at the last half step (mm/s).
    pub v: Vec<[f64; 3]>,
    /// Tet corners.
    pub tets: Vec<[u32; 4]>,
    /// Tet geometry.
    pub geo: Vec<TetGeometry<T>>,
    /// Bulk material.
    pub elastic: Elastic,
    /// Cohesive elements.
    pub cohesive: Cohesive<T>,
    /// The point law.
    pub law: CohesiveLaw<T>,
    /// Internal (resisting) node forces of the last evaluation (N); after
    /// [`Model::forces_then_advance`] by the face assembly, only those of
    /// the `top` and `bottom` nodes (and of the tets with slow faces) are
    /// the step's (the others were used for the update but not stored).
    pub force: Vec<[T; 3]>,
    /// Parallel parts.
    pub parts: Vec<Part>,
    /// Tets that use nodes of another part (through slots).
    pub cross_tets: Vec<u32>,
    /// Cohesive elements `cross_cohesive..` touch several parts (through slots).
    pub cross_cohesive: usize,
    /// Node forces of the crossing elements, per element node.
    pub slots: Vec<[T; 3]>,
    /// `[node - part's first node, slot]`: what each part's nodes gather,
    /// part by part, in slot order.
    pub gather: Vec<[u32; 2]>,
    /// Nodes of the loaded top face (z = Lz).
    pub top: Vec<u32>,
    /// Nodes of the supported bottom face (z = 0).
    pub bottom: Vec<u32>,
    /// Specimen size (mm).
    pub size: [f64; 3],
    /// The face assembly, used when it applies (fully split mesh, nodal
    /// rule, K1 = K2; see [`crate::face_assembly`]); `None`: element by
    /// element, with slots for the elements crossing parts.
    pub faces: Option<Faces<T>>,
    /// The threads of the face assembly's passes ([`crate::team`]).
    team: TeamSlot,
}

/// Energies of the model at one instant (N mm).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Energy {
    /// Strain energy of the tets.
    pub tets: f64,
    /// Recoverable energy of the cohesive elements.
    pub cohesive: f64,
    /// Kinetic energy.
    pub kinetic: f64,
    /// Dissipated by cohesive damage.
    pub dissipated: f64,
}

impl Energy {
    /// Everything stored or dissipated.
    pub fn total(&self) -> f64 {
        self.tets + self.cohesive + self.kinetic + self.dissipated
    }
}

/// Inputs of [`Model::new`] besides the mesh.
#[derive(Debug, Clone, Copy)]
pub struct ModelSpec<'a> {
    /// Bulk material.
    pub elastic: Elastic,
    /// Point law.
    pub law: CohesiveLaw<f64>,
    /// Normal strength of each cohesive element (MPa), already capped to the law's limit.
    pub strength: &'a [f64],
    /// Facet rule.
    pub integration: Integration,
}

impl Model<f64> {
    /// Builds the model of `mesh`: geometry, lumped masses, boundary
    /// conditions of Section 3.1 (bottom u_z = 0; the bottom node nearest
    /// the origin pinned in x and y and the one nearest (Lx, 0, 0) in y,
    /// the fewest constraints that remove the rigid-body modes; top v_z
    /// prescribed), and the parallel parts.
    pub fn new(mesh: &CohesiveMesh, spec: ModelSpec<'_>) -> Result<Self, Error> {
        Self::with_part_tets(mesh, spec, PART_TETS)
    }

    /// [`Model::new`] with parts of about `part_tets` tets instead of
    /// [`PART_TETS`] (`usize::MAX`: one part, nothing crosses; for
    /// checking the part assembly against a single part).
    pub fn with_part_tets(mesh: &CohesiveMesh, spec: ModelSpec<'_>, part_tets: usize) -> Result<Self, Error> {
        let n = mesh.nodes.len();
        if spec.strength.len() != mesh.cohesive.len() {
            return Err(Error::InvalidValue {
                field: "strengths".into(),
                reason: format!(
                    "{} strengths for {} cohesive elements",
                    spec.strength.len(),
                    mesh.cohesive.len()
                ),
            });
        }
        let mut geo = Vec::with_capacity(mesh.tets.len());
        let mut mass = vec![0.0; n];
        for (t, tet) in mesh.tets.iter().enumerate() {
            let g = TetGeometry::new(t, tet.map(|v| mesh.nodes[v as usize]))?;
            for v in tet {
                mass[*v as usize] += spec.elastic.density * g.volume / 4.0;
            }
            geo.push(g);
        }
        let inv_mass: Vec<f64> = mass
            .iter()
            .map(|m| if *m > 0.0 { 1.0 / m } else { 0.0 })
            .collect();
        // Bounding box.
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &mesh.nodes {
            for i in 0..3 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        let size = [0, 1, 2].map(|i| hi[i] - lo[i]);
        let tol = 1e-9 * size.iter().fold(0.0f64, |a, b| a.max(*b));
        let mut bcf = vec![0u8; n];
        let mut top = Vec::new();
        let mut bottom = Vec::new();
        for (i, p) in mesh.nodes.iter().enumerate() {
            if (p[2] - lo[2]).abs() <= tol {
                bcf[i] |= bc::FIX_Z;
                bottom.push(i as u32);
            } else if (p[2] - hi[2]).abs() <= tol {
                bcf[i] |= bc::DRIVE_Z;
                top.push(i as u32);
            }
        }
        if bottom.is_empty() || top.is_empty() {
            return Err(Error::Mesh {
                element: "mesh".into(),
                reason: "no nodes on the bottom or top face".into(),
            });
        }
        let nearest = |target: [f64; 3]| {
            bottom
                .iter()
                .copied()
                .min_by(|a, b| {
                    let d = |v: u32| {
                        let p = mesh.nodes[v as usize];
                        (p[0] - target[0]).powi(2) + (p[1] - target[1]).powi(2)
                    };
                    d(*a).total_cmp(&d(*b)).then(a.cmp(b))
                })
                .unwrap_or(0)
        };
        let pin = nearest(lo);
        let roller = nearest([hi[0], lo[1], lo[2]]);
        bcf[pin as usize] |= bc::FIX_X | bc::FIX_Y;
        bcf[roller as usize] |= bc::FIX_Y;
        let constraints = Constraints::new(&bcf);
        // Parts: contiguous tet ranges; node i belongs to the part of the
        // first tet that uses it (insertion numbers nodes by first use, so
        // these are contiguous ranges, checked below).
        let n_tets = mesh.tets.len();
        let n_parts = n_tets.div_ceil(part_tets.max(1)).max(1);
        let mut owner = vec![u32::MAX; n];
        let mut parts = Vec::with_capacity(n_parts);
        let mut cross_tets = Vec::new();
        let mut node_start = 0;
        // Part boundaries at multiples of LANES tets (blocks of the face assembly).
        let boundary = |p: usize| {
            if p == n_parts {
                n_tets
            } else {
                p * n_tets / n_parts / LANES * LANES
            }
        };
        for p in 0..n_parts {
            let tets = boundary(p)..boundary(p + 1);
            for t in tets.clone() {
                let mut own = true;
                for v in mesh.tets[t] {
                    let o = &mut owner[v as usize];
                    if *o == u32::MAX {
                        *o = p as u32;
                    }
                    own &= *o == p as u32;
                }
                if !own {
                    cross_tets.push(t as u32);
                }
            }
            let node_end = (node_start..n).find(|i| owner[*i] != p as u32).unwrap_or(n);
            parts.push(Part {
                tets,
                nodes: node_start..node_end,
                cohesive: 0..0,
                cross_tets: 0..0,
                cross_cohesive: 0..0,
                slots: 0..0,
                gather: 0..0,
            });
            node_start = node_end;
        }
        if node_start != n || owner.contains(&u32::MAX) {
            return Err(Error::Mesh {
                element: "mesh".into(),
                reason: "nodes are not numbered by first use in tet order (or some are unused)".into(),
            });
        }
        // Cohesive elements in structure-of-arrays form, grouped by part,
        // then the crossing ones grouped by their lowest part, keeping mesh
        // order within a group.
        let m = mesh.cohesive.len();
        let group = |c: &crate::insertion::CohesiveElement| {
            let mut lo = u32::MAX;
            let mut hi = 0;
            for v in c.nodes_a.iter().chain(&c.nodes_b) {
                lo = lo.min(owner[*v as usize]);
                hi = hi.max(owner[*v as usize]);
            }
            if lo == hi {
                lo as usize
            } else {
                n_parts + lo as usize
            }
        };
        let mut order: Vec<u32> = (0..m as u32).collect();
        order.sort_by_key(|e| (group(&mesh.cohesive[*e as usize]), *e));
        let mut cohesive = Cohesive {
            nodes: Vec::with_capacity(m),
            x0: Vec::with_capacity(m),
            weight: Vec::with_capacity(m),
            strength: Vec::with_capacity(POINTS * m),
            state: vec![Default::default(); POINTS * m],
            elastic: vec![true; m],
            limit2: Vec::with_capacity(m),
            source: order.clone(),
            integration: spec.integration,
        };
        let mut counts = vec![0usize; 2 * n_parts];
        for e in &order {
            let c = &mesh.cohesive[*e as usize];
            counts[group(c)] += 1;
            let a = c.nodes_a;
            let b = c.nodes_b;
            cohesive.nodes.push([a[0], a[1], a[2], b[0], b[1], b[2]]);
            cohesive.x0.push(a.map(|v| mesh.nodes[v as usize]));
            cohesive.weight.push(c.area / 3.0);
            let s = spec.strength[*e as usize];
            cohesive.strength.extend([s; POINTS]);
            let (d1, ds) = spec.law.pure_onsets(s);
            cohesive.limit2.push(d1.min(ds).powi(2));
        }
        let mut start = 0;
        for (part, count) in parts.iter_mut().zip(&counts) {
            part.cohesive = start..start + count;
            start += count;
        }
        let cross_cohesive = start;
        for (part, count) in parts.iter_mut().zip(&counts[n_parts..]) {
            part.cross_cohesive = start..start + count;
            start += count;
        }
        // Slots and what each part gathers, in slot order.
        let node_starts: Vec<u32> = parts.iter().map(|p| p.nodes.start as u32).collect();
        let mut slot = 0;
        let mut gathers: Vec<Vec<[u32; 2]>> = vec![Vec::new(); n_parts];
        let mut take = |nodes: &[u32], slot: &mut usize| {
            for v in nodes {
                let q = owner[*v as usize] as usize;
                gathers[q].push([*v - node_starts[q], *slot as u32]);
                *slot += 1;
            }
        };
        for part in parts.iter_mut() {
            let first = slot;
            part.cross_tets = cross_tets.partition_point(|t| (*t as usize) < part.tets.start)
                ..cross_tets.partition_point(|t| (*t as usize) < part.tets.end);
            for t in &cross_tets[part.cross_tets.clone()] {
                take(&mesh.tets[*t as usize], &mut slot);
            }
            for e in part.cross_cohesive.clone() {
                take(&cohesive.nodes[e], &mut slot);
            }
            part.slots = first..slot;
        }
        let mut gather = Vec::with_capacity(slot);
        for (part, g) in parts.iter_mut().zip(gathers) {
            part.gather = gather.len()..gather.len() + g.len();
            gather.extend(g);
        }
        let reported = [top.as_slice(), bottom.as_slice()].concat();
        let faces = Faces::build(n, &reported, &mesh.tets, &geo, &parts, &cohesive, &spec.law);
        Ok(Model {
            x0: mesh.nodes.clone(),
            mass,
            inv_mass,
            bc: bcf,
            constraints,
            u: vec![[0.0; 3]; n],
            v: vec![[0.0; 3]; n],
            tets: mesh.tets.clone(),
            geo,
            elastic: spec.elastic,
            cohesive,
            law: spec.law,
            force: vec![[0.0; 3]; n],
            parts,
            cross_tets,
            cross_cohesive,
            slots: vec![[0.0; 3]; slot],
            gather,
            top,
            bottom,
            size,
            faces,
            team: TeamSlot::default(),
        })
    }

    /// The same model with its element data, states, law and forces
    /// rounded to `U` (nodes, masses, displacements and velocities stay
    /// f64). A facet strength that rounding pushes just outside the range
    /// `U`'s law admits is clamped to it (the f64 strengths are already
    /// capped to the f64 law's limit); the fast-path limits and elastic
    /// flags are recomputed in `U`. Fails if the law is not valid in `U`.
    pub fn cast<U: Real>(&self) -> Result<Model<U>, Error> {
        let law = CohesiveLaw::new(self.law.params().cast::<U>(), self.law.softening())?;
        let limit = law.strength_limit();
        let floor = limit * U::from_f64(MIN_STRENGTH_FRACTION);
        let c = &self.cohesive;
        let strength: Vec<U> = c
            .strength
            .iter()
            .map(|s| {
                let s = U::from_f64(*s);
                if law.admits(s) { s } else { s.max(floor).min(limit) }
            })
            .collect();
        let limit2: Vec<U> = strength
            .chunks(POINTS)
            .map(|s| {
                let (d1, ds) = law.pure_onsets(s[0]);
                let d = d1.min(ds);
                d * d
            })
            .collect();
        let to = |x: f64| U::from_f64(x);
        let state: Vec<CohesiveState<U>> = c
            .state
            .iter()
            .map(|s| CohesiveState {
                max_opening: to(s.max_opening),
                damage: to(s.damage),
                dissipated: to(s.dissipated),
            })
            .collect();
        let elastic = state
            .chunks(POINTS)
            .zip(&limit2)
            .map(|(points, l2)| {
                points
                    .iter()
                    .all(|s| s.damage <= U::ZERO && s.max_opening * s.max_opening < *l2)
            })
            .collect();
        let geo: Vec<TetGeometry<U>> = self.geo.iter().map(|g| g.cast()).collect();
        let cohesive = Cohesive {
            nodes: c.nodes.clone(),
            x0: c.x0.iter().map(|x| x.map(|p| p.map(to))).collect(),
            weight: c.weight.iter().map(|w| to(*w)).collect(),
            strength,
            state,
            elastic,
            limit2,
            source: c.source.clone(),
            integration: c.integration,
        };
        let faces = self.faces.as_ref().and_then(|f| {
            let reported = [self.top.as_slice(), self.bottom.as_slice()].concat();
            let mut faces = Faces::build(
                self.x0.len(),
                &reported,
                &self.tets,
                &geo,
                &self.parts,
                &cohesive,
                &law,
            )?;
            faces.isa = f.isa;
            Some(faces)
        });
        Ok(Model {
            x0: self.x0.clone(),
            mass: self.mass.clone(),
            inv_mass: self.inv_mass.clone(),
            bc: self.bc.clone(),
            constraints: self.constraints.clone(),
            u: self.u.clone(),
            v: self.v.clone(),
            tets: self.tets.clone(),
            geo,
            elastic: self.elastic,
            cohesive,
            law,
            force: self.force.iter().map(|f| f.map(to)).collect(),
            parts: self.parts.clone(),
            cross_tets: self.cross_tets.clone(),
            cross_cohesive: self.cross_cohesive,
            slots: self.slots.iter().map(|f| f.map(to)).collect(),
            gather: self.gather.clone(),
            top: self.top.clone(),
            bottom: self.bottom.clone(),
            size: self.size,
            faces,
            team: TeamSlot::default(),
        })
    }
}

/// The boundary conditions as [`Model::advance`] applies them.
#[derive(Debug, Clone, PartialEq)]
struct Constraints {
    /// The fixed components, `[node, component]`.
    fixed: Vec<[u32; 2]>,
    /// The nodes whose z velocity is driven (and not fixed).
    driven: Vec<u32>,
    /// Their displacements before the update: the fixed ones, then the
    /// driven ones.
    saved: Vec<f64>,
    /// Per block of `4 LANES` nodes (the face assembly's blocks of a
    /// fully split mesh): whether any of its nodes has a flag.
    blocks: Vec<bool>,
}

impl Constraints {
    /// From the flags ([`bc`]) of the nodes.
    fn new(flags: &[u8]) -> Self {
        let mut fixed = Vec::new();
        let mut driven = Vec::new();
        for (i, flag) in flags.iter().enumerate() {
            for d in 0..3 {
                if flag & (1 << d) != 0 {
                    fixed.push([i as u32, d]);
                }
            }
            if flag & bc::DRIVE_Z != 0 && flag & bc::FIX_Z == 0 {
                driven.push(i as u32);
            }
        }
        let saved = vec![0.0; fixed.len() + driven.len()];
        let blocks = flags
            .chunks(4 * LANES)
            .map(|b| b.iter().any(|f| *f != 0))
            .collect();
        Constraints {
            fixed,
            driven,
            saved,
            blocks,
        }
    }

    /// Bytes held.
    fn memory_bytes(&self) -> usize {
        core::mem::size_of_val(self.fixed.as_slice())
            + core::mem::size_of_val(self.driven.as_slice())
            + core::mem::size_of_val(self.saved.as_slice())
            + core::mem::size_of_val(self.blocks.as_slice())
    }
}

impl<T: Real> Model<T> {
    /// Threads the loop actually uses: the pool's, or 1 below
    /// [`PARALLEL_PARTS`] parts.
    pub fn threads_used(&self) -> usize {
        if self.parts.len() >= PARALLEL_PARTS {
            rayon::current_num_threads()
        } else {
            1
        }
    }

    /// Bytes held by the model's arrays (nodes, tets, cohesive elements
    /// and their states).
    pub fn memory_bytes(&self) -> usize {
        fn bytes<T>(v: &[T]) -> usize {
            core::mem::size_of_val(v)
        }
        let c = &self.cohesive;
        bytes(&self.x0)
            + bytes(&self.mass)
            + bytes(&self.inv_mass)
            + bytes(&self.bc)
            + self.constraints.memory_bytes()
            + bytes(&self.u)
            + bytes(&self.v)
            + bytes(&self.force)
            + bytes(&self.tets)
            + bytes(&self.geo)
            + bytes(&self.cross_tets)
            + bytes(&self.slots)
            + bytes(&self.gather)
            + bytes(&c.nodes)
            + bytes(&c.x0)
            + bytes(&c.weight)
            + bytes(&c.strength)
            + bytes(&c.state)
            + bytes(&c.elastic)
            + bytes(&c.limit2)
            + bytes(&c.source)
            + self.faces.as_ref().map_or(0, |f| f.memory_bytes())
    }

    /// Total mass (tonne).
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// Assembles the internal (resisting) forces of every tet and
    /// cohesive element at the current displacements into `force` (parts
    /// in parallel, the crossing elements into their slots; then every
    /// part gathers its slots, in parallel); with `energy`, also the
    /// elastic and dissipated energies (kinetic left at 0). Returns the
    /// energies and the number of cohesive points the kernel rejected.
    pub fn compute_forces(&mut self, energy: bool) -> (Energy, usize) {
        if self.faces.is_some() {
            return self.compute_forces_by_faces(energy, None);
        }
        let (lambda, mu) = self.elastic.lame();
        let (lambda, mu) = (T::from_f64(lambda), T::from_f64(mu));
        let u = &self.u;
        let tets = &self.tets;
        let geo = &self.geo;
        let law = &self.law;
        let cross_tets = self.cross_tets.as_slice();
        let c = &mut self.cohesive;
        let integration = c.integration;
        let arrays = CohesiveArrays {
            nodes: &c.nodes,
            x0: &c.x0,
            weight: &c.weight,
            strength: &c.strength,
            limit2: &c.limit2,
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
            let (e, crossing) = cohesive::forces(
                law,
                arrays.chunk(part.cross_cohesive.clone(), w.cross),
                u,
                SlotForces { f: cohesive_slots },
                energy,
            );
            out.cohesive += e.elastic;
            out.dissipated += e.dissipated;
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
            rejected += r;
        }
        if !energy {
            total = Energy::default();
        }
        (total, rejected)
    }

    /// [`Model::compute_forces`] by the face assembly
    /// ([`crate::face_assembly`]): a first pass in parallel over the parts,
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
            },
        };
        let isa = faces.isa;
        let nc = self.cross_cohesive;
        let (state_own, state_cross) = c.state.split_at_mut(POINTS * nc);
        let (elastic_own, elastic_cross) = c.elastic.split_at_mut(nc);
        let (forces_own, forces_cross) = faces
            .element_forces
            .split_at_mut(face_assembly::ELEMENT_NODES * nc);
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
        let pass = |w: PartPass<'_, T>| face_assembly::first_pass(w, shared, energy, isa);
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
            rejected += r.rejected;
        }
        if results.iter().any(|r| r.slow_tets > 0) {
            let mut force_rest: &mut [[T; 3]] = &mut self.force;
            let mut blocks_rest: &mut [face_assembly::TetBlock<T>] = &mut faces.blocks;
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
                    face_assembly::second_pass(w, element_forces, elastic, limit2);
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
    /// old displacements). Where it applies, the forces are stored only
    /// for the `top` and `bottom` nodes and the tets with slow faces (see
    /// [`Model::force`]). Returns the points the kernel rejected.
    pub fn forces_then_advance(&mut self, dt: f64, v_top: f64) -> usize {
        if self.faces.is_none() {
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

    /// Boundary-condition flags of every node ([`bc`]).
    pub fn bc(&self) -> &[u8] {
        &self.bc
    }

    /// Changes the boundary-condition flags (`edit` gets one per node)
    /// and rebuilds what [`Model::advance`] derives from them.
    pub fn update_bc(&mut self, edit: impl FnOnce(&mut [u8])) {
        edit(&mut self.bc);
        self.constraints = Constraints::new(&self.bc);
    }

    /// Kinetic energy `sum m v^2 / 2` (N mm) at the last full step, with
    /// the velocity-Verlet full-step velocity `v(n+1) = v(n+1/2) - dt/2
    /// f(n+1)/m` for free components (the stored velocity is a half step
    /// behind; using it makes the balance err by O(dt) when the model
    /// snaps). Fixed and driven components keep their prescribed values.
    pub fn kinetic(&self, dt: f64) -> f64 {
        let node = |i: usize| {
            let (v, f, flag) = (self.v[i], self.force[i], self.bc[i]);
            let mut k = 0.0;
            for d in 0..3 {
                let prescribed = flag & (1 << d) != 0 || (d == 2 && flag & bc::DRIVE_Z != 0);
                let w = if prescribed {
                    v[d]
                } else {
                    v[d] - 0.5 * dt * f[d].to_f64() * self.inv_mass[i]
                };
                k += w * w;
            }
            0.5 * self.mass[i] * k
        };
        let n = self.v.len();
        let parts: Vec<f64> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| (c * CHUNK..((c + 1) * CHUNK).min(n)).map(node).sum())
            .collect();
        parts.iter().sum()
    }

    /// Sum of the internal z-forces over `nodes` (N), in list order.
    pub fn force_z(&self, nodes: &[u32]) -> f64 {
        nodes.iter().map(|i| self.force[*i as usize][2].to_f64()).sum()
    }

    /// Central-difference update of every node with the assembled
    /// forces: `v += dt (-f/m)`, `u += dt v`; fixed components stay at
    /// zero and the top face moves with `v_top`. In f64 whatever `T`.
    ///
    /// One loop over all nodes (vectorised by the compiler, reading one
    /// inverse mass per node), then the few prescribed components put
    /// back: their displacements are saved before the loop and advanced
    /// with their prescribed velocities, exactly what a per-component
    /// test in the loop would give.
    pub fn advance(&mut self, dt: f64, v_top: f64) {
        let c = &mut self.constraints;
        let (saved_fixed, saved_driven) = c.saved.split_at_mut(c.fixed.len());
        for (s, [i, d]) in saved_fixed.iter_mut().zip(&c.fixed) {
            *s = self.u[*i as usize][*d as usize];
        }
        for (s, i) in saved_driven.iter_mut().zip(&c.driven) {
            *s = self.u[*i as usize][2];
        }
        let update = |((u, v), (im, f)): NodeChunk<'_, T>| {
            for (((u, v), im), f) in u.iter_mut().zip(v).zip(im).zip(f) {
                for d in 0..3 {
                    v[d] -= dt * f[d].to_f64() * im;
                    u[d] += dt * v[d];
                }
            }
        };
        if self.parts.len() >= PARALLEL_PARTS {
            self.u
                .par_chunks_mut(CHUNK)
                .zip(self.v.par_chunks_mut(CHUNK))
                .zip(self.inv_mass.par_chunks(CHUNK).zip(self.force.par_chunks(CHUNK)))
                .for_each(update);
        } else {
            self.u
                .chunks_mut(CHUNK)
                .zip(self.v.chunks_mut(CHUNK))
                .zip(self.inv_mass.chunks(CHUNK).zip(self.force.chunks(CHUNK)))
                .for_each(update);
        }
        for (s, [i, d]) in saved_fixed.iter().zip(&c.fixed) {
            let (i, d) = (*i as usize, *d as usize);
            self.v[i][d] = 0.0;
            self.u[i][d] = s + dt * 0.0;
        }
        for (s, i) in saved_driven.iter().zip(&c.driven) {
            let i = *i as usize;
            self.v[i][2] = v_top;
            self.u[i][2] = s + dt * v_top;
        }
    }
}

impl Model<f64> {
    /// Largest eigenvalue of `M^-1 K` (1/s^2) by power iteration, with the
    /// undamaged cohesive penalty in its reference frame and the tets;
    /// boundary conditions ignored (which can only raise it). Returns the
    /// Rayleigh-quotient estimate (a lower bound that converges to the
    /// eigenvalue) and the number of iterations.
    pub fn omega2_power(&self, max_iter: usize, tol: f64) -> (f64, usize) {
        let n = self.x0.len();
        // Deterministic start: a smooth, non-special field.
        let mut x: Vec<[f64; 3]> = (0..n)
            .map(|i| [0, 1, 2].map(|d| ((i * 3 + d) as f64 * 0.754_877_666).fract() - 0.5))
            .collect();
        let sqrt_inv_m: Vec<f64> = self.inv_mass.iter().map(|v| v.sqrt()).collect();
        let mut lambda = 0.0;
        for it in 1..=max_iter {
            let norm = x.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
            for v in x.iter_mut().flatten() {
                *v /= norm;
            }
            // y = M^-1/2 K M^-1/2 x.
            let z: Vec<[f64; 3]> = x.iter().zip(&sqrt_inv_m).map(|(v, s)| v.map(|c| c * s)).collect();
            let kz = self.linear_stiffness_apply(&z);
            let y: Vec<[f64; 3]> = kz
                .iter()
                .zip(&sqrt_inv_m)
                .map(|(v, s)| v.map(|c| c * s))
                .collect();
            let next: f64 = x
                .iter()
                .zip(&y)
                .map(|(a, b)| a[0] * b[0] + a[1] * b[1] + a[2] * b[2])
                .sum();
            x = y;
            if it > 10 && (next - lambda).abs() <= tol * next {
                return (next, it);
            }
            lambda = next;
        }
        (lambda, max_iter)
    }

    /// Gershgorin upper bound on the largest eigenvalue of `M^-1 K`
    /// (1/s^2): `max_i sum_j |K_ij| / m_i`, with `|K_ij|` bounded by the
    /// sum over elements.
    pub fn omega2_bound(&self) -> f64 {
        let (lambda, mu) = self.elastic.lame();
        let mut rows = vec![[0.0; 3]; self.x0.len()];
        for (tet, g) in self.tets.iter().zip(&self.geo) {
            let r = solid::stiffness_row_sums(g, lambda, mu);
            for (k, v) in tet.iter().enumerate() {
                for d in 0..3 {
                    rows[*v as usize][d] += r[k][d];
                }
            }
        }
        let p = self.law.params();
        let c = &self.cohesive;
        for (e, nodes) in c.nodes.iter().enumerate() {
            let frame = cohesive::Frame::of_triangle(&c.x0[e]);
            // Point stiffness K1 n n^T + K2 (t1 t1^T + t2 t2^T), times w;
            // nodal rule: node pair k only; Gauss: spread over all pairs.
            let mut block = [[0.0; 3]; 3];
            for (i, row) in block.iter_mut().enumerate() {
                for (j, b) in row.iter_mut().enumerate() {
                    *b = p.normal_stiffness * frame.n[i] * frame.n[j]
                        + p.shear_stiffness * (frame.t1[i] * frame.t1[j] + frame.t2[i] * frame.t2[j]);
                }
            }
            let abs_row = block.map(|r| r.iter().map(|v| v.abs()).sum::<f64>());
            let w = c.weight[e];
            // Each node couples to itself and its partner (nodal rule), or
            // to all six with non-negative weights of the same sum (Gauss).
            for v in nodes {
                for d in 0..3 {
                    rows[*v as usize][d] += 2.0 * w * abs_row[d];
                }
            }
        }
        rows.iter()
            .zip(&self.inv_mass)
            .map(|(r, im)| r.iter().fold(0.0f64, |a, b| a.max(*b)) * im)
            .fold(0.0, f64::max)
    }

    /// `K z` for the linearised model (tets plus undamaged penalty in the
    /// reference frames).
    fn linear_stiffness_apply(&self, z: &[[f64; 3]]) -> Vec<[f64; 3]> {
        let (lambda, mu) = self.elastic.lame();
        let mut out = vec![[0.0; 3]; z.len()];
        for (tet, g) in self.tets.iter().zip(&self.geo) {
            let (f, _) = solid::internal_force(g, lambda, mu, &tet.map(|v| z[v as usize]));
            for (k, v) in tet.iter().enumerate() {
                for d in 0..3 {
                    out[*v as usize][d] += f[k][d];
                }
            }
        }
        let p = self.law.params();
        let c = &self.cohesive;
        let gauss = c.integration == Integration::Gauss;
        for (e, nodes) in c.nodes.iter().enumerate() {
            let frame = cohesive::Frame::of_triangle(&c.x0[e]);
            let w = c.weight[e];
            let jump: [[f64; 3]; 3] =
                [0, 1, 2].map(|k| [0, 1, 2].map(|d| z[nodes[3 + k] as usize][d] - z[nodes[k] as usize][d]));
            const G: [[f64; 3]; 3] = [
                [2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0],
                [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0],
                [1.0 / 6.0, 1.0 / 6.0, 2.0 / 3.0],
            ];
            let point = |g: usize| -> [f64; 3] {
                let d = if gauss {
                    [0, 1, 2].map(|i| G[g][0] * jump[0][i] + G[g][1] * jump[1][i] + G[g][2] * jump[2][i])
                } else {
                    jump[g]
                };
                let o = frame.local(d);
                frame.global(&hfdem_kernel::Traction {
                    normal: p.normal_stiffness * o.normal,
                    shear1: p.shear_stiffness * o.shear1,
                    shear2: p.shear_stiffness * o.shear2,
                })
            };
            let t = [point(0), point(1), point(2)];
            for k in 0..3 {
                let tk = if gauss {
                    [0, 1, 2].map(|i| G[0][k] * t[0][i] + G[1][k] * t[1][i] + G[2][k] * t[2][i])
                } else {
                    t[k]
                };
                for d in 0..3 {
                    out[nodes[k] as usize][d] -= w * tk[d];
                    out[nodes[3 + k] as usize][d] += w * tk[d];
                }
            }
        }
        out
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
        forces: split_front(&mut rest.2, face_assembly::ELEMENT_NODES * range.len()),
    }
}

/// What is left to split of the states, flags and slots of the elements.
type ElementRest<'a, T> = (&'a mut [CohesiveState<T>], &'a mut [bool], &'a mut [[T; 3]]);

/// Splits the first `n` items off `rest` (fewer if it is shorter).
fn split_front<'a, X>(rest: &mut &'a mut [X], n: usize) -> &'a mut [X] {
    let n = n.min(rest.len());
    let (head, tail) = core::mem::take(rest).split_at_mut(n);
    *rest = tail;
    head
}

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

/// A chunk of the node arrays for the node update: (u, v), (free 1/m, f).
type NodeChunk<'a, T> = (
    (&'a mut [[f64; 3]], &'a mut [[f64; 3]]),
    (&'a [f64], &'a [[T; 3]]),
);

/// The read-only cohesive arrays of a model, to cut into work units.
#[derive(Debug, Clone, Copy)]
struct CohesiveArrays<'a, T> {
    nodes: &'a [[u32; 6]],
    x0: &'a [[[T; 3]; 3]],
    weight: &'a [T],
    strength: &'a [T],
    limit2: &'a [T],
    integration: Integration,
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
            limit2: &self.limit2[r],
            integration: self.integration,
        }
    }
}
