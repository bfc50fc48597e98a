//! One block of four tets in the face assembly's first pass: the tets'
//! internal forces and the fast faces' penalty pull in [`Lanes`], the
//! slow faces through the kernel.

use hfdem_kernel::Real;

use super::work::{ElementShare, PassResult, Shared};
use super::{ELEMENT_NODES, FACE, FaceLinks, TetBlock};
use crate::solver::central_difference::BlockUpdate;
use crate::solver::cohesive::{self, CohesiveChunk, POINTS, Rule, SlotForces, penalty};
use crate::solver::lanes::{Arith, LANES, Lanes, LineAligned, Simd, jump, load_corners, store_corners};
use crate::solver::solid;

/// A block's own memory in the first pass (node `4 l + a` is corner `a`
/// of lane `l`).
pub(crate) struct BlockIo<'a, T> {
    /// Its nodes' displacements.
    pub(crate) own: &'a [[f64; 3]; 4 * LANES],
    /// Its nodes' forces (written).
    pub(crate) force: &'a mut [[T; 3]; 4 * LANES],
    /// Its tets' slow-face bits (written).
    pub(crate) slow: &'a mut [u8; LANES],
    /// Its [`Faces::keep_force`].
    pub(crate) keep: bool,
    /// Its share of the fused node update.
    pub(crate) update: Option<BlockUpdate<'a>>,
}

/// Where a block is in its part.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlockAt {
    /// Its first tet (part-local).
    pub(crate) first: usize,
    /// Its tets ([`LANES`] but in a part's last block).
    pub(crate) count: usize,
}

/// What a part's slow elements need.
pub(crate) struct SlowWork<'p, 'a, T> {
    /// The part's tets' links.
    pub(crate) links: &'a [FaceLinks],
    /// See [`PartPass::own`].
    pub(crate) own: &'p mut ElementShare<'a, T>,
    /// See [`PartPass::cross`].
    pub(crate) cross: &'p mut ElementShare<'a, T>,
}

/// One block of the first pass: its forces (see [`block_forces`]) stored
/// (or, in a fused step of an all-fast block that need not keep them,
/// only used), its tets' nodes updated where their forces are complete,
/// its slow bits written and its slow elements computed.
#[inline(always)]
pub(crate) fn block_pass<T: Real, const ENERGY: bool, S: Simd>(
    blk: &TetBlock<T>,
    io: BlockIo<'_, T>,
    at: BlockAt,
    (simd, lambda, mu): (S, Lanes<T>, Lanes<T>),
    slow_work: &mut SlowWork<'_, '_, T>,
    s: &Shared<'_, T>,
    out: &mut PassResult,
) {
    let BlockAt { first, count } = at;
    let mut owned = [Lanes::ZERO; 4];
    if ENERGY {
        for (l, link) in slow_work.links.iter().skip(first).take(count).enumerate() {
            // 1 or 0 without a branch (which the random ownership mispredicts).
            for (f, o) in owned.iter_mut().enumerate() {
                o.0[l] = T::from_f64(f64::from((link.owner >> f) & 1));
            }
        }
    }
    let forces = block_forces::<T, ENERGY, S>(simd, blk, io.own, s.u, lambda, mu, &owned);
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
        store_corners::<T, S>(simd, &f, &mut buffer.0);
        for l in 0..LANES {
            up.tet::<T, S>(simd, l, &buffer.0);
        }
        up.constrain(&[0; LANES]);
        return;
    }
    store_corners::<T, S>(simd, &f, io.force);
    // The tets whose forces are complete (no slow face) update their
    // nodes now; the others in the second pass.
    // The lanes with slow faces, one bit each: the loops below visit the
    // set (or clear) bits in lane order, without a branch per lane that
    // the scattered damage would mispredict.
    let slow_lanes = slow
        .iter()
        .enumerate()
        .fold(0u32, |m, (l, bits)| m | (u32::from(*bits != 0) << l));
    if let Some(up) = update.as_mut() {
        for l in set_bits(!slow_lanes & ((1 << LANES) - 1)) {
            up.tet::<T, S>(simd, l, io.force);
        }
        up.constrain(&slow);
    }
    if all_fast {
        return;
    }
    for l in set_bits(slow_lanes & ((1 << count) - 1)) {
        out.slow_tets += 1;
        let (Some(link), Some(bits)) = (slow_work.links.get(first + l), slow.get(l)) else {
            continue;
        };
        for face in set_bits(u32::from(bits & link.owner)) {
            let e = link.element[face] as usize;
            slow_element(slow_work.own, slow_work.cross, s, e, ENERGY, out);
        }
    }
}

/// The indices of the set bits of `m`, lowest first.
#[inline(always)]
pub(crate) fn set_bits(mut m: u32) -> impl Iterator<Item = usize> {
    core::iter::from_fn(move || {
        (m != 0).then(|| {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            i
        })
    })
}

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
        // One branch for the four lanes (`all` would take one per lane).
        if all.0.iter().fold(true, |fast, v| fast & (*v == T::ONE)) {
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

/// The four tets of `blk` with own corner displacements `own` (node
/// `4 l + a` is corner `a` of lane `l`): the internal force of each tet
/// (`f_a = V sigma grad N_a`) plus Eq. (1) of the fast faces.
#[inline(always)]
fn block_forces<T: Real, const ENERGY: bool, S: Simd>(
    simd: S,
    blk: &TetBlock<T>,
    own: &[[f64; 3]; 4 * LANES],
    u: &[[f64; 3]],
    lambda: Lanes<T>,
    mu: Lanes<T>,
    owned: &[Lanes<T>; 4],
) -> BlockForces<T> {
    let own = load_corners(simd, own);
    let ua = own.map(|a| a.map(|x| Lanes(x.0.map(T::from_f64))));
    let (f, tet_energy) = solid::internal_force(&blk.geo, lambda, mu, &ua);
    let mut out = BlockForces {
        f,
        tet_energy,
        face_energy: Lanes::ZERO,
        fast: [Lanes::ZERO; 4],
    };
    face::<T, 0, ENERGY, S>(simd, blk, &own, u, owned, &mut out);
    face::<T, 1, ENERGY, S>(simd, blk, &own, u, owned, &mut out);
    face::<T, 2, ENERGY, S>(simd, blk, &own, u, owned, &mut out);
    face::<T, 3, ENERGY, S>(simd, blk, &own, u, owned, &mut out);
    out
}

/// Face `F` of the four tets (every partner index below `u.len()`, which
/// the caller checks): Eq. (1) below onset, `f_own -= w K (u_p -
/// u_own)` for each corner and its partner `p`, where the element is on
/// the fast path; the others are marked slow. With `ENERGY`, the
/// element's energy `w K |d|^2 / 2` is counted in the lanes where
/// `owned[F]` is 1 (the tet owns the element).
#[allow(unsafe_code)] // The unchecked partner reads of `jump`.
#[inline(always)]
fn face<T: Real, const F: usize, const ENERGY: bool, S: Simd>(
    simd: S,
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
        *dj = unsafe { jump::<T, S>(simd, flat, blk.partner_at[F][j], &own[corners[j]]) };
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
        let pull = penalty::isotropic(k, *dj);
        let fc = &mut out.f[corners[j]];
        for i in 0..3 {
            fc[i] = fc[i] - pull[i];
        }
    }
    if ENERGY {
        let half_stiffness = Lanes::splat(T::HALF) * blk.stiffness[F] * owned[F];
        let energy = penalty::isotropic_energy(half_stiffness * fast, d2[0] + d2[1] + d2[2]);
        out.face_energy = out.face_energy + energy;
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
        initial: &[],
        offset: &[],
        scale: c.scale.get(e..e + 1).unwrap_or(&[]),
        integration: Rule::Nodal,
    };
    let (en, counts) = cohesive::forces_by::<T, 1>(
        cohesive::PointLaw::Intrinsic(s.law),
        chunk,
        s.u,
        SlotForces { f: forces },
        energy,
    );
    out.energy.cohesive += en.elastic;
    out.energy.dissipated += en.dissipated;
    out.energy.damaged_closed += en.damaged_closed;
    out.rejected += counts.rejected;
}

#[cfg(test)]
mod tests {
    use super::set_bits;

    #[test]
    fn set_bits_visits_every_set_bit_lowest_first_works() {
        assert_eq!(set_bits(0).count(), 0);
        assert_eq!(set_bits(0b1011).collect::<Vec<_>>(), [0, 1, 3]);
        assert_eq!(set_bits(1 << 31).collect::<Vec<_>>(), [31]);
        // Every mask of four lanes: the bits it has, in order.
        for m in 0u32..16 {
            let want: Vec<usize> = (0..4).filter(|l| m & (1 << l) != 0).collect();
            assert_eq!(set_bits(m).collect::<Vec<_>>(), want, "{m:#06b}");
        }
    }
}
