//! Facets: the pairing of tet faces into interior facets (shared by two
//! tets) and boundary faces, with the checks that come with it (no facet
//! shared by more than two tets, no two tets on the same side of a facet).

use super::{FACE_NODES, TetMesh};
use crate::Error;

/// One face of one tetrahedron.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FaceRef {
    /// The tetrahedron.
    pub tet: u32,
    /// Its local face index (the face opposite local node `face`).
    pub face: u8,
}

/// A boundary face: a tetrahedron face that no other tetrahedron shares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoundaryFace {
    /// The tetrahedron and local face.
    pub at: FaceRef,
    /// Node ids ordered so that the right-hand normal points outwards.
    pub nodes: [u32; 3],
}

/// The facets of a mesh: interior facets (shared by two tets, first the lower
/// tet index) and boundary faces, both in order of the lower tet index, then
/// local face index.
#[derive(Debug, Clone, Default)]
pub struct Facets {
    /// Interior facets `(a, b)` with `a.tet < b.tet`.
    pub interior: Vec<(FaceRef, FaceRef)>,
    /// Boundary faces.
    pub boundary: Vec<FaceRef>,
}

impl TetMesh {
    /// Pairs the tet faces: interior facets (shared by two tets) and
    /// boundary faces. Fails if a node id does not exist, if a facet is
    /// shared by more than two tets, or if the two tets of a facet lie on the
    /// same side of it (overlap).
    pub fn facets(&self) -> Result<Facets, Error> {
        self.pair_faces(true, &|t| format!("tet {t}"), &|v| v.to_string())
            .map_err(|(_, e)| e)
    }

    /// [`TetMesh::facets`] with errors naming tets and nodes through the
    /// given functions (e.g. by file tags); the error comes with the index of
    /// the first tet concerned.
    pub(crate) fn facets_named(
        &self,
        tet_name: &dyn Fn(u32) -> String,
        node_name: &dyn Fn(u32) -> String,
    ) -> Result<Facets, (u32, Error)> {
        self.pair_faces(true, tet_name, node_name)
    }

    /// Face pairing; `strict = false` skips tets with bad node ids and
    /// counts every group of coincident faces as one interior facet.
    pub(super) fn pair_faces(
        &self,
        strict: bool,
        tet_name: &dyn Fn(u32) -> String,
        node_name: &dyn Fn(u32) -> String,
    ) -> Result<Facets, (u32, Error)> {
        let names = |key: [u32; 3]| key.map(node_name).join(" ");
        let n = self.nodes.len();
        let mut keys: Vec<([u32; 3], u32, u8)> = Vec::with_capacity(self.tets.len() * 4);
        for (t, tet) in self.tets.iter().enumerate() {
            if let Some(&bad) = tet.iter().find(|&&v| v as usize >= n) {
                if !strict {
                    continue;
                }
                return Err((
                    t as u32,
                    Error::Mesh {
                        element: tet_name(t as u32),
                        reason: format!("node {bad} does not exist (mesh has {n} nodes)"),
                    },
                ));
            }
            for (k, f) in FACE_NODES.iter().enumerate() {
                let mut key = [tet[f[0]], tet[f[1]], tet[f[2]]];
                key.sort_unstable();
                keys.push((key, t as u32, k as u8));
            }
        }
        keys.sort_unstable();
        let mut out = Facets::default();
        let mut i = 0;
        while i < keys.len() {
            let mut j = i + 1;
            while j < keys.len() && keys[j].0 == keys[i].0 {
                j += 1;
            }
            let at = |m: usize| FaceRef {
                tet: keys[m].1,
                face: keys[m].2,
            };
            if j - i == 1 {
                out.boundary.push(at(i));
            } else if j - i == 2 || !strict {
                let (a, b) = (at(i), at(i + 1));
                // Opposite orientation: the face of A read in B is reversed.
                let fa = self.face_nodes(a);
                let fb = self.face_nodes(b);
                let same = (0..3).any(|r| fa == [fb[r], fb[(r + 1) % 3], fb[(r + 2) % 3]]);
                if same && strict {
                    return Err((
                        a.tet,
                        Error::Mesh {
                            element: format!("{} and {}", tet_name(a.tet), tet_name(b.tet)),
                            reason: format!(
                                "they lie on the same side of their shared facet (nodes {}): overlapping tets",
                                names(keys[i].0)
                            ),
                        },
                    ));
                }
                out.interior.push((a, b));
            } else {
                let tets: Vec<String> = (i..j).map(|m| tet_name(keys[m].1)).collect();
                return Err((
                    keys[i].1,
                    Error::Mesh {
                        element: format!("facet with nodes {}", names(keys[i].0)),
                        reason: format!(
                            "shared by {} tets ({}): non-manifold, at most 2 allowed",
                            j - i,
                            tets.join(", ")
                        ),
                    },
                ));
            }
            i = j;
        }
        out.interior.sort_unstable_by_key(|(a, _)| (a.tet, a.face));
        out.boundary.sort_unstable_by_key(|a| (a.tet, a.face));
        Ok(out)
    }

    /// Node ids of a tet face, ordered outward.
    pub fn face_nodes(&self, f: FaceRef) -> [u32; 3] {
        let tet = self.tets[f.tet as usize];
        FACE_NODES[f.face as usize].map(|l| tet[l])
    }

    /// The boundary faces, outward oriented, in order of tet then local face.
    pub fn boundary_faces(&self) -> Result<Vec<BoundaryFace>, Error> {
        Ok(self
            .facets()?
            .boundary
            .into_iter()
            .map(|at| BoundaryFace {
                at,
                nodes: self.face_nodes(at),
            })
            .collect())
    }
}
