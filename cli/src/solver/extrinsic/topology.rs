//! Which insertions split a node (docs/theory.md#extrinsic-insertion):
//! the tets around a mesh vertex, joined across the intact facets that
//! contain it, and the number of groups they fall into.
//!
//! A vertex has as many nodes as its star has groups, the same classes as
//! the corner union of [`crate::insertion::insert_where`] (corners of one
//! vertex are joined only across facets that contain it). Cracking a
//! facet that splits none of its vertices changes no node, and its
//! element would have a zero jump in every step: the model is rebuilt
//! only when some vertex gains a group, and such facets join it then,
//! with the fresh state they would still have.

use crate::disjoint_sets::DisjointSets;
use crate::mesh::{FACE_NODES, TetMesh};

/// The stars of the vertices and the facets between their tets.
#[derive(Debug, Clone, Default)]
pub struct Stars {
    /// `tets[start[v]..start[v + 1]]`: the tets around vertex `v`.
    start: Vec<u32>,
    tets: Vec<u32>,
    /// Per tet and local face: the tet across it (`u32::MAX`: boundary).
    across: Vec<[u32; 4]>,
    /// Per tet and local face: the candidate facet (`u32::MAX`: none, so
    /// it never cracks).
    candidate: Vec<[u32; 4]>,
    /// Groups of each vertex's star so far.
    groups: Vec<u32>,
}

impl Stars {
    /// The stars of `mesh`, given its interior facets `(tet, face)` pairs
    /// and the candidate of each interior facet (`u32::MAX`: none).
    pub fn new(mesh: &TetMesh, interior: &[([u32; 2], [u8; 2])], candidate_of: &[u32]) -> Self {
        let n = mesh.nodes.len();
        let mut count = vec![0u32; n + 1];
        for tet in &mesh.tets {
            for v in tet {
                count[*v as usize + 1] += 1;
            }
        }
        for v in 0..n {
            count[v + 1] += count[v];
        }
        let start = count.clone();
        let mut tets = vec![0u32; mesh.tets.len() * 4];
        let mut fill = count;
        for (t, tet) in mesh.tets.iter().enumerate() {
            for v in tet {
                tets[fill[*v as usize] as usize] = t as u32;
                fill[*v as usize] += 1;
            }
        }
        let mut across = vec![[u32::MAX; 4]; mesh.tets.len()];
        let mut candidate = vec![[u32::MAX; 4]; mesh.tets.len()];
        for (([a, b], [fa, fb]), c) in interior.iter().zip(candidate_of) {
            across[*a as usize][*fa as usize] = *b;
            across[*b as usize][*fb as usize] = *a;
            candidate[*a as usize][*fa as usize] = *c;
            candidate[*b as usize][*fb as usize] = *c;
        }
        Stars {
            start,
            tets,
            across,
            candidate,
            groups: vec![1; n],
        }
    }

    /// The groups of vertex `v`'s star with the candidates `inserted`
    /// cracked.
    fn count(&self, mesh: &TetMesh, v: u32, inserted: &[bool]) -> u32 {
        let star = &self.tets[self.start[v as usize] as usize..self.start[v as usize + 1] as usize];
        let mut sets = DisjointSets::new(star.len());
        for (i, t) in star.iter().enumerate() {
            let tet = mesh.tets[*t as usize];
            for face in 0..4 {
                // Faces of t that contain v: those opposite its other corners.
                if tet[face] == v || !FACE_NODES[face].iter().any(|l| tet[*l] == v) {
                    continue;
                }
                let other = self.across[*t as usize][face];
                let c = self.candidate[*t as usize][face];
                let intact = c == u32::MAX || !inserted[c as usize];
                if other != u32::MAX
                    && intact
                    && let Some(j) = star.iter().position(|s| *s == other)
                {
                    sets.union(i as u32, j as u32);
                }
            }
        }
        let mut roots: Vec<u32> = (0..star.len() as u32).map(|i| sets.find(i)).collect();
        roots.sort_unstable();
        roots.dedup();
        roots.len() as u32
    }

    /// After the candidates `new` (facets `faces` of tets) joined
    /// `inserted`: true if a vertex of theirs gained a group (a node
    /// splits), with the groups updated.
    pub fn splits(&mut self, mesh: &TetMesh, faces: &[(u32, u8)], inserted: &[bool]) -> bool {
        let mut split = false;
        let mut seen: Vec<u32> = faces
            .iter()
            .flat_map(|(t, f)| FACE_NODES[*f as usize].map(|l| mesh.tets[*t as usize][l]))
            .collect();
        seen.sort_unstable();
        seen.dedup();
        for v in seen {
            let g = self.count(mesh, v, inserted);
            if g > self.groups[v as usize] {
                split = true;
            }
            self.groups[v as usize] = g;
        }
        split
    }
}
