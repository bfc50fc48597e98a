//! The face assembly's second pass over one part: the slow faces' slots.

use hfdem_kernel::Real;

use super::block::set_bits;
use super::{ELEMENT_NODES, FACE, FaceLinks, NONE, TetBlock};
use crate::solver::central_difference::NodeUpdate;
use crate::solver::lanes::LANES;
use crate::solver::layout::Part;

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
    // The slow tets in order, found eight slow-bit bytes at a time (few
    // are set), then bit by bit: no branch per tet or face that the
    // scattered damage would mispredict.
    let slow = w.slow;
    let (groups, tail) = slow.as_chunks::<8>();
    let group_tets = groups.iter().enumerate().flat_map(|(i, g)| {
        let word = u64::from_le_bytes(*g);
        // One bit per byte that is not zero, at the byte's lowest bit.
        let mut any = 0u32;
        for b in 0..8 {
            any |= u32::from((word >> (8 * b)) & 0xff != 0) << b;
        }
        set_bits(any).map(move |b| 8 * i + b)
    });
    let tail_tets = (8 * groups.len()..8 * groups.len() + tail.len()).filter(|t| slow.get(*t) != Some(&0));
    for t in group_tets.chain(tail_tets) {
        let (Some(bits), Some(link)) = (slow.get(t), w.links.get(t)) else {
            continue;
        };
        for face in set_bits(u32::from(*bits & 0xf)) {
            let (Some(corners), Some(element), Some(pick)) =
                (FACE.get(face), link.element.get(face), link.pick.get(face))
            else {
                continue;
            };
            let e = *element as usize;
            if *element == NONE {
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
