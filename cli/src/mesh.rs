//! Linear tetrahedral meshes: the [`TetMesh`] container, its validation and
//! quality statistics, and the built-in box mesher ([`box_mesh`],
//! [`paper_case`]).
//!
//! Conventions used by every later stage (insertion, solver, output):
//! - coordinates in mm;
//! - every tetrahedron `[a, b, c, d]` is positively oriented,
//!   `(b-a)·((c-a)×(d-a)) > 0`;
//! - local face `k` of a tetrahedron is the face opposite its local node `k`,
//!   with the nodes [`FACE_NODES`]`[k]`, ordered so that their right-hand
//!   normal points out of the tetrahedron.

mod boxmesh;
pub mod delaunay;

use std::collections::HashMap;

use serde::Serialize;

pub use boxmesh::{BoxMethod, BoxSpec, PAPER_CASES, PaperCase, box_mesh, paper_case};

use crate::Error;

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

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Signed volume of the tetrahedron `abcd`: `(b-a)·((c-a)×(d-a)) / 6` (mm^3).
pub fn tet_volume(p: [[f64; 3]; 4]) -> f64 {
    dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0]))) / 6.0
}

/// Area (mm^2) and unit right-hand normal of the triangle `abc`.
pub fn triangle_area_normal(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> (f64, [f64; 3]) {
    let n = cross(sub(b, a), sub(c, a));
    let l = norm(n);
    if l > 0.0 {
        (0.5 * l, [n[0] / l, n[1] / l, n[2] / l])
    } else {
        (0.0, [0.0; 3])
    }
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
    /// The four node coordinates of tet `t`.
    pub fn tet_points(&self, t: usize) -> [[f64; 3]; 4] {
        self.tets[t].map(|n| self.nodes[n as usize])
    }

    /// Total volume (mm^3).
    pub fn volume(&self) -> f64 {
        (0..self.tets.len()).map(|t| tet_volume(self.tet_points(t))).sum()
    }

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
    fn pair_faces(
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

    /// Checks that the mesh can be used: tags match tets, coordinates are
    /// finite, node ids exist, every tet has positive volume (not inverted,
    /// not flat), no facet is shared by more than two tets and the two tets
    /// of a facet lie on opposite sides, every node is used by some tet (no
    /// dangling node) and no two nodes coincide. Errors name the element.
    pub fn validate(&self) -> Result<(), Error> {
        if self.tags.len() != self.tets.len() {
            return Err(Error::Mesh {
                element: "mesh".into(),
                reason: format!("{} tags for {} tets", self.tags.len(), self.tets.len()),
            });
        }
        if self.tets.is_empty() {
            return Err(Error::Mesh {
                element: "mesh".into(),
                reason: "no tetrahedra".into(),
            });
        }
        if let Some(i) = self.nodes.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(Error::Mesh {
                element: format!("node {i}"),
                reason: "coordinate is not finite".into(),
            });
        }
        let n = self.nodes.len();
        let mut used = vec![false; n];
        for (t, tet) in self.tets.iter().enumerate() {
            if let Some(&bad) = tet.iter().find(|&&v| v as usize >= n) {
                return Err(Error::Mesh {
                    element: format!("tet {t}"),
                    reason: format!("node {bad} does not exist (mesh has {n} nodes)"),
                });
            }
            for &v in tet {
                used[v as usize] = true;
            }
            check_tet_volume(t, *tet, self.tet_points(t))?;
        }
        if let Some(i) = used.iter().position(|u| !u) {
            return Err(Error::Mesh {
                element: format!("node {i}"),
                reason: "dangling: used by no tetrahedron".into(),
            });
        }
        if let Some((i, j)) = find_coincident(&self.nodes) {
            return Err(Error::Mesh {
                element: format!("nodes {i} and {j}"),
                reason: format!("duplicate nodes at {:?}", self.nodes[i]),
            });
        }
        self.facets()?;
        Ok(())
    }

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

/// Fails if tet `t` is flat or inverted. "Flat" means
/// `|6V| <= 1e-12 l_max^3` (relative to its longest edge).
pub(crate) fn check_tet_volume(t: usize, tet: [u32; 4], p: [[f64; 3]; 4]) -> Result<(), Error> {
    let v6 = 6.0 * tet_volume(p);
    let lmax = EDGES
        .iter()
        .map(|&[a, b]| norm(sub(p[a], p[b])))
        .fold(0.0, f64::max);
    if !(v6.abs() > 1e-12 * lmax.powi(3)) {
        return Err(Error::Mesh {
            element: format!("tet {t} (nodes {tet:?})"),
            reason: format!("zero volume ({:e} mm^3)", v6 / 6.0),
        });
    }
    if v6 < 0.0 {
        return Err(Error::Mesh {
            element: format!("tet {t} (nodes {tet:?})"),
            reason: format!("inverted (volume {:e} mm^3)", v6 / 6.0),
        });
    }
    Ok(())
}

/// 63-bit Morton codes of points, quantised to 2^21 cells per axis of their
/// bounding box.
pub(crate) fn morton_codes(pts: &[[f64; 3]]) -> Vec<u64> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in pts {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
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

/// Finds two nodes closer than `1e-10` times the bounding-box diagonal.
pub(crate) fn find_coincident(nodes: &[[f64; 3]]) -> Option<(usize, usize)> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in nodes {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let diag = norm(sub(hi, lo));
    let tol = if diag > 0.0 { 1e-10 * diag } else { 0.0 };
    if tol == 0.0 {
        return if nodes.len() > 1 { Some((0, 1)) } else { None };
    }
    let cell = |p: [f64; 3]| [0, 1, 2].map(|a| ((p[a] - lo[a]) / tol).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::with_capacity(nodes.len());
    for (i, &p) in nodes.iter().enumerate() {
        let c = cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        for &j in list {
                            if norm(sub(nodes[j], p)) <= tol {
                                return Some((j, i));
                            }
                        }
                    }
                }
            }
        }
        grid.entry(c).or_default().push(i);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_tet() -> TetMesh {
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

    #[test]
    fn validate_inverted_fails() {
        let mut m = unit_tet();
        m.tets[0] = [1, 0, 2, 3];
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("tet 0") && e.contains("inverted"), "{e}");
    }

    #[test]
    fn validate_dangling_and_duplicate_fails() {
        let mut m = unit_tet();
        m.nodes.push([5.0, 5.0, 5.0]);
        assert!(m.validate().unwrap_err().to_string().contains("dangling"));
        let mut m = unit_tet();
        m.nodes.push([1.0, 0.0, 0.0]);
        m.tets.push([4, 0, 3, 2]);
        m.tags.push(0);
        // Node 4 duplicates node 1; the tet (4,0,3,2) is inverted too, but the
        // volume check comes first.
        assert!(m.validate().is_err());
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
