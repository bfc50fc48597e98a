//! The face assembly's first pass over one part.

use hfdem_kernel::Real;

use super::FaceLinks;
use super::TetBlock;
use super::block::{BlockAt, BlockIo, SlowWork, block_pass};
use super::work::{ElementShare, PassResult, Shared};
use crate::solver::central_difference::{BlockUpdate, NodeUpdate};
use crate::solver::lanes::{Avx2, Baseline, Isa, LANES, Lanes, Simd};
use crate::solver::layout::Part;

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
    /// Its blocks' [`super::Faces::keep_force`].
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

/// First pass over one part: every tet's and face's fast-path force on
/// its own nodes, and the slow elements it owns into their slots; in
/// AVX2 if `isa` asks for it and the CPU has it.
pub fn first_pass<T: Real>(w: PartPass<'_, T>, s: Shared<'_, T>, energy: bool, isa: Isa) -> PassResult {
    if let (Isa::Avx2, Some(avx2)) = (isa, Avx2::detect()) {
        return if energy {
            first_pass_avx2::<T, true>(avx2, w, s)
        } else {
            first_pass_avx2::<T, false>(avx2, w, s)
        };
    }
    if energy {
        first_pass_body::<T, true, Baseline>(Baseline, w, s)
    } else {
        first_pass_body::<T, false, Baseline>(Baseline, w, s)
    }
}

/// [`first_pass_body`] compiled for AVX2, which the token proves the CPU
/// has.
#[allow(unsafe_code)]
fn first_pass_avx2<T: Real, const ENERGY: bool>(
    avx2: Avx2,
    w: PartPass<'_, T>,
    s: Shared<'_, T>,
) -> PassResult {
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn compiled<T: Real, const ENERGY: bool>(avx2: Avx2, w: PartPass<'_, T>, s: Shared<'_, T>) -> PassResult {
        first_pass_body::<T, ENERGY, Avx2>(avx2, w, s)
    }
    #[cfg(target_arch = "x86_64")]
    // SAFETY: an `Avx2` token exists only where the CPU has AVX2.
    return unsafe { compiled::<T, ENERGY>(avx2, w, s) };
    #[cfg(not(target_arch = "x86_64"))]
    first_pass_body::<T, ENERGY, Avx2>(avx2, w, s)
}

/// The first pass (see [`first_pass`]), in the instruction set of `S`
/// (inlined into [`first_pass_avx2`] for [`Avx2`], whose data movement
/// it then uses).
#[inline(always)]
fn first_pass_body<T: Real, const ENERGY: bool, S: Simd>(
    simd: S,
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
    let mismatched = w.max_partner as usize >= u.len()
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
    let Some(own_nodes) = own_nodes.filter(|_| !mismatched) else {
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
        block_pass::<T, ENERGY, S>(blk, io, at, (simd, lambda, mu), &mut slow_work, &s, &mut out);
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
        block_pass::<T, ENERGY, S>(blk, io, at, (simd, lambda, mu), &mut slow_work, &s, &mut out);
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
