//! The mechanical model: what it holds, its accessors and its
//! conversion to another scalar type ([`Model::cast`]).

use hfdem_kernel::{CohesiveLaw, CohesiveState, ExtrinsicLaw, MIN_STRENGTH_FRACTION, Real};
use rayon::prelude::*;

use super::cohesive::{Cohesive, POINTS};
use super::constraints::{Component, Constraints, Expansion, PRESCRIBED, bc, component};
use super::contributor::Contributors;
use super::faces::Faces;
use super::layout::{CHUNK, PARALLEL_PARTS, Part};
use super::solid::{Elastic, TetGeometry};
use super::team::TeamSlot;
use crate::Error;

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
    pub(super) bc: Vec<u8>,
    /// What [`Model::advance`] reads of `bc`.
    pub(super) constraints: Constraints,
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
    /// The point law (of the undamaged penalty, the stable step and the
    /// strength limit also under extrinsic insertion).
    pub law: CohesiveLaw<T>,
    /// With extrinsic insertion ([`crate::solver::extrinsic`]), the law of
    /// the inserted facets; the elements then never take the face assembly
    /// or the elastic fast path.
    pub extrinsic: Option<ExtrinsicLaw<T>>,
    /// With extrinsic insertion: the inserted facets take the intrinsic
    /// `law` with their openings shifted ([`Cohesive::offset`],
    /// docs/theory.md#shifted-insertion) instead of `extrinsic`.
    pub shifted: bool,
    /// The energy the shifted elements' offsets brought in at their
    /// insertion (N mm; [`super::Energy::inserted`]).
    pub inserted_energy: f64,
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
    /// rule, K1 = K2; see [`crate::solver::faces`]); `None`: element by
    /// element, with slots for the elements crossing parts.
    pub faces: Option<Faces<T>>,
    /// The forces beyond the tets and facets ([`super::contributor`]):
    /// none in the paper's scene.
    pub contributors: Contributors,
    /// The threads of the face assembly's passes ([`crate::solver::team`]).
    pub(super) team: TeamSlot,
}

impl Model<f64> {
    /// The same model with its element data, states, law and forces
    /// rounded to `U` (nodes, masses, displacements and velocities stay
    /// f64). A facet strength that rounding pushes just outside the range
    /// `U`'s law admits is clamped to it (the f64 strengths are already
    /// capped to the f64 law's limit); the fast-path limits and elastic
    /// flags are recomputed in `U`. Fails if the law is not valid in `U`.
    pub fn cast<U: Real>(&self) -> Result<Model<U>, Error> {
        let law = CohesiveLaw::new(self.law.params().cast::<U>(), self.law.softening())?
            .with_shear_friction(U::from_f64(self.law.shear_friction()))?;
        let limit = law.strength_limit();
        let floor = limit * U::from_f64(MIN_STRENGTH_FRACTION);
        let c = &self.cohesive;
        let to = |x: f64| U::from_f64(x);
        let scale: Vec<U> = c.scale.iter().map(|x| to(*x)).collect();
        let strength: Vec<U> = c
            .strength
            .iter()
            .enumerate()
            .map(|(p, s)| {
                let s = U::from_f64(*s);
                // A scaled penalty snaps back at sqrt(c) times the limit.
                let (admitted, limit) = match scale.get(p / POINTS) {
                    None => (law.admits(s), limit),
                    Some(c) => {
                        let l = limit * c.sqrt();
                        (s >= floor * *c && s <= l, l)
                    }
                };
                if admitted { s } else { s.max(floor).min(limit) }
            })
            .collect();
        let limit2: Vec<U> = strength
            .chunks(POINTS)
            .enumerate()
            .map(|(e, s)| {
                let (d1, ds) = law.pure_onsets(s[0] / scale.get(e).copied().unwrap_or(U::ONE));
                let d = d1.min(ds);
                d * d
            })
            .collect();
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
                self.extrinsic.is_none()
                    && points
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
            initial: c.initial.iter().map(|t| t.map(to)).collect(),
            offset: c.offset.iter().map(|t| t.map(to)).collect(),
            scale,
            integration: c.integration,
        };
        let extrinsic = match &self.extrinsic {
            Some(x) => Some(ExtrinsicLaw::new(x.params().cast::<U>())?),
            None => None,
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
            extrinsic,
            shifted: self.shifted,
            inserted_energy: self.inserted_energy,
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
            contributors: self.contributors.clone(),
            team: TeamSlot::default(),
        })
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
            + bytes(&c.scale)
            + bytes(&c.source)
            + bytes(&c.initial)
            + bytes(&c.offset)
            + self.faces.as_ref().map_or(0, |f| f.memory_bytes())
    }

    /// Total mass (tonne).
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// Boundary-condition flags of every node ([`super::constraints::bc`]).
    pub fn bc(&self) -> &[u8] {
        &self.bc
    }

    /// Changes the boundary-condition flags (`edit` gets one per node)
    /// and rebuilds what [`Model::advance`] derives from them.
    pub fn update_bc(&mut self, edit: impl FnOnce(&mut [u8])) {
        edit(&mut self.bc);
        self.constraints = Constraints::with_expansion(&self.bc, self.constraints.expansion, &self.x0);
    }

    /// Kinetic energy `sum m v^2 / 2` (N mm) at the last full step, with
    /// the velocity-Verlet full-step velocity `v(n+1) = v(n+1/2) - dt/2
    /// f(n+1)/m` for free components (the stored velocity is a half step
    /// behind; using it makes the balance err by O(dt) when the model
    /// snaps). Fixed and driven components keep their prescribed values.
    /// The sum runs over chunks of nodes without branches (the same
    /// arithmetic as [`Model::full_step_velocity`], bit for bit).
    pub fn kinetic(&self, dt: f64) -> f64 {
        let half = 0.5 * dt;
        let n = self.v.len();
        let chunk = |c: usize| {
            let r = c * CHUNK..((c + 1) * CHUNK).min(n);
            let nodes = self.v[r.clone()]
                .iter()
                .zip(&self.force[r.clone()])
                .zip(&self.bc[r.clone()])
                .zip(&self.mass[r.clone()])
                .zip(&self.inv_mass[r]);
            let mut sum = 0.0;
            for ((((v, f), flag), m), im) in nodes {
                let w: [f64; 3] = std::array::from_fn(|d| {
                    let slowed = v[d] - half * f[d].to_f64() * im;
                    if flag & PRESCRIBED[d] == 0 { slowed } else { v[d] }
                });
                sum += 0.5 * m * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            }
            sum
        };
        let parts: Vec<f64> = (0..n.div_ceil(CHUNK)).into_par_iter().map(chunk).collect();
        parts.iter().sum()
    }

    /// Velocity of node `i` at the last full step (mm/s): the stored
    /// half-step velocity less `dt/2 f/m` on free components, the
    /// prescribed value on fixed and driven ones (see [`Model::kinetic`]).
    #[inline]
    pub fn full_step_velocity(&self, i: usize, dt: f64) -> [f64; 3] {
        let (v, f, flag) = (self.v[i], self.force[i], self.bc[i]);
        std::array::from_fn(|d| {
            if component(flag, d) != Component::Free {
                v[d]
            } else {
                v[d] - 0.5 * dt * f[d].to_f64() * self.inv_mass[i]
            }
        })
    }

    /// Elongation of the specimen (mm): the z-displacement of the top face
    /// less that of the bottom face (0 while the bottom is fixed).
    pub fn elongation(&self) -> f64 {
        let z = |nodes: &[u32]| nodes.first().map_or(0.0, |i| self.u[*i as usize][2]);
        z(&self.top) - z(&self.bottom)
    }

    /// Both ends driven: the bottom face's z moves at minus the loading
    /// velocity instead of staying fixed ([`bc::REVERSE_Z`]).
    pub fn drive_bottom(&mut self) {
        let bottom = self.bottom.clone();
        self.update_bc(|flags| {
            for i in bottom {
                let f = &mut flags[i as usize];
                *f = (*f & !bc::FIX_Z) | bc::DRIVE_Z | bc::REVERSE_Z;
            }
        });
    }

    /// Uniform expansion (`loading.ends = "expansion"`): every node on a
    /// face of the bounding box has the component normal to that face
    /// driven (two on an edge, three at a corner), at `v_top (x0_d -
    /// centre_d) / (Lz / 2)` ([`Expansion`]): each face moves out along
    /// its normal, so the z faces move at `+-v_top` and the box strains
    /// alike in x, y and z, while the tangential components stay free, so
    /// that a crack crossing a face can open there. No other support (the
    /// drive leaves no rigid-body mode).
    pub fn drive_expansion(&mut self) {
        let (lo, hi) = crate::mesh::bounding_box(&self.x0);
        let tol = 1e-9 * (0..3).map(|d| hi[d] - lo[d]).fold(0.0, f64::max);
        self.set_expansion(Some(Expansion {
            centre: std::array::from_fn(|d| 0.5 * (lo[d] + hi[d])),
            half: 0.5 * (hi[2] - lo[2]),
        }));
        const DRIVE: [u8; 3] = [bc::DRIVE_X, bc::DRIVE_Y, bc::DRIVE_Z];
        let driven: Vec<u8> = (self.x0.iter())
            .map(|p| {
                (0..3)
                    .filter(|d| (p[*d] - lo[*d]).abs() <= tol || (p[*d] - hi[*d]).abs() <= tol)
                    .fold(0u8, |f, d| f | DRIVE[d])
            })
            .collect();
        self.update_bc(|flags| flags.copy_from_slice(&driven));
    }

    /// The uniform expansion the driven components move with, if any.
    pub fn expansion(&self) -> Option<Expansion> {
        self.constraints.expansion
    }

    /// Sets the uniform expansion (and the node scales it gives).
    pub fn set_expansion(&mut self, expansion: Option<Expansion>) {
        self.constraints = Constraints::with_expansion(&self.bc, expansion, &self.x0);
    }

    /// Under uniform expansion, the driven nodes' reaction projected on
    /// their drive, `sum (f_d + m a g_d) g_d` over the driven components
    /// (g the node's scale, `a` the drive's acceleration): the power the
    /// drive delivers is this times `v_top`. 0 without an expansion.
    pub fn expansion_reaction(&self, accel: f64) -> f64 {
        let c = &self.constraints;
        let mut r = 0.0;
        for ((i, flag), g) in c.nodes.iter().zip(&c.scale) {
            let i = *i as usize;
            for (d, g) in g.iter().enumerate() {
                if component(*flag, d) == Component::Driven {
                    r += (self.force[i][d].to_f64() + self.mass[i] * accel * g) * g;
                }
            }
        }
        r
    }

    /// Sum of the internal z-forces over `nodes` (N), in list order.
    pub fn force_z(&self, nodes: &[u32]) -> f64 {
        nodes.iter().map(|i| self.force[*i as usize][2].to_f64()).sum()
    }
}
