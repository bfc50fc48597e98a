//! Linear tetrahedral meshes: the [`TetMesh`] container, its validation and
//! quality statistics, and the built-in box mesher ([`box_mesh`],
//! [`paper_case`]).
//!
//! One file per part: `geometry.rs` (vector and simplex geometry),
//! `facets.rs` (the pairing of faces into facets), `validation.rs`,
//! `quality.rs` (the statistics), `spatial_order.rs` (the Morton order),
//! `jittered.rs` (jittered points, Delaunay without slivers, shared by the
//! meshers), `boxmesh.rs` (the box mesher, on [`delaunay`]), `disk.rs`
//! (the Brazilian disk, [`disk_mesh`]) and `cases.rs` (the
//! Table 2 cases).
//!
//! Conventions used by every later stage (insertion, solver, output):
//! - coordinates in mm;
//! - every tetrahedron `[a, b, c, d]` is positively oriented,
//!   `(b-a)·((c-a)×(d-a)) > 0`;
//! - local face `k` of a tetrahedron is the face opposite its local node `k`,
//!   with the nodes [`FACE_NODES`]`[k]`, ordered so that their right-hand
//!   normal points out of the tetrahedron.

mod boxmesh;
mod cases;
pub mod delaunay;
mod disk;
mod facets;
mod geometry;
mod jittered;
mod quality;
mod spatial_order;
mod validation;

pub use boxmesh::{BoxMethod, BoxSpec, box_mesh};
pub use cases::{PAPER_CASES, PaperCase, paper_case};
pub use disk::{DiskSpec, disk_mesh, on_rim};
pub use facets::{BoundaryFace, FaceRef, Facets};
pub use geometry::{bounding_box, cross, dot, tet_volume, triangle_area_normal};
pub use quality::{MeshStats, dihedral_angles, radius_ratio};
pub(crate) use validation::{check_tet_volume, find_coincident};

/// Local node indices of face `k` (the face opposite local node `k`), in the
/// order whose right-hand normal points out of a positively oriented tet.
pub const FACE_NODES: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

/// The six edges of a tetrahedron as pairs of local node indices.
pub const EDGES: [[usize; 2]; 6] = [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]];

/// A linear tetrahedral mesh whose tetrahedra share nodes (a conforming
/// continuum mesh, before cohesive insertion).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TetMesh {
    /// Node coordinates (mm).
    pub nodes: Vec<[f64; 3]>,
    /// Tetrahedra, positively oriented: `(b-a)·((c-a)×(d-a)) > 0`.
    pub tets: Vec<[u32; 4]>,
    /// Physical group of each tetrahedron (0 if none).
    pub tags: Vec<i32>,
}

impl TetMesh {
    /// The four node coordinates of tet `t`.
    pub fn tet_points(&self, t: usize) -> [[f64; 3]; 4] {
        self.tets[t].map(|n| self.nodes[n as usize])
    }

    /// Total volume (mm^3).
    pub fn volume(&self) -> f64 {
        (0..self.tets.len()).map(|t| tet_volume(self.tet_points(t))).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::geometry::{dot, sub};
    use super::*;

    pub(super) fn unit_tet() -> TetMesh {
        TetMesh {
            nodes: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            tets: vec![[0, 1, 2, 3]],
            tags: vec![0],
        }
    }

    #[test]
    fn face_normals_point_outward_works() {
        let m = unit_tet();
        let p = m.tet_points(0);
        for (k, f) in FACE_NODES.iter().enumerate() {
            let (_, n) = triangle_area_normal(p[f[0]], p[f[1]], p[f[2]]);
            // The opposite node is on the inner side.
            assert!(dot(n, sub(p[k], p[f[0]])) < 0.0, "face {k}");
        }
    }

    #[test]
    fn sort_spatially_keeps_volume_works() {
        let spec = BoxSpec {
            lx: 1.0,
            ly: 1.0,
            lz: 1.0,
            h: 0.5,
            seed: 1,
            method: BoxMethod::Structured,
        };
        let mut m = box_mesh(&spec).unwrap();
        let v = m.volume();
        m.tets.reverse();
        m.sort_spatially();
        m.validate().unwrap();
        assert!((m.volume() - v).abs() < 1e-12);
    }
}
