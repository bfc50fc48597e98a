//! The broad phase: the (node, face) pairs that may touch before the next
//! rebuild, found on a uniform grid of cells.
//!
//! The cells are cubes of side `largest face extent + reach`, `reach` the
//! depth cap plus the skin, over the box of the surface nodes' current
//! positions (twice as large, as often as needed, while the grid would
//! hold more than [`CELLS_PER_NODE`] cells per node: far-flung fragments
//! do not blow the grid up). Every node goes into the cell it is in
//! (counting sort, so a cell's nodes are in node order); every face looks
//! in the cells its box, grown by `reach`, overlaps, and takes the nodes
//! inside that grown box that the neighbourhood rule lets touch it. The
//! pairs come out sorted by (node, face): the narrow phase visits them in
//! that order, so the forces are summed in the same order whatever the
//! threads.
//!
//! Why it is enough until a node has moved more than half the skin: a
//! node that touches a face at most `depth` deep lies in the face's box
//! grown by `depth`; if neither it nor the face's nodes moved more than
//! `skin / 2` since the build, it was, at the build, in the face's box
//! (then) grown by `depth + skin`.

/// At most this many cells per node (plus a few): the grid's memory and
/// its clearing stay linear in the nodes.
pub const CELLS_PER_NODE: usize = 4;

/// The candidate pairs of the surface nodes at `x` (mm) and the faces
/// `faces` (indices into `x`): each node in the box of a face grown by
/// `reach` (mm), if `may_touch(node, face)`; sorted by (node, face).
/// Non-finite positions touch nothing. Returns the pairs and how many the
/// rule refused.
pub fn candidates(
    x: &[[f64; 3]],
    faces: &[[u32; 3]],
    reach: f64,
    may_touch: impl Fn(usize, usize) -> bool,
) -> (Vec<[u32; 2]>, usize) {
    let finite = |p: &[f64; 3]| p.iter().all(|c| c.is_finite());
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in x.iter().filter(|p| finite(p)) {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    if !(lo[0] <= hi[0]) {
        return (Vec::new(), 0);
    }
    let boxes: Vec<([f64; 3], [f64; 3])> = faces
        .iter()
        .map(|f| {
            let p = f.map(|i| x[i as usize]);
            if !p.iter().all(finite) {
                return ([f64::NAN; 3], [f64::NAN; 3]);
            }
            let lo = [0, 1, 2].map(|d| p[0][d].min(p[1][d]).min(p[2][d]) - reach);
            let hi = [0, 1, 2].map(|d| p[0][d].max(p[1][d]).max(p[2][d]) + reach);
            (lo, hi)
        })
        .collect();
    let extent = boxes
        .iter()
        .filter(|(l, h)| l.iter().chain(h).all(|c| c.is_finite()))
        .map(|(l, h)| (0..3).map(|d| h[d] - l[d] - 2.0 * reach).fold(0.0, f64::max))
        .fold(0.0, f64::max);
    let mut cell = extent + reach;
    if !(cell > 0.0 && cell.is_finite()) {
        return (Vec::new(), 0);
    }
    let limit = CELLS_PER_NODE * x.len() + 64;
    let dims = loop {
        let dims = [0, 1, 2].map(|d| ((hi[d] - lo[d]) / cell) as usize + 1);
        if dims
            .iter()
            .try_fold(1usize, |a, n| a.checked_mul(*n))
            .is_some_and(|c| c <= limit)
        {
            break dims;
        }
        cell *= 2.0;
    };
    let coord = |c: f64, d: usize| (((c - lo[d]) / cell).max(0.0) as usize).min(dims[d] - 1);
    let index = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
    // Counting sort of the nodes into their cells, in node order.
    let n_cells = dims[0] * dims[1] * dims[2];
    let mut start = vec![0u32; n_cells + 1];
    let cell_of: Vec<Option<usize>> = x
        .iter()
        .map(|p| finite(p).then(|| index([0, 1, 2].map(|d| coord(p[d], d)))))
        .collect();
    for c in cell_of.iter().flatten() {
        start[c + 1] += 1;
    }
    for c in 0..n_cells {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut items = vec![0u32; start[n_cells] as usize];
    for (i, c) in cell_of.iter().enumerate() {
        if let Some(c) = c {
            items[fill[*c] as usize] = i as u32;
            fill[*c] += 1;
        }
    }
    let mut pairs = Vec::new();
    let mut refused = 0;
    for (f, (flo, fhi)) in boxes.iter().enumerate() {
        if !flo.iter().chain(fhi).all(|c| c.is_finite()) {
            continue;
        }
        let (a, b) = (
            [0, 1, 2].map(|d| coord(flo[d], d)),
            [0, 1, 2].map(|d| coord(fhi[d], d)),
        );
        for cz in a[2]..=b[2] {
            for cy in a[1]..=b[1] {
                for cx in a[0]..=b[0] {
                    let c = index([cx, cy, cz]);
                    for &i in &items[start[c] as usize..start[c + 1] as usize] {
                        let p = x[i as usize];
                        if (0..3).all(|d| flo[d] <= p[d] && p[d] <= fhi[d]) {
                            if may_touch(i as usize, f) {
                                pairs.push([i, f as u32]);
                            } else {
                                refused += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    pairs.sort_unstable();
    (pairs, refused)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic scatter of points in the unit cube.
    fn points(n: usize) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| [0.754_877_666, 0.569_840_291, 0.362_436_069].map(|a| ((i + 1) as f64 * a).fract()))
            .collect()
    }

    fn brute(
        x: &[[f64; 3]],
        faces: &[[u32; 3]],
        reach: f64,
        may: impl Fn(usize, usize) -> bool,
    ) -> Vec<[u32; 2]> {
        let mut pairs = Vec::new();
        for (i, p) in x.iter().enumerate() {
            for (f, face) in faces.iter().enumerate() {
                let q = face.map(|v| x[v as usize]);
                let inside = (0..3).all(|d| {
                    let lo = q[0][d].min(q[1][d]).min(q[2][d]) - reach;
                    let hi = q[0][d].max(q[1][d]).max(q[2][d]) + reach;
                    lo <= p[d] && p[d] <= hi
                });
                if inside && may(i, f) {
                    pairs.push([i as u32, f as u32]);
                }
            }
        }
        pairs
    }

    #[test]
    fn the_grid_finds_what_the_brute_force_does_works() {
        let x = points(300);
        // Small faces: every third point with its two nearest; and one long.
        let d2 = |a: usize, b: usize| (0..3).map(|k| (x[a][k] - x[b][k]).powi(2)).sum::<f64>();
        let mut faces: Vec<[u32; 3]> = (0..300)
            .step_by(3)
            .map(|i| {
                let mut near: Vec<usize> = (0..300).filter(|j| *j != i).collect();
                near.sort_by(|a, b| d2(i, *a).total_cmp(&d2(i, *b)));
                [i as u32, near[0] as u32, near[1] as u32]
            })
            .collect();
        faces.push([0, 150, 299]);
        assert!(faces.len() > 5);
        let may = |i: usize, f: usize| i % 7 != f % 5;
        for reach in [0.0, 0.01, 0.05] {
            let (pairs, refused) = candidates(&x, &faces, reach, may);
            assert_eq!(pairs, brute(&x, &faces, reach, may), "reach {reach}");
            assert!(refused > 0);
        }
    }

    #[test]
    fn far_flung_and_non_finite_nodes_work() {
        let mut x = points(50);
        x.push([1e9, -1e9, 1e9]);
        x.push([f64::NAN, 0.0, 0.0]);
        let faces = vec![[0, 1, 2], [3, 4, 5], [49, 50, 51]];
        let (pairs, _) = candidates(&x, &faces, 0.1, |_, _| true);
        // The NaN node and the face through it take no part; the far node
        // coarsens the grid but changes nothing else.
        assert_eq!(pairs, brute(&x[..51], &faces[..2], 0.1, |_, _| true));
    }
}
