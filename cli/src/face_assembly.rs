//! Owner-computes assembly of a fully split mesh, four tets at a time.
//!
//! When every facet is cohesive (the paper's model), each tet has its own
//! four nodes (tet `t` has nodes `4t .. 4t + 4`), and a node's force is
//! its tet's internal force plus what the cohesive elements on the tet's
//! faces pull. Each tet computes both for its own nodes and writes them
//! once: no scatter, no zeroing, nothing shared between parts, and the
//! parallel parts need no slots for the elements crossing them.
//!
//! Elastic fast path, per face: a cohesive element whose points are
//! undamaged and whose pair jumps `d_k = u_B,k - u_A,k` are all shorter
//! than its smallest possible onset opening is linear (Eq. 1 below
//! onset, with K1 = K2 = K): its force on the corner facing node `p` is
//! `-w K (u_p - u_own)` (w = area/3, nodal rule), which each side
//! computes for itself. Both sides compute the same jumps (negated
//! exactly), so they always agree on whether the fast path holds.
//!
//! Any other element (damaged, near onset) is computed once, by the
//! tet whose part owns it (the part [`crate::explicit`] gives it), with
//! the kernel's Eqs. (2)-(6) through [`cohesive::forces`]: its six node
//! forces go to per-element slots, and a second pass, run only when some
//! face needed it, adds each side's three to its nodes and refreshes the
//! faces' fast-path limits. Every node's force is summed in the same
//! order (tet, faces 0..3, then the slot faces in face order) on any
//! number of threads.
//!
//! The tets are taken four at a time in [`Lanes`] ([`TetBlock`] holds
//! their geometry and faces lane by lane); the arithmetic of each lane is
//! the scalar formula's, so the SSE2 and the AVX2 builds of the loop
//! ([`Isa`]) give bitwise the same forces.

use core::any::Any;

use hfdem_kernel::{CohesiveLaw, CohesiveState, Real};

use crate::cohesive::{self, Cohesive, CohesiveChunk, POINTS, SlotForces};
use crate::explicit::{Energy, Part, bc};
#[cfg(target_arch = "x86_64")]
use crate::lanes::avx2;
use crate::lanes::{Arith, Isa, LANES, Lanes};
use crate::scene::Integration;
use crate::solid::{self, TetGeometry};

/// Corners of face `f` of a tet: the three other than `f`, increasing.
pub const FACE: [[usize; 3]; 4] = [[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]];

/// No cohesive element on the face (a face of the specimen's surface).
pub const NONE: u32 = u32::MAX;

/// Node forces of a cohesive element in its slots: `a0 a1 a2 b0 b1 b2`.
pub const ELEMENT_NODES: usize = 6;

/// Four consecutive tets, lane `l` = tet `4 b + l` of block `b`.
#[derive(Debug, Clone, Copy)]
pub struct TetBlock<T> {
    /// Shape-function gradients and volumes (padding lanes: zero).
    pub geo: TetGeometry<Lanes<T>>,
    /// `partner_at[f][j]`: where the node across face `f` from corner
    /// `FACE[f][j]` (the corner itself on a surface face) starts in the
    /// flattened displacements (3 times its index, so that the loop reads
    /// it with no multiplication).
    pub partner_at: [[[u32; LANES]; 3]; 4],
    /// `w K` of face `f`'s element (N/mm; 0 on a surface face).
    pub stiffness: [Lanes<T>; 4],
    /// The element's squared fast-path limit while it is elastic, -1 when
    /// it is not (never fast), +inf on a surface face (mm^2).
    pub limit2: [Lanes<T>; 4],
}

/// What the slow path needs of a tet's faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FaceLinks {
    /// Cohesive element of each face, or [`NONE`].
    pub element: [u32; 4],
    /// `pick[f][j]`: corner `FACE[f][j]`'s slot among its element's six.
    pub pick: [[u8; 3]; 4],
    /// Bit `f`: this tet computes face `f`'s element when it is slow.
    pub owner: u8,
}

/// The face assembly of a model (see the module documentation).
#[derive(Debug, Clone)]
pub struct Faces<T> {
    /// Tets in blocks of [`LANES`] (their partners fixed at build:
    /// `max_partner` is their largest).
    pub(crate) blocks: Vec<TetBlock<T>>,
    /// The largest partner node of any block.
    pub(crate) max_partner: u32,
    /// Per tet.
    pub links: Vec<FaceLinks>,
    /// Per tet, bit `f`: face `f` took the slow path in the last evaluation.
    pub slow: Vec<u8>,
    /// Per block: a fused step (one with a node update) stores its
    /// forces in the model's even when all its faces are fast, since it
    /// has a node of the `reported` list given to [`Faces::build`] (the
    /// top and bottom faces, whose reactions the loop reads after every
    /// step). Other all-fast blocks update their nodes without storing.
    pub keep_force: Vec<bool>,
    /// Node forces of the slow elements, [`ELEMENT_NODES`] per element.
    pub element_forces: Vec<[T; 3]>,
    /// Instruction set of the block loop.
    pub isa: Isa,
    /// The displacements a fused step writes (then swapped with the
    /// model's).
    pub u_next: Vec<[f64; 3]>,
}

impl<T: Real> Faces<T> {
    /// The face assembly of a model, if it applies: every tet has its own
    /// four nodes in order (and there are no others, fewer than 2^32 / 3),
    /// the parts start at multiples of [`LANES`] tets, the facet rule is
    /// nodal and K1 = K2; `None` otherwise (the model then assembles
    /// element by element). The forces of the `reported` nodes are kept
    /// by every step ([`Faces::keep_force`]).
    pub fn build(
        n_nodes: usize,
        reported: &[u32],
        tets: &[[u32; 4]],
        geo: &[TetGeometry<T>],
        parts: &[Part],
        cohesive: &Cohesive<T>,
        law: &CohesiveLaw<T>,
    ) -> Option<Self> {
        let p = law.params();
        let split = tets
            .iter()
            .enumerate()
            .all(|(t, n)| *n == [0, 1, 2, 3].map(|a| (4 * t + a) as u32));
        if !split
            || n_nodes != 4 * tets.len()
            || u32::try_from(3 * n_nodes).is_err()
            || cohesive.integration != Integration::Nodal
            || p.normal_stiffness != p.shear_stiffness
            || parts.iter().any(|q| q.tets.start % LANES != 0)
        {
            return None;
        }
        let k = p.normal_stiffness;
        let n = tets.len();
        let mut part_of = vec![0u32; n];
        for (q, part) in parts.iter().enumerate() {
            part_of[part.tets.clone()].fill(q as u32);
        }
        let infinity = T::from_f64(f64::INFINITY);
        let zero = Lanes::splat(T::ZERO);
        let mut blocks: Vec<TetBlock<T>> = (0..n.div_ceil(LANES))
            .map(|b| {
                let mut blk = TetBlock {
                    geo: TetGeometry {
                        grad: [[zero; 3]; 4],
                        volume: zero,
                    },
                    partner_at: [[[0; LANES]; 3]; 4],
                    stiffness: [zero; 4],
                    limit2: [Lanes::splat(infinity); 4],
                };
                for l in 0..LANES {
                    let t = LANES * b + l;
                    let Some(g) = geo.get(t) else { continue };
                    for a in 0..4 {
                        for i in 0..3 {
                            blk.geo.grad[a][i].0[l] = g.grad[a][i];
                        }
                    }
                    blk.geo.volume.0[l] = g.volume;
                    for (f, corners) in FACE.iter().enumerate() {
                        for (j, c) in corners.iter().enumerate() {
                            blk.partner_at[f][j][l] = (3 * (4 * t + c)) as u32;
                        }
                    }
                }
                blk
            })
            .collect();
        let mut links = vec![
            FaceLinks {
                element: [NONE; 4],
                pick: [[0; 3]; 4],
                owner: 0,
            };
            n
        ];
        for (e, nodes) in cohesive.nodes.iter().enumerate() {
            let side = |s: usize| {
                let own = [nodes[3 * s], nodes[3 * s + 1], nodes[3 * s + 2]];
                let t = own[0] as usize / 4;
                let corners = own.map(|v| v as usize % 4);
                let same = own.iter().all(|v| *v as usize / 4 == t);
                let distinct =
                    corners[0] != corners[1] && corners[1] != corners[2] && corners[0] != corners[2];
                (same && distinct && t < n).then(|| (t, 6 - corners.iter().sum::<usize>(), corners))
            };
            let (Some(a), Some(b)) = (side(0), side(1)) else {
                return None;
            };
            if a.0 == b.0 {
                return None;
            }
            let a_owns = part_of[a.0] <= part_of[b.0];
            let w = cohesive.weight[e];
            let elastic = cohesive.elastic[e];
            for (s, (t, f, corners)) in [a, b].into_iter().enumerate() {
                let link = &mut links[t];
                if link.element[f] != NONE {
                    return None;
                }
                link.element[f] = e as u32;
                let owner = a_owns == (s == 0);
                link.owner |= u8::from(owner) << f;
                let (blk, l) = (&mut blocks[t / LANES], t % LANES);
                for (pair, c) in corners.iter().enumerate() {
                    let j = FACE[f].iter().position(|x| x == c)?;
                    blk.partner_at[f][j][l] = 3 * nodes[3 * (1 - s) + pair];
                    link.pick[f][j] = (3 * s + pair) as u8;
                }
                blk.stiffness[f].0[l] = w * k;
                blk.limit2[f].0[l] = if elastic { cohesive.limit2[e] } else { -T::ONE };
            }
        }
        let max_partner = blocks
            .iter()
            .flat_map(|b| b.partner_at.as_flattened().as_flattened())
            .fold(0, |m, p| m.max(*p / 3));
        let mut keep_force = vec![false; blocks.len()];
        for v in reported {
            if let Some(k) = keep_force.get_mut(*v as usize / (4 * LANES)) {
                *k = true;
            }
        }
        Some(Faces {
            max_partner,
            blocks,
            keep_force,
            links,
            slow: vec![0; n],
            element_forces: vec![[T::ZERO; 3]; ELEMENT_NODES * cohesive.len()],
            isa: Isa::detect(),
            u_next: vec![[0.0; 3]; 4 * n],
        })
    }

    /// Bytes held.
    pub fn memory_bytes(&self) -> usize {
        core::mem::size_of_val(self.blocks.as_slice())
            + core::mem::size_of_val(self.links.as_slice())
            + core::mem::size_of_val(self.slow.as_slice())
            + core::mem::size_of_val(self.keep_force.as_slice())
            + core::mem::size_of_val(self.element_forces.as_slice())
            + core::mem::size_of_val(self.u_next.as_slice())
    }
}

/// One part's share of the first pass.
#[derive(Debug)]
pub struct PartPass<'a, T> {
    /// The part.
    pub part: &'a Part,
    /// Its blocks.
    pub blocks: &'a [TetBlock<T>],
    /// The largest partner node of any block ([`Faces`]): the block
    /// loop's unchecked reads rely on it, so only this crate sets it.
    pub(crate) max_partner: u32,
    /// Its tets' links.
    pub links: &'a [FaceLinks],
    /// Its tets' slow-face bits (written).
    pub slow: &'a mut [u8],
    /// Its blocks' [`Faces::keep_force`].
    pub keep_force: &'a [bool],
    /// Its nodes' forces (written).
    pub force: &'a mut [[T; 3]],
    /// States, elastic flags and slots of its own elements, then of the
    /// crossing elements it computes.
    pub own: ElementShare<'a, T>,
    /// See `own`.
    pub cross: ElementShare<'a, T>,
    /// The node update fused into the pass, if asked for.
    pub update: Option<NodeUpdate<'a>>,
}

/// The node update fused into the passes (see
/// [`crate::explicit::Model::forces_then_advance`]), over one part's nodes:
/// each tet's nodes are updated as soon as their forces are complete, and
/// their prescribed components set ([`constrain`]).
#[derive(Debug)]
pub struct NodeUpdate<'a> {
    /// Time step (s).
    pub dt: f64,
    /// Prescribed z velocity of the driven nodes (mm/s).
    pub v_top: f64,
    /// The part's boundary-condition flags ([`crate::explicit::bc`]).
    pub bc: &'a [u8],
    /// Per block of the part: whether any of its nodes has a flag.
    pub constrained: &'a [bool],
    /// The part's displacements before the step.
    pub u: &'a [[f64; 3]],
    /// The part's velocities (updated).
    pub v: &'a mut [[f64; 3]],
    /// The part's inverse masses.
    pub inv_mass: &'a [f64],
    /// The part's displacements after the step (written).
    pub u_next: &'a mut [[f64; 3]],
}

impl NodeUpdate<'_> {
    /// [`advance_tet`] of the part-local tet `t`, whose nodes' forces are
    /// `force[4 t .. 4 t + 4]` (the part's forces).
    fn tet<T: Real>(&mut self, t: usize, force: &[[T; 3]]) {
        let nodes = 4 * t..4 * t + 4;
        let (Some(u), Some(v), Some(im), Some(un), Some(f)) = (
            self.u.get(nodes.clone()).and_then(|x| x.first_chunk()),
            self.v.get_mut(nodes.clone()).and_then(|x| x.first_chunk_mut()),
            self.inv_mass.get(nodes.clone()).and_then(|x| x.first_chunk()),
            self.u_next
                .get_mut(nodes.clone())
                .and_then(|x| x.first_chunk_mut()),
            force.get(nodes.clone()).and_then(|x| x.first_chunk()),
        ) else {
            return;
        };
        advance_tet::<T, false>(self.dt, u, v, im, un, f);
        if let Some(bc) = self.bc.get(nodes) {
            for (a, flag) in bc.iter().enumerate() {
                constrain(*flag, self.dt, self.v_top, &u[a], &mut v[a], &mut un[a]);
            }
        }
    }

    /// Every node non-finite (a pass that could not run).
    fn poison(&mut self) {
        self.v.fill([f64::NAN; 3]);
        self.u_next.fill([f64::NAN; 3]);
    }
}

/// A full block's share of a [`NodeUpdate`] (node `4 l + a` is corner
/// `a` of lane `l`).
#[derive(Debug)]
struct BlockUpdate<'a> {
    /// Time step (s).
    dt: f64,
    /// See [`NodeUpdate::v_top`].
    v_top: f64,
    /// The block's flags, if any of them is set.
    bc: Option<&'a [u8; 4 * LANES]>,
    /// Displacements before the step.
    u: &'a [[f64; 3]; 4 * LANES],
    /// Velocities (updated).
    v: &'a mut [[f64; 3]; 4 * LANES],
    /// Inverse masses.
    inv_mass: &'a [f64; 4 * LANES],
    /// Displacements after the step (written).
    u_next: &'a mut [[f64; 3]; 4 * LANES],
}

impl BlockUpdate<'_> {
    /// [`advance_tet`] of lane `l` with the block's forces `f`.
    #[inline(always)]
    fn tet<T: Real, const AVX2: bool>(&mut self, l: usize, f: &[[T; 3]; 4 * LANES]) {
        let (u, v) = (self.u.as_chunks::<4>().0, self.v.as_chunks_mut::<4>().0);
        let (im, un) = (
            self.inv_mass.as_chunks::<4>().0,
            self.u_next.as_chunks_mut::<4>().0,
        );
        if let (Some(u), Some(v), Some(im), Some(un), Some(f)) = (
            u.get(l),
            v.get_mut(l),
            im.get(l),
            un.get_mut(l),
            f.as_chunks::<4>().0.get(l),
        ) {
            advance_tet::<T, AVX2>(self.dt, u, v, im, un, f);
        }
    }

    /// [`constrain`] of the nodes of the lanes updated by
    /// [`BlockUpdate::tet`] (`slow[l] == 0`), if the block has flags.
    #[inline(always)]
    fn constrain(&mut self, slow: &[u8; LANES]) {
        let Some(bc) = self.bc else {
            return;
        };
        let (u, v) = (self.u.as_chunks::<4>().0, self.v.as_chunks_mut::<4>().0);
        let un = self.u_next.as_chunks_mut::<4>().0;
        let lanes = bc.as_chunks::<4>().0.iter().zip(slow);
        for ((bc, slow), (u, (v, un))) in lanes.zip(u.iter().zip(v.iter_mut().zip(un.iter_mut()))) {
            if *slow != 0 || u32::from_ne_bytes(*bc) == 0 {
                continue;
            }
            for (a, flag) in bc.iter().enumerate() {
                constrain(*flag, self.dt, self.v_top, &u[a], &mut v[a], &mut un[a]);
            }
        }
    }
}

/// A node's prescribed components after its update, as
/// [`crate::explicit::Model::advance`] sets them: fixed components at
/// rest (`u_next = u + dt 0`), a driven z (and not fixed) at `v_top`.
#[inline(always)]
fn constrain(flag: u8, dt: f64, v_top: f64, u: &[f64; 3], v: &mut [f64; 3], un: &mut [f64; 3]) {
    if flag == 0 {
        return;
    }
    for d in 0..3 {
        if flag & (1 << d) != 0 {
            v[d] = 0.0;
            un[d] = u[d] + dt * 0.0;
        }
    }
    if flag & bc::DRIVE_Z != 0 && flag & bc::FIX_Z == 0 {
        v[2] = v_top;
        un[2] = u[2] + dt * v_top;
    }
}

/// The central-difference update of one tet's four nodes with their
/// forces `f`: `v -= dt f / m`, `u_next = u + dt v`, the arithmetic of
/// [`crate::explicit::Model::advance`] (prescribed components are set
/// afterwards, [`constrain`]), as twelve components in three [`Lanes`], so
/// that the compiler vectorises it.
#[inline(always)]
fn advance_tet<T: Real, const AVX2: bool>(
    dt: f64,
    u: &[[f64; 3]; 4],
    v: &mut [[f64; 3]; 4],
    im: &[f64; 4],
    un: &mut [[f64; 3]; 4],
    f: &[[T; 3]; 4],
) {
    let dt = Lanes::splat(dt);
    // Components 4k .. 4k + 4 of the twelve (node = component / 3).
    let (u, v) = (u.as_flattened(), v.as_flattened_mut());
    let (un, f) = (un.as_flattened_mut(), f.as_flattened());
    let im: [Lanes<f64>; 3] = spread_nodes::<AVX2>(im);
    for (k, im) in im.into_iter().enumerate() {
        let lanes = |x: &[f64]| Lanes(core::array::from_fn(|l| x[4 * k + l]));
        let f = Lanes(core::array::from_fn(|l| f[4 * k + l].to_f64()));
        let vk = lanes(v) - dt * f * im;
        let uk = lanes(u) + dt * vk;
        v[4 * k..4 * k + 4].copy_from_slice(&vk.0);
        un[4 * k..4 * k + 4].copy_from_slice(&uk.0);
    }
}

/// A part's range of cohesive elements, mutable.
#[derive(Debug)]
pub struct ElementShare<'a, T> {
    /// Elements (model order).
    pub range: core::ops::Range<usize>,
    /// Point states.
    pub state: &'a mut [CohesiveState<T>],
    /// Elastic flags.
    pub elastic: &'a mut [bool],
    /// Node-force slots.
    pub forces: &'a mut [[T; 3]],
}

/// What the first pass reads of the whole model.
#[derive(Debug, Clone, Copy)]
pub struct Shared<'a, T> {
    /// Node displacements.
    pub u: &'a [[f64; 3]],
    /// Lamé constants.
    pub lambda: T,
    /// See `lambda`.
    pub mu: T,
    /// Point law.
    pub law: &'a CohesiveLaw<T>,
    /// Cohesive element data.
    pub cohesive: CohesiveData<'a, T>,
}

/// The read-only cohesive arrays.
#[derive(Debug, Clone, Copy)]
pub struct CohesiveData<'a, T> {
    /// Node ids.
    pub nodes: &'a [[u32; 6]],
    /// Reference positions.
    pub x0: &'a [[[T; 3]; 3]],
    /// Point weights.
    pub weight: &'a [T],
    /// Point strengths.
    pub strength: &'a [T],
    /// Fast-path limits.
    pub limit2: &'a [T],
}

/// Result of a part's first pass.
#[derive(Debug, Clone, Copy, Default)]
pub struct PassResult {
    /// Energies (when asked for).
    pub energy: Energy,
    /// Points the kernel rejected.
    pub rejected: usize,
    /// Tets with a slow face.
    pub slow_tets: usize,
}

/// First pass over one part: every tet's and face's fast-path force on
/// its own nodes, and the slow elements it owns into their slots.
pub fn first_pass<T: Real>(w: PartPass<'_, T>, s: Shared<'_, T>, energy: bool, isa: Isa) -> PassResult {
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Avx2 && Isa::Avx2.available() {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe {
            if energy {
                first_pass_avx2::<T, true>(w, s)
            } else {
                first_pass_avx2::<T, false>(w, s)
            }
        };
    }
    let _ = isa;
    if energy {
        first_pass_body::<T, true, false>(w, s)
    } else {
        first_pass_body::<T, false, false>(w, s)
    }
}

/// [`first_pass_body`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn first_pass_avx2<T: Real, const ENERGY: bool>(w: PartPass<'_, T>, s: Shared<'_, T>) -> PassResult {
    first_pass_body::<T, ENERGY, true>(w, s)
}

/// The first pass (see [`first_pass`]); `AVX2`: inlined only into
/// [`first_pass_avx2`], so it may use [`crate::lanes::avx2`].
#[inline(always)]
fn first_pass_body<T: Real, const ENERGY: bool, const AVX2: bool>(
    mut w: PartPass<'_, T>,
    s: Shared<'_, T>,
) -> PassResult {
    let u = s.u;
    let n_tets = w.part.tets.len();
    let node0 = 4 * w.part.tets.start;
    let mut out = PassResult::default();
    // Every partner index is at most `max_partner` (computed when the
    // blocks were built, which nothing outside this crate can change), so
    // below u.len() after this test, and the block loop reads `u`
    // unchecked. A model whose arrays do not fit its parts (`u` cut
    // short, say) gets non-finite forces.
    let own_nodes = u.get(node0..node0 + 4 * n_tets);
    let fits = w.max_partner as usize >= u.len()
        || own_nodes.is_none()
        || w.force.len() != 4 * n_tets
        || w.slow.len() != n_tets
        || w.blocks.len() != n_tets.div_ceil(LANES)
        || w.keep_force.len() != w.blocks.len()
        || w.update.as_ref().is_some_and(|up| {
            [
                up.u.len(),
                up.v.len(),
                up.inv_mass.len(),
                up.u_next.len(),
                up.bc.len(),
            ] != [4 * n_tets; 5]
                || up.constrained.len() != n_tets.div_ceil(LANES)
        });
    let Some(own_nodes) = own_nodes.filter(|_| !fits) else {
        w.force.fill([T::from_f64(f64::NAN); 3]);
        if let Some(up) = w.update.as_mut() {
            up.poison();
        }
        return out;
    };
    let (lambda, mu) = (Lanes::splat(s.lambda), Lanes::splat(s.mu));
    let (own_full, own_tail) = own_nodes.as_chunks::<{ 4 * LANES }>();
    let (force_full, force_tail) = w.force.as_chunks_mut::<{ 4 * LANES }>();
    let (slow_full, slow_tail) = w.slow.as_chunks_mut::<LANES>();
    let mut slow_work = SlowWork {
        links: w.links,
        own: &mut w.own,
        cross: &mut w.cross,
    };
    // The update's full blocks, and its last block's nodes if that is not
    // full.
    let mut update = w.update.take().map(|up| {
        let NodeUpdate {
            dt,
            v_top,
            bc,
            constrained,
            u,
            v,
            inv_mass,
            u_next,
        } = up;
        let (u, u_tail) = u.as_chunks::<{ 4 * LANES }>();
        let (v, v_tail) = v.as_chunks_mut::<{ 4 * LANES }>();
        let (im, im_tail) = inv_mass.as_chunks::<{ 4 * LANES }>();
        let (un, un_tail) = u_next.as_chunks_mut::<{ 4 * LANES }>();
        let (bc, bc_tail) = bc.as_chunks::<{ 4 * LANES }>();
        let bc = bc.iter().zip(constrained).map(|(bc, c)| c.then_some(bc));
        let full = u
            .iter()
            .zip(v.iter_mut())
            .zip(im.iter().zip(un.iter_mut()))
            .zip(bc);
        let tail = NodeUpdate {
            dt,
            v_top,
            bc: bc_tail,
            constrained: &[],
            u: u_tail,
            v: v_tail,
            inv_mass: im_tail,
            u_next: un_tail,
        };
        (full, tail)
    });
    let blocks = w.blocks.iter().zip(w.keep_force);
    let io = own_full
        .iter()
        .zip(force_full.iter_mut().zip(slow_full.iter_mut()));
    for (b, ((blk, keep), (own, (force, slow)))) in blocks.zip(io).enumerate() {
        let update = update.as_mut().and_then(|(full, tail)| {
            let (((u, v), (inv_mass, u_next)), bc) = full.next()?;
            Some(BlockUpdate {
                dt: tail.dt,
                v_top: tail.v_top,
                bc,
                u,
                v,
                inv_mass,
                u_next,
            })
        });
        let io = BlockIo {
            own,
            force,
            slow,
            keep: *keep,
            update,
        };
        let at = BlockAt {
            first: LANES * b,
            count: LANES,
        };
        block_pass::<T, ENERGY, AVX2>(blk, io, at, (lambda, mu), &mut slow_work, &s, &mut out);
    }
    // A part's last block if it is not full: through copies padded with
    // zeros (zero geometry, stiffness and inverse mass in its blocks).
    let count = n_tets % LANES;
    if let (true, Some(blk)) = (count > 0, w.blocks.last()) {
        let mut own = [[0.0; 3]; 4 * LANES];
        let mut force = [[T::ZERO; 3]; 4 * LANES];
        let mut slow = [0; LANES];
        let (mut u, mut v, mut un) = (
            [[0.0; 3]; 4 * LANES],
            [[0.0; 3]; 4 * LANES],
            [[0.0; 3]; 4 * LANES],
        );
        let mut inv_mass = [0.0; 4 * LANES];
        let mut bc = [0; 4 * LANES];
        copy_front(&mut own, own_tail);
        if let Some((_, tail)) = update.as_ref() {
            copy_front(&mut bc, tail.bc);
            copy_front(&mut u, tail.u);
            copy_front(&mut v, tail.v);
            copy_front(&mut inv_mass, tail.inv_mass);
        }
        let io = BlockIo {
            own: &own,
            force: &mut force,
            slow: &mut slow,
            keep: true,
            update: update.as_ref().map(|(_, tail)| BlockUpdate {
                dt: tail.dt,
                v_top: tail.v_top,
                bc: Some(&bc),
                u: &u,
                v: &mut v,
                inv_mass: &inv_mass,
                u_next: &mut un,
            }),
        };
        let at = BlockAt {
            first: n_tets - count,
            count,
        };
        block_pass::<T, ENERGY, AVX2>(blk, io, at, (lambda, mu), &mut slow_work, &s, &mut out);
        copy_front(force_tail, &force);
        copy_front(slow_tail, &slow);
        if let Some((_, tail)) = update.as_mut() {
            copy_front(tail.v, &v);
            copy_front(tail.u_next, &un);
        }
    }
    out
}

/// Copies the first items of `src` over those of `dst` (as many as the
/// shorter has).
fn copy_front<X: Copy>(dst: &mut [X], src: &[X]) {
    let n = dst.len().min(src.len());
    if let (Some(d), Some(s)) = (dst.get_mut(..n), src.get(..n)) {
        d.copy_from_slice(s);
    }
}

/// A block's own memory in the first pass (node `4 l + a` is corner `a`
/// of lane `l`).
struct BlockIo<'a, T> {
    /// Its nodes' displacements.
    own: &'a [[f64; 3]; 4 * LANES],
    /// Its nodes' forces (written).
    force: &'a mut [[T; 3]; 4 * LANES],
    /// Its tets' slow-face bits (written).
    slow: &'a mut [u8; LANES],
    /// Its [`Faces::keep_force`].
    keep: bool,
    /// Its share of the fused node update.
    update: Option<BlockUpdate<'a>>,
}

/// Where a block is in its part.
#[derive(Debug, Clone, Copy)]
struct BlockAt {
    /// Its first tet (part-local).
    first: usize,
    /// Its tets ([`LANES`] but in a part's last block).
    count: usize,
}

/// What a part's slow elements need.
struct SlowWork<'p, 'a, T> {
    /// The part's tets' links.
    links: &'a [FaceLinks],
    /// See [`PartPass::own`].
    own: &'p mut ElementShare<'a, T>,
    /// See [`PartPass::cross`].
    cross: &'p mut ElementShare<'a, T>,
}

/// One block of the first pass: its forces (see [`block_forces`]) stored
/// (or, in a fused step of an all-fast block that need not keep them,
/// only used), its tets' nodes updated where their forces are complete,
/// its slow bits written and its slow elements computed.
#[inline(always)]
fn block_pass<T: Real, const ENERGY: bool, const AVX2: bool>(
    blk: &TetBlock<T>,
    io: BlockIo<'_, T>,
    at: BlockAt,
    (lambda, mu): (Lanes<T>, Lanes<T>),
    slow_work: &mut SlowWork<'_, '_, T>,
    s: &Shared<'_, T>,
    out: &mut PassResult,
) {
    let BlockAt { first, count } = at;
    let mut owned = [Lanes::ZERO; 4];
    if ENERGY {
        for (l, link) in slow_work.links.iter().skip(first).take(count).enumerate() {
            for (f, o) in owned.iter_mut().enumerate() {
                o.0[l] = if link.owner & (1 << f) != 0 {
                    T::ONE
                } else {
                    T::ZERO
                };
            }
        }
    }
    let forces = block_forces::<T, ENERGY, AVX2>(blk, io.own, s.u, lambda, mu, &owned);
    let slow = forces.slow();
    // The common case: no slow face in the block.
    let all_fast = slow == [0; LANES];
    let BlockForces {
        f,
        tet_energy,
        face_energy,
        ..
    } = forces;
    if ENERGY {
        out.energy.tets += tet_energy.sum_f64(count);
        out.energy.cohesive += face_energy.sum_f64(count);
    }
    *io.slow = slow;
    let mut update = io.update;
    if let (Some(up), true) = (update.as_mut(), all_fast && !io.keep) {
        let mut buffer = LineAligned([[T::ZERO; 3]; 4 * LANES]);
        store_corners::<T, AVX2>(&f, &mut buffer.0);
        for l in 0..LANES {
            up.tet::<T, AVX2>(l, &buffer.0);
        }
        up.constrain(&[0; LANES]);
        return;
    }
    store_corners::<T, AVX2>(&f, io.force);
    // The tets whose forces are complete (no slow face) update their
    // nodes now; the others in the second pass.
    if let Some(up) = update.as_mut() {
        for (l, bits) in slow.iter().enumerate() {
            if *bits == 0 {
                up.tet::<T, AVX2>(l, io.force);
            }
        }
        up.constrain(&slow);
    }
    if all_fast {
        return;
    }
    for (l, bits) in slow.iter().enumerate().take(count) {
        if *bits == 0 {
            continue;
        }
        out.slow_tets += 1;
        let Some(link) = slow_work.links.get(first + l) else {
            continue;
        };
        for face in 0..4 {
            if bits & link.owner & (1 << face) != 0 {
                let e = link.element[face] as usize;
                slow_element(slow_work.own, slow_work.cross, s, e, ENERGY, out);
            }
        }
    }
}

/// A buffer on the stack aligned to a cache line, so that its vector
/// loads and stores never straddle two lines.
#[repr(C, align(64))]
struct LineAligned<X>(X);

/// What [`block_forces`] returns.
struct BlockForces<T> {
    /// Forces on the four corners, per component.
    f: [[Lanes<T>; 3]; 4],
    /// Strain energies (with `ENERGY`).
    tet_energy: Lanes<T>,
    /// Energies of the fast faces whose elements the tets own (with `ENERGY`).
    face_energy: Lanes<T>,
    /// Per face, 1 in the lanes where it took the fast path, else 0.
    fast: [Lanes<T>; 4],
}

impl<T: Real> BlockForces<T> {
    /// Per lane, bit `f`: face `f` needs the slow path.
    #[inline(always)]
    fn slow(&self) -> [u8; LANES] {
        let all = self.fast[0] * self.fast[1] * self.fast[2] * self.fast[3];
        let mut bits = [0; LANES];
        if all.0.iter().all(|v| *v == T::ONE) {
            return bits;
        }
        for (face, fast) in self.fast.iter().enumerate() {
            for (b, v) in bits.iter_mut().zip(fast.0) {
                *b |= u8::from(v != T::ONE) << face;
            }
        }
        bits
    }
}

/// The block's forces (`f[a][i]`, lane `l`) written to its nodes (node
/// `4 l + a`): 4 x 4 transposes in AVX2, lane by lane otherwise.
#[inline(always)]
fn store_corners<T: Real, const AVX2: bool>(f: &[[Lanes<T>; 3]; 4], out: &mut [[T; 3]; 4 * LANES]) {
    // Stored lane by lane first: whole vectors, which is what makes the
    // compiler vectorise the arithmetic across lanes (it vectorises from
    // the stores back), then transposed to nodes.
    let mut lanes = LineAligned([[Lanes([T::ZERO; LANES]); 3]; 4]);
    for (x, fa) in lanes.0.iter_mut().zip(f) {
        for (y, v) in x.iter_mut().zip(fa) {
            *y = *v;
        }
    }
    let lanes = &core::hint::black_box(&lanes).0;
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        let (f, out): (&dyn Any, &mut dyn Any) = (lanes, out);
        if let (Some(f), Some(out)) = (f.downcast_ref(), out.downcast_mut()) {
            // SAFETY: `AVX2` code runs only where the CPU has AVX2
            // (`first_pass` checks before it calls `first_pass_avx2`).
            unsafe { avx2::store_corners(f, out) };
            return;
        }
        if let (Some(f), Some(out)) = (f.downcast_ref(), out.downcast_mut()) {
            // SAFETY: as above.
            unsafe { avx2::store_corners_f32(f, out) };
            return;
        }
    }
    for l in 0..LANES {
        for (a, fa) in lanes.iter().enumerate() {
            out[4 * l + a] = [fa[0].0[l], fa[1].0[l], fa[2].0[l]];
        }
    }
}

/// A tet's four inverse masses over its twelve components, as the three
/// vectors of components `4 k .. 4 k + 4` (component `c` is node `c / 3`'s).
#[inline(always)]
fn spread_nodes<const AVX2: bool>(im: &[f64]) -> [Lanes<f64>; 3] {
    #[cfg(target_arch = "x86_64")]
    if let (true, Some(m)) = (AVX2, im.first_chunk()) {
        // SAFETY: as in `store_corners`.
        return unsafe { avx2::spread_nodes(m) };
    }
    core::array::from_fn(|k| Lanes(core::array::from_fn(|l| im[(4 * k + l) / 3])))
}

/// The block's own corner displacements per corner and component (lane
/// `l` of `[a][i]`: node `4 l + a`).
#[inline(always)]
fn load_corners<const AVX2: bool>(own: &[[f64; 3]; 4 * LANES]) -> [[Lanes<f64>; 3]; 4] {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: as in `store_corners`.
        return unsafe { avx2::load_corners(own) };
    }
    core::array::from_fn(|a| core::array::from_fn(|i| Lanes(core::array::from_fn(|l| own[4 * l + a][i]))))
}

/// The jumps `u_p - u_own` from the block's corner displacements `own`
/// to their partners (component offsets `at` in `flat`, one per lane),
/// computed in f64 and then rounded to `T` (as the element path does: in
/// f32, rounding u first would lose the jump to cancellation).
///
/// # Safety
/// `at[l] + 3 <= flat.len()` for every lane.
#[inline(always)]
unsafe fn jump<T: Real, const AVX2: bool>(
    flat: &[f64],
    at: [u32; LANES],
    own: &[Lanes<f64>; 3],
) -> [Lanes<T>; 3] {
    #[cfg(target_arch = "x86_64")]
    if AVX2 {
        // SAFETY: the CPU has AVX2 (as in `store_corners`); the offsets
        // are in bounds (the caller's promise).
        let d = unsafe { avx2::jump(flat, at, own) };
        if let Some(d) = (&d as &dyn Any).downcast_ref::<[Lanes<T>; 3]>() {
            return *d;
        }
        return d.map(|x| Lanes(x.0.map(T::from_f64)));
    }
    // SAFETY: the caller's promise.
    let up = at.map(|a| unsafe { flat.get_unchecked(a as usize..a as usize + 3) });
    core::array::from_fn(|i| Lanes(core::array::from_fn(|l| T::from_f64(up[l][i] - own[i].0[l]))))
}

/// The four tets of `blk` with own corner displacements `own` (node
/// `4 l + a` is corner `a` of lane `l`): the internal force of each tet
/// (`f_a = V sigma grad N_a`) plus Eq. (1) of the fast faces.
#[inline(always)]
fn block_forces<T: Real, const ENERGY: bool, const AVX2: bool>(
    blk: &TetBlock<T>,
    own: &[[f64; 3]; 4 * LANES],
    u: &[[f64; 3]],
    lambda: Lanes<T>,
    mu: Lanes<T>,
    owned: &[Lanes<T>; 4],
) -> BlockForces<T> {
    let own = load_corners::<AVX2>(own);
    let ua = own.map(|a| a.map(|x| Lanes(x.0.map(T::from_f64))));
    let (f, tet_energy) = solid::internal_force(&blk.geo, lambda, mu, &ua);
    let mut out = BlockForces {
        f,
        tet_energy,
        face_energy: Lanes::ZERO,
        fast: [Lanes::ZERO; 4],
    };
    face::<T, 0, ENERGY, AVX2>(blk, &own, u, owned, &mut out);
    face::<T, 1, ENERGY, AVX2>(blk, &own, u, owned, &mut out);
    face::<T, 2, ENERGY, AVX2>(blk, &own, u, owned, &mut out);
    face::<T, 3, ENERGY, AVX2>(blk, &own, u, owned, &mut out);
    out
}

/// Face `F` of the four tets (every partner index below `u.len()`, which
/// the caller checks): Eq. (1) below onset, `f_own -= w K (u_p -
/// u_own)` for each corner and its partner `p`, where the element is on
/// the fast path; the others are marked slow. With `ENERGY`, the
/// element's energy `w K |d|^2 / 2` is counted in the lanes where
/// `owned[F]` is 1 (the tet owns the element).
#[inline(always)]
fn face<T: Real, const F: usize, const ENERGY: bool, const AVX2: bool>(
    blk: &TetBlock<T>,
    own: &[[Lanes<f64>; 3]; 4],
    u: &[[f64; 3]],
    owned: &[Lanes<T>; 4],
    out: &mut BlockForces<T>,
) {
    let corners = FACE[F];
    let mut d = [[Lanes::ZERO; 3]; 3];
    let flat = u.as_flattened();
    for (j, dj) in d.iter_mut().enumerate() {
        // SAFETY: every partner of the block is a node of `u` (checked
        // for the whole part at the start of the pass).
        *dj = unsafe { jump::<T, AVX2>(flat, blk.partner_at[F][j], &own[corners[j]]) };
    }
    let d2 = [
        d[0][0] * d[0][0] + d[0][1] * d[0][1] + d[0][2] * d[0][2],
        d[1][0] * d[1][0] + d[1][1] * d[1][1] + d[1][2] * d[1][2],
        d[2][0] * d[2][0] + d[2][1] * d[2][1] + d[2][2] * d[2][2],
    ];
    // 1 on the fast path, 0 where the element needs the kernel.
    let fast = d2[0].max(d2[1]).max(d2[2]).lt_one(blk.limit2[F]);
    let k = blk.stiffness[F] * fast;
    for (j, dj) in d.iter().enumerate() {
        let fc = &mut out.f[corners[j]];
        for i in 0..3 {
            fc[i] = fc[i] - k * dj[i];
        }
    }
    if ENERGY {
        let half_stiffness = Lanes::splat(T::HALF) * blk.stiffness[F] * owned[F];
        out.face_energy = out.face_energy + half_stiffness * fast * (d2[0] + d2[1] + d2[2]);
    }
    out.fast[F] = fast;
}

/// Element `e` (owned by the part of `w`) through the kernel, into its
/// slots.
fn slow_element<'a, T: Real>(
    own: &mut ElementShare<'a, T>,
    cross: &mut ElementShare<'a, T>,
    s: &Shared<'_, T>,
    e: usize,
    energy: bool,
    out: &mut PassResult,
) {
    let share = if own.range.contains(&e) {
        own
    } else if cross.range.contains(&e) {
        cross
    } else {
        return;
    };
    let k = e - share.range.start;
    let c = &s.cohesive;
    let (Some(state), Some(elastic), Some(forces)) = (
        share.state.get_mut(POINTS * k..POINTS * (k + 1)),
        share.elastic.get_mut(k..k + 1),
        share.forces.get_mut(ELEMENT_NODES * k..ELEMENT_NODES * (k + 1)),
    ) else {
        return;
    };
    let chunk = CohesiveChunk {
        nodes: &c.nodes[e..e + 1],
        x0: &c.x0[e..e + 1],
        weight: &c.weight[e..e + 1],
        strength: &c.strength[POINTS * e..POINTS * (e + 1)],
        state,
        elastic,
        limit2: &c.limit2[e..e + 1],
        integration: Integration::Nodal,
    };
    let (en, counts) = cohesive::forces_by::<T, 1>(s.law, chunk, s.u, SlotForces { f: forces }, energy);
    out.energy.cohesive += en.elastic;
    out.energy.dissipated += en.dissipated;
    out.rejected += counts.rejected;
}

/// One part's share of the second pass.
#[derive(Debug)]
pub struct PartFinish<'a, T> {
    /// The part.
    pub part: &'a Part,
    /// Its blocks (fast-path limits refreshed).
    pub blocks: &'a mut [TetBlock<T>],
    /// Its tets' links.
    pub links: &'a [FaceLinks],
    /// Its tets' slow-face bits.
    pub slow: &'a [u8],
    /// Its nodes' forces.
    pub force: &'a mut [[T; 3]],
    /// The node update of its tets with slow faces, if asked for.
    pub update: Option<NodeUpdate<'a>>,
}

/// Second pass over one part: the slots of its slow faces added to their
/// corners, their fast-path limits refreshed from the elements' elastic
/// flags, and (if asked for) those tets' nodes updated.
pub fn second_pass<T: Real>(
    mut w: PartFinish<'_, T>,
    element_forces: &[[T; 3]],
    elastic: &[bool],
    limit2: &[T],
) {
    // The slow tets, found eight slow-bit bytes at a time (few are set).
    let (groups, _) = w.slow.as_chunks::<8>();
    let candidates = groups
        .iter()
        .enumerate()
        .filter(|(_, g)| u64::from_ne_bytes(**g) != 0)
        .flat_map(|(i, _)| 8 * i..8 * i + 8)
        .chain(8 * groups.len()..w.slow.len());
    for t in candidates {
        let (Some(bits), Some(link)) = (w.slow.get(t), w.links.get(t)) else {
            continue;
        };
        if *bits == 0 {
            continue;
        }
        for (face, (corners, (element, pick))) in
            FACE.iter().zip(link.element.iter().zip(&link.pick)).enumerate()
        {
            let e = *element as usize;
            if bits & (1 << face) == 0 || *element == NONE {
                continue;
            }
            for (j, c) in corners.iter().enumerate() {
                let slot = element_forces.get(ELEMENT_NODES * e + pick[j] as usize);
                if let (Some(f), Some(s)) = (w.force.get_mut(4 * t + c), slot) {
                    f[0] += s[0];
                    f[1] += s[1];
                    f[2] += s[2];
                }
            }
            if let (Some(blk), Some(el), Some(l2)) =
                (w.blocks.get_mut(t / LANES), elastic.get(e), limit2.get(e))
            {
                blk.limit2[face].0[t % LANES] = if *el { *l2 } else { -T::ONE };
            }
        }
        if let Some(up) = w.update.as_mut() {
            up.tet(t, w.force);
        }
    }
}
