//! The face assembly's second pass over one part: the slow faces' slots.

use hfdem_kernel::Real;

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
