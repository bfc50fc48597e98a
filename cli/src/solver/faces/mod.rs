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
//! tet whose part owns it (the part [`crate::solver`] gives it), with
//! the kernel's Eqs. (2)-(6) through [`crate::solver::cohesive::forces`]: its six node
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

mod block;
mod first_pass;
mod second_pass;
mod work;

pub use first_pass::{PartPass, first_pass};
pub use second_pass::{PartFinish, second_pass};
pub use work::{CohesiveData, ElementShare, PassResult, Shared};

use hfdem_kernel::{CohesiveLaw, Real};

use super::cohesive::{Cohesive, Rule};
use super::lanes::{Isa, LANES, Lanes};
use super::layout::Part;
use super::solid::TetGeometry;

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
            || cohesive.integration != Rule::Nodal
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
                let c = cohesive.scale.get(e).copied().unwrap_or(T::ONE);
                blk.stiffness[f].0[l] = w * (c * k);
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
