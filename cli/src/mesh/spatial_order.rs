//! Spatial ordering of a mesh: tets along a Morton (Z-order) curve of their
//! centroids, nodes in order of first use.

use super::TetMesh;

impl TetMesh {
    /// Reorders tets along a Morton (Z-order) curve of their centroids and
    /// renumbers nodes in order of first use by the reordered tets, so that a
    /// loop over tets streams through memory. Tags follow their tets;
    /// orientation is kept. Deterministic: ties are broken by the old index.
    pub fn sort_spatially(&mut self) {
        if self.tets.is_empty() {
            return;
        }
        let cents: Vec<[f64; 3]> = (0..self.tets.len())
            .map(|t| {
                let p = self.tet_points(t);
                [0, 1, 2].map(|a| 0.25 * (p[0][a] + p[1][a] + p[2][a] + p[3][a]))
            })
            .collect();
        let codes = morton_codes(&cents);
        let mut order: Vec<usize> = (0..self.tets.len()).collect();
        order.sort_unstable_by_key(|&t| (codes[t], t));
        let mut new_id = vec![u32::MAX; self.nodes.len()];
        let mut nodes = Vec::with_capacity(self.nodes.len());
        let mut tets = Vec::with_capacity(self.tets.len());
        let mut tags = Vec::with_capacity(self.tets.len());
        for &t in &order {
            let tet = self.tets[t].map(|v| {
                let v = v as usize;
                if new_id[v] == u32::MAX {
                    new_id[v] = nodes.len() as u32;
                    nodes.push(self.nodes[v]);
                }
                new_id[v]
            });
            tets.push(tet);
            tags.push(self.tags.get(t).copied().unwrap_or(0));
        }
        // Nodes used by no tet keep their relative order at the end.
        for (v, id) in new_id.iter().enumerate() {
            if *id == u32::MAX {
                nodes.push(self.nodes[v]);
            }
        }
        self.nodes = nodes;
        self.tets = tets;
        self.tags = tags;
    }
}

/// 63-bit Morton codes of points, quantised to 2^21 cells per axis of their
/// bounding box.
pub(crate) fn morton_codes(pts: &[[f64; 3]]) -> Vec<u64> {
    let (lo, hi) = super::bounding_box(pts);
    let span = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
    let scale = if span > 0.0 {
        ((1u64 << 21) - 1) as f64 / span
    } else {
        0.0
    };
    fn spread(mut x: u64) -> u64 {
        x &= 0x1f_ffff;
        x = (x | x << 32) & 0x1f00000000ffff;
        x = (x | x << 16) & 0x1f0000ff0000ff;
        x = (x | x << 8) & 0x100f00f00f00f00f;
        x = (x | x << 4) & 0x10c30c30c30c30c3;
        x = (x | x << 2) & 0x1249249249249249;
        x
    }
    pts.iter()
        .map(|p| {
            let q = [0, 1, 2].map(|a| ((p[a] - lo[a]) * scale).clamp(0.0, 2_097_151.0) as u64);
            spread(q[0]) | spread(q[1]) << 1 | spread(q[2]) << 2
        })
        .collect()
}
