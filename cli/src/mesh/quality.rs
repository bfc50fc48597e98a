//! Mesh quality and size statistics ([`MeshStats`], what Table 2 reports):
//! edge lengths, facet areas, dihedral angles and radius ratios.

use serde::Serialize;

use super::facets::FaceRef;
use super::geometry::{cross, dot, norm, sub, tet_volume, triangle_area_normal};
use super::{EDGES, FACE_NODES, TetMesh};

/// Quality and size statistics of a mesh (what Table 2 reports, and more).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshStats {
    /// Number of nodes.
    pub nodes: usize,
    /// Number of tetrahedra.
    pub tets: usize,
    /// Number of distinct triangular facets (interior + boundary).
    pub facets: usize,
    /// Facets shared by two tets (one cohesive element each under full insertion).
    pub interior_facets: usize,
    /// Facets on the boundary.
    pub boundary_facets: usize,
    /// Total volume (mm^3).
    pub volume: f64,
    /// Mean edge length over distinct edges, the "average mesh size" (mm).
    pub mean_edge: f64,
    /// Shortest edge (mm); it sets the Eq. (9) time step.
    pub min_edge: f64,
    /// Longest edge (mm).
    pub max_edge: f64,
    /// Mean area of the interior facets, i.e. of the cohesive elements (mm^2);
    /// Table 2's "average facet area".
    pub mean_facet_area: f64,
    /// Mean area over all distinct facets, interior and boundary (mm^2).
    pub mean_facet_area_all: f64,
    /// Smallest interior facet area (mm^2).
    pub min_facet_area: f64,
    /// Largest interior facet area (mm^2).
    pub max_facet_area: f64,
    /// Smallest dihedral angle of any tet (degrees; 70.53 for a regular tet).
    pub min_dihedral_deg: f64,
    /// Largest dihedral angle of any tet (degrees).
    pub max_dihedral_deg: f64,
    /// Smallest radius ratio `3 r_in / r_circ` (1 for a regular tet).
    pub min_radius_ratio: f64,
    /// Mean radius ratio.
    pub mean_radius_ratio: f64,
    /// Counts of tets with radius ratio in `[i/10, (i+1)/10)`, i = 0..9.
    pub radius_ratio_histogram: [usize; 10],
}

/// Dihedral angles (radians) of a tetrahedron at its six edges, in the
/// order of [`EDGES`].
pub fn dihedral_angles(p: [[f64; 3]; 4]) -> [f64; 6] {
    // Outward face normals; the dihedral angle at the edge shared by faces
    // i and j is pi - angle(n_i, n_j). Edge (a, b) is shared by the faces
    // opposite the two other nodes.
    let n = [0, 1, 2, 3].map(|k| {
        let f = FACE_NODES[k];
        let v = cross(sub(p[f[1]], p[f[0]]), sub(p[f[2]], p[f[0]]));
        let l = norm(v);
        if l > 0.0 {
            [v[0] / l, v[1] / l, v[2] / l]
        } else {
            [0.0; 3]
        }
    });
    EDGES.map(|[a, b]| {
        let others: Vec<usize> = (0..4).filter(|&k| k != a && k != b).collect();
        let c = dot(n[others[0]], n[others[1]]).clamp(-1.0, 1.0);
        std::f64::consts::PI - c.acos()
    })
}

/// Radius ratio `3 r_in / r_circ` of a tetrahedron: 1 for the regular one,
/// 0 for a flat one.
pub fn radius_ratio(p: [[f64; 3]; 4]) -> f64 {
    let v = tet_volume(p).abs();
    let area: f64 = FACE_NODES
        .iter()
        .map(|f| triangle_area_normal(p[f[0]], p[f[1]], p[f[2]]).0)
        .sum();
    if !(v > 0.0) || !(area > 0.0) {
        return 0.0;
    }
    let r_in = 3.0 * v / area;
    // Circumradius: |a|^2 (b×c) + |b|^2 (c×a) + |c|^2 (a×b) over 12 V, with
    // a, b, c the edges from node 0.
    let a = sub(p[1], p[0]);
    let b = sub(p[2], p[0]);
    let c = sub(p[3], p[0]);
    let bc = cross(b, c);
    let ca = cross(c, a);
    let ab = cross(a, b);
    let (la, lb, lc) = (dot(a, a), dot(b, b), dot(c, c));
    let num = [0, 1, 2].map(|i| la * bc[i] + lb * ca[i] + lc * ab[i]);
    let r_circ = norm(num) / (12.0 * v);
    (3.0 * r_in / r_circ).min(1.0)
}

impl TetMesh {
    /// Quality and size statistics. Meant for a mesh that passed
    /// [`TetMesh::validate`]; on an invalid one it does not panic: tets with
    /// missing nodes are skipped and non-manifold facets counted once.
    pub fn stats(&self) -> MeshStats {
        let n = self.nodes.len();
        let ok = |tet: &[u32; 4]| tet.iter().all(|&v| (v as usize) < n);
        let facets = self
            .pair_faces(false, &|t| t.to_string(), &|v| v.to_string())
            .unwrap_or_default();
        let mut edges: Vec<(u32, u32)> = Vec::with_capacity(self.tets.len() * 6);
        for tet in self.tets.iter().filter(|t| ok(t)) {
            for [a, b] in EDGES {
                let (x, y) = (tet[a], tet[b]);
                edges.push((x.min(y), x.max(y)));
            }
        }
        edges.sort_unstable();
        edges.dedup();
        let lens = edges
            .iter()
            .map(|&(a, b)| norm(sub(self.nodes[a as usize], self.nodes[b as usize])));
        let (mut sum_e, mut min_e, mut max_e) = (0.0, f64::INFINITY, 0.0f64);
        for l in lens {
            sum_e += l;
            min_e = min_e.min(l);
            max_e = max_e.max(l);
        }
        let area = |f: FaceRef| {
            let [a, b, c] = self.face_nodes(f).map(|v| self.nodes[v as usize]);
            triangle_area_normal(a, b, c).0
        };
        let (mut sum_a, mut min_a, mut max_a) = (0.0, f64::INFINITY, 0.0f64);
        for &(a, _) in &facets.interior {
            let s = area(a);
            sum_a += s;
            min_a = min_a.min(s);
            max_a = max_a.max(s);
        }
        let sum_b: f64 = facets.boundary.iter().map(|&f| area(f)).sum();
        let (mut min_d, mut max_d) = (f64::INFINITY, 0.0f64);
        let (mut min_r, mut sum_r) = (f64::INFINITY, 0.0);
        let mut hist = [0usize; 10];
        let mut volume = 0.0;
        for t in (0..self.tets.len()).filter(|&t| ok(&self.tets[t])) {
            let p = self.tet_points(t);
            volume += tet_volume(p);
            for d in dihedral_angles(p) {
                min_d = min_d.min(d);
                max_d = max_d.max(d);
            }
            let r = radius_ratio(p);
            min_r = min_r.min(r);
            sum_r += r;
            hist[((r * 10.0) as usize).min(9)] += 1;
        }
        let ni = facets.interior.len();
        let nb = facets.boundary.len();
        let nt = self.tets.len().max(1) as f64;
        MeshStats {
            nodes: self.nodes.len(),
            tets: self.tets.len(),
            facets: ni + nb,
            interior_facets: ni,
            boundary_facets: nb,
            volume,
            mean_edge: sum_e / edges.len().max(1) as f64,
            min_edge: min_e,
            max_edge: max_e,
            mean_facet_area: if ni > 0 { sum_a / ni as f64 } else { 0.0 },
            mean_facet_area_all: (sum_a + sum_b) / (ni + nb).max(1) as f64,
            min_facet_area: if ni > 0 { min_a } else { 0.0 },
            max_facet_area: max_a,
            min_dihedral_deg: min_d.to_degrees(),
            max_dihedral_deg: max_d.to_degrees(),
            min_radius_ratio: min_r,
            mean_radius_ratio: sum_r / nt,
            radius_ratio_histogram: hist,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests::unit_tet;

    #[test]
    fn regular_tet_quality_works() {
        let s = 1.0 / 2f64.sqrt();
        let p = [[1.0, 0.0, -s], [-1.0, 0.0, -s], [0.0, 1.0, s], [0.0, -1.0, s]];
        assert!((radius_ratio(p) - 1.0).abs() < 1e-12);
        for d in dihedral_angles(p) {
            assert!((d.to_degrees() - 70.528_779_4).abs() < 1e-6, "{}", d.to_degrees());
        }
        // Right-corner tet: three 90 degree dihedrals at the corner edges.
        let d = dihedral_angles(unit_tet().tet_points(0));
        assert!((d[0].to_degrees() - 90.0).abs() < 1e-9);
    }
}
