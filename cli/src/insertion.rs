//! Cohesive insertion: the HFDEM topology of the paper's Section 3.
//!
//! Every interior facet selected by a [`Region`] gets a zero-thickness
//! six-node cohesive element (COH3D6-like) tying the two tet faces together,
//! and the nodes on both sides are split so the faces can open. Facets left
//! out keep their nodes shared, so the region outside behaves as a continuum.
//!
//! Node splitting: the corners `(tet, local node)` of the mesh are joined
//! (union-find) across every facet that is *not* inserted; each resulting
//! class of corners becomes one node. Under full insertion every tet owns its
//! four nodes; with no insertion the mesh is unchanged (up to numbering).
//!
//! Ordering, deterministic and streaming: tets keep the order of the input
//! [`TetMesh`] (the box mesher sorts them along a Morton curve); split nodes
//! are numbered in order of first use scanning tets in order, local nodes
//! 0..3; cohesive elements are sorted by (tet A, local face of A), with tet A
//! the lower-numbered of the two tets.

use crate::Error;
use crate::disjoint_sets::DisjointSets;
use crate::mesh::{FACE_NODES, Facets, TetMesh, check_tet_volume, triangle_area_normal};

/// Where to insert cohesive elements. A facet is inside if its centroid is
/// (bounds inclusive).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Region {
    /// Every interior facet (the paper).
    #[default]
    All,
    /// No facet: a pure continuum.
    None,
    /// Facets whose centroid lies in the axis-aligned box `[min, max]` (mm).
    Box {
        /// Lower corner (mm).
        min: [f64; 3],
        /// Upper corner (mm).
        max: [f64; 3],
    },
    /// Facets whose centroid has `lo <= x[axis] <= hi` (axis 0, 1, 2 = x, y, z; mm).
    Slab {
        /// 0, 1 or 2.
        axis: usize,
        /// Lower bound (mm).
        lo: f64,
        /// Upper bound (mm).
        hi: f64,
    },
}

impl Region {
    /// Whether a facet with centroid `p` is inside.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        match *self {
            Region::All => true,
            Region::None => false,
            Region::Box { min, max } => (0..3).all(|a| min[a] <= p[a] && p[a] <= max[a]),
            Region::Slab { axis, lo, hi } => axis < 3 && lo <= p[axis] && p[axis] <= hi,
        }
    }

    fn check(&self) -> Result<(), Error> {
        let bad = |reason: String| {
            Err(Error::InvalidValue {
                field: "region".into(),
                reason,
            })
        };
        match *self {
            Region::All | Region::None => Ok(()),
            Region::Box { min, max } => {
                if min.iter().chain(&max).any(|x| !x.is_finite()) {
                    return bad("box bounds must be finite".into());
                }
                if (0..3).any(|a| min[a] > max[a]) {
                    return bad(format!("box min {min:?} exceeds max {max:?}"));
                }
                Ok(())
            }
            Region::Slab { axis, lo, hi } => {
                if axis > 2 {
                    return bad(format!("slab axis {axis} is not 0, 1 or 2"));
                }
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return bad(format!("slab bounds [{lo}, {hi}] must be finite, lo <= hi"));
                }
                Ok(())
            }
        }
    }
}

/// A zero-thickness six-node cohesive element between tets A and B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CohesiveElement {
    /// Tets A and B (A < B).
    pub tets: [u32; 2],
    /// Local face of each tet: face k is the face opposite tet-local node k.
    pub faces: [u8; 2],
    /// The face nodes on A's side, ordered so that the right-hand normal
    /// points from A into B.
    pub nodes_a: [u32; 3],
    /// The face nodes on B's side; `nodes_b[k]` coincides with `nodes_a[k]`
    /// in the reference configuration (the COH3D6 pairing).
    pub nodes_b: [u32; 3],
    /// Reference facet area (mm^2).
    pub area: f64,
    /// Reference unit normal from A to B.
    pub normal: [f64; 3],
}

/// A mesh after cohesive insertion.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CohesiveMesh {
    /// Node reference positions after splitting (mm).
    pub nodes: Vec<[f64; 3]>,
    /// The original mesh node of each split node.
    pub parent: Vec<u32>,
    /// Tets into `nodes`, in the order and orientation of the input mesh.
    pub tets: Vec<[u32; 4]>,
    /// Physical group of each tet.
    pub tags: Vec<i32>,
    /// The cohesive elements, sorted by (tet A, face of A).
    pub cohesive: Vec<CohesiveElement>,
}

impl CohesiveMesh {
    /// Total tet volume (mm^3).
    pub fn volume(&self) -> f64 {
        self.tets
            .iter()
            .map(|t| crate::mesh::tet_volume(t.map(|v| self.nodes[v as usize])))
            .sum()
    }

    /// The reference areas of the cohesive elements (mm^2), in order.
    pub fn areas(&self) -> Vec<f64> {
        self.cohesive.iter().map(|c| c.area).collect()
    }
}

/// Inserts cohesive elements on the interior facets inside `region` and
/// splits the nodes accordingly (see the module doc). Fails on an invalid
/// region, on tets that are inverted or flat, missing node ids, or
/// non-manifold facets.
pub fn insert(mesh: &TetMesh, region: &Region) -> Result<CohesiveMesh, Error> {
    region.check()?;
    insert_where(mesh, |_, centroid| region.contains(centroid))
}

/// [`insert`] on the interior facets that `pick` selects: it is called
/// once per interior facet, in the order of [`TetMesh::facets`] (which is
/// the order of the cohesive elements, by tet A and face of A), with the
/// facet's index in that order and its centroid. Extrinsic insertion
/// ([`crate::solver::extrinsic`]) rebuilds the split mesh this way each
/// time facets crack.
pub fn insert_where(
    mesh: &TetMesh,
    pick: impl FnMut(usize, [f64; 3]) -> bool,
) -> Result<CohesiveMesh, Error> {
    insert_with(mesh, &mesh.facets()?, pick)
}

/// [`insert_where`] with the mesh's facets ([`TetMesh::facets`]) already
/// paired, for callers that insert into the same mesh many times.
pub fn insert_with(
    mesh: &TetMesh,
    facets: &Facets,
    mut pick: impl FnMut(usize, [f64; 3]) -> bool,
) -> Result<CohesiveMesh, Error> {
    if mesh.tags.len() != mesh.tets.len() {
        return Err(Error::Mesh {
            element: "mesh".into(),
            reason: format!("{} tags for {} tets", mesh.tags.len(), mesh.tets.len()),
        });
    }
    let n_tet = mesh.tets.len();
    if 4 * n_tet as u64 >= u64::from(u32::MAX) {
        return Err(Error::Mesh {
            element: "mesh".into(),
            reason: format!("{n_tet} tets is too many for 32-bit node ids after splitting"),
        });
    }
    for (t, tet) in mesh.tets.iter().enumerate() {
        check_tet_volume(t, *tet, mesh.tet_points(t))?;
    }
    let centroid = |tri: [u32; 3]| {
        let p = tri.map(|v| mesh.nodes[v as usize]);
        [0, 1, 2].map(|a| (p[0][a] + p[1][a] + p[2][a]) / 3.0)
    };
    // Which interior facets get a cohesive element; join corners across the others.
    let mut uf = DisjointSets::new(4 * n_tet);
    let mut inserted = Vec::new();
    for (i, &(a, b)) in facets.interior.iter().enumerate() {
        let fa = mesh.face_nodes(a);
        if pick(i, centroid(fa)) {
            inserted.push((a, b));
            continue;
        }
        let tb = mesh.tets[b.tet as usize];
        for &la in &FACE_NODES[a.face as usize] {
            let v = mesh.tets[a.tet as usize][la];
            if let Some(lb) = tb.iter().position(|&w| w == v) {
                uf.union(4 * a.tet + la as u32, 4 * b.tet + lb as u32);
            }
        }
    }
    // Number the classes in order of first use.
    let mut id = vec![u32::MAX; 4 * n_tet];
    let mut nodes = Vec::new();
    let mut parent = Vec::new();
    let mut tets = Vec::with_capacity(n_tet);
    for (t, tet) in mesh.tets.iter().enumerate() {
        let mut out = [0u32; 4];
        for l in 0..4 {
            let root = uf.find(4 * t as u32 + l as u32) as usize;
            if id[root] == u32::MAX {
                id[root] = nodes.len() as u32;
                nodes.push(mesh.nodes[tet[l] as usize]);
                parent.push(tet[l]);
            }
            out[l] = id[root];
        }
        tets.push(out);
    }
    let mut cohesive = Vec::with_capacity(inserted.len());
    for (a, b) in inserted {
        let ta = tets[a.tet as usize];
        let tb = tets[b.tet as usize];
        let nodes_a = FACE_NODES[a.face as usize].map(|l| ta[l]);
        let mut nodes_b = [0u32; 3];
        for k in 0..3 {
            let p = parent[nodes_a[k] as usize];
            let lb = mesh.tets[b.tet as usize]
                .iter()
                .position(|&w| w == p)
                .ok_or_else(|| Error::Mesh {
                    element: format!("tets {} and {}", a.tet, b.tet),
                    reason: "shared facet nodes not found in both tets".into(),
                })?;
            nodes_b[k] = tb[lb];
        }
        let [pa, pb, pc] = nodes_a.map(|v| nodes[v as usize]);
        let (area, normal) = triangle_area_normal(pa, pb, pc);
        cohesive.push(CohesiveElement {
            tets: [a.tet, b.tet],
            faces: [a.face, b.face],
            nodes_a,
            nodes_b,
            area,
            normal,
        });
    }
    Ok(CohesiveMesh {
        nodes,
        parent,
        tets,
        tags: mesh.tags.clone(),
        cohesive,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two tets sharing the face (1, 2, 3).
    fn two_tets() -> TetMesh {
        TetMesh {
            nodes: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
                [1.0, 1.0, 1.0],
            ],
            tets: vec![[0, 1, 2, 3], [4, 3, 2, 1]],
            tags: vec![1, 2],
        }
    }

    #[test]
    fn insert_two_tets_works() {
        let m = two_tets();
        m.validate().unwrap();
        let c = insert(&m, &Region::All).unwrap();
        assert_eq!(c.nodes.len(), 8);
        assert_eq!(c.cohesive.len(), 1);
        let e = c.cohesive[0];
        assert_eq!(e.tets, [0, 1]);
        assert_eq!(e.faces, [0, 0]);
        for k in 0..3 {
            assert_eq!(c.nodes[e.nodes_a[k] as usize], c.nodes[e.nodes_b[k] as usize]);
            assert_ne!(e.nodes_a[k], e.nodes_b[k]);
        }
        // Normal from A (near the origin) towards B (near (1,1,1)).
        let s = 1.0 / 3f64.sqrt();
        for a in 0..3 {
            assert!((e.normal[a] - s).abs() < 1e-12);
        }
        assert!((e.area - 3f64.sqrt() / 2.0).abs() < 1e-12);
    }

    #[test]
    fn insert_none_keeps_nodes_works() {
        let c = insert(&two_tets(), &Region::None).unwrap();
        assert_eq!(c.nodes.len(), 5);
        assert!(c.cohesive.is_empty());
    }

    #[test]
    fn insert_bad_region_fails() {
        let r = Region::Slab {
            axis: 3,
            lo: 0.0,
            hi: 1.0,
        };
        assert!(insert(&two_tets(), &r).is_err());
        let mut m = two_tets();
        m.tets[1] = [3, 4, 2, 1];
        assert!(insert(&m, &Region::All).is_err());
    }
}
