//! The surfaces that can touch, and the rule of who may touch whom.
//!
//! Surfaces: every tet face that no other tet shares (its three nodes are
//! no other tet's face), with its right-hand normal out of its tet
//! ([`crate::mesh::FACE_NODES`]). In a cohesive model these are exactly
//! the faces on the model's free boundary and the two faces of every
//! cohesive element (insertion splits the nodes there); faces inside a
//! region without cohesive elements share their nodes and are left out.
//! A cohesive element's faces are surfaces from the start: while it is
//! intact the rule below keeps its neighbours from touching them, and
//! once it fails they are free faces of the fragments.
//!
//! Who may touch whom, the *neighbourhood rule*: a node never touches a
//! face of a tet one of whose corners is at the node's reference position.
//! Insertion gives the split copies of a mesh node the same reference
//! position, bit for bit, so the rule reads "the node's mesh node is not a
//! corner of the face's tet in the conforming mesh": a node never touches
//! its own tet's faces, nor the faces of any tet around its mesh node
//! (which it is tied to through cohesive elements, intact or not: the two
//! faces of a cohesive element are held apart by the cohesive law's
//! compression penalty already). Any other node of an intact model is
//! outside the face's tet (tets do not overlap while the mesh is not
//! inverted), and a node touches a face only from inside its tet
//! ([`super::narrow`]), so intact neighbours never repel each other. The
//! rule is fixed at construction and depends only on
//! the reference mesh, not on the cohesive states.

use crate::mesh::FACE_NODES;

/// The contact surfaces of a mesh (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Surfaces {
    /// The nodes on some surface face, ascending.
    pub nodes: Vec<u32>,
    /// Each surface face's nodes as indices into [`Surfaces::nodes`],
    /// right-hand normal out of its tet; by (tet, local face).
    pub faces: Vec<[u32; 3]>,
    /// Each face's tet.
    pub tet: Vec<u32>,
    /// Each face's tet's corners (model node ids), in the tet's order.
    pub corners: Vec<[u32; 4]>,
    /// Each face's local index in its tet (the face opposite corner `k`).
    pub side: Vec<u8>,
    /// Each surface node's reference-position class: equal for nodes at
    /// the same reference position (split copies of one mesh node).
    pub class: Vec<u32>,
    /// Each face's tet's corners' classes (the neighbourhood rule).
    pub around: Vec<[u32; 4]>,
}

/// Why the surfaces of a mesh cannot be taken.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SurfaceError {
    /// A tet names a node that the mesh does not have.
    #[error("tet {tet} names node {node}, beyond the {nodes} nodes")]
    Node {
        /// The tet.
        tet: usize,
        /// The node it names.
        node: u32,
        /// How many nodes there are.
        nodes: usize,
    },
}

impl Surfaces {
    /// The surfaces of the mesh `tets` on the nodes at reference
    /// positions `x0` (mm).
    pub fn new(x0: &[[f64; 3]], tets: &[[u32; 4]]) -> Result<Self, SurfaceError> {
        for (t, tet) in tets.iter().enumerate() {
            if let Some(&node) = tet.iter().find(|&&v| v as usize >= x0.len()) {
                return Err(SurfaceError::Node {
                    tet: t,
                    node,
                    nodes: x0.len(),
                });
            }
        }
        // Every face, keyed by its sorted nodes; a key that occurs once is
        // a surface face.
        let mut keyed: Vec<([u32; 3], u32)> = Vec::with_capacity(4 * tets.len());
        for (t, tet) in tets.iter().enumerate() {
            for (k, f) in FACE_NODES.iter().enumerate() {
                let mut key = f.map(|i| tet[i]);
                key.sort_unstable();
                keyed.push((key, (4 * t + k) as u32));
            }
        }
        keyed.sort_unstable();
        let mut faces: Vec<u32> = Vec::new();
        let mut i = 0;
        while i < keyed.len() {
            let j = (i..keyed.len())
                .find(|&j| keyed[j].0 != keyed[i].0)
                .unwrap_or(keyed.len());
            if j == i + 1 {
                faces.push(keyed[i].1);
            }
            i = j;
        }
        faces.sort_unstable();
        // The surface nodes and the local numbering.
        let mut local = vec![u32::MAX; x0.len()];
        for f in &faces {
            let (t, k) = (*f as usize / 4, *f as usize % 4);
            for i in FACE_NODES[k] {
                local[tets[t][i] as usize] = 0;
            }
        }
        let nodes: Vec<u32> = (0..x0.len() as u32).filter(|&v| local[v as usize] == 0).collect();
        for (i, v) in nodes.iter().enumerate() {
            local[*v as usize] = i as u32;
        }
        // Reference-position classes of every node, by the positions' bits.
        let bits = |v: u32| x0[v as usize].map(f64::to_bits);
        let mut order: Vec<u32> = (0..x0.len() as u32).collect();
        order.sort_unstable_by_key(|&v| (bits(v), v));
        let mut class_of = vec![0u32; x0.len()];
        let mut class = 0u32;
        for (i, v) in order.iter().enumerate() {
            if i > 0 && bits(*v) != bits(order[i - 1]) {
                class += 1;
            }
            class_of[*v as usize] = class;
        }
        let tet: Vec<u32> = faces.iter().map(|f| f / 4).collect();
        let corners = tet.iter().map(|t| tets[*t as usize]).collect();
        let side = faces.iter().map(|f| (f % 4) as u8).collect();
        let around = tet
            .iter()
            .map(|t| tets[*t as usize].map(|v| class_of[v as usize]))
            .collect();
        let faces = faces
            .iter()
            .map(|f| {
                let (t, k) = (*f as usize / 4, *f as usize % 4);
                FACE_NODES[k].map(|i| local[tets[t][i] as usize])
            })
            .collect();
        let class = nodes.iter().map(|v| class_of[*v as usize]).collect();
        Ok(Surfaces {
            nodes,
            faces,
            tet,
            corners,
            side,
            class,
            around,
        })
    }

    /// The neighbourhood rule: surface node `node` (local index) may touch
    /// face `face`, i.e. its reference position is no corner of the face's
    /// tet.
    #[inline]
    pub fn may_touch(&self, node: usize, face: usize) -> bool {
        !self.around[face].contains(&self.class[node])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TET: [[f64; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    /// A fifth point beyond the face 0 (1, 2, 3) of TET.
    const APEX: [f64; 3] = [1.0, 1.0, 1.0];

    #[test]
    fn shared_faces_are_not_surfaces_works() {
        // Two tets sharing face (1, 2, 3): 6 surface faces.
        let x0 = vec![TET[0], TET[1], TET[2], TET[3], APEX];
        let tets = vec![[0, 1, 2, 3], [4, 1, 3, 2]];
        let s = Surfaces::new(&x0, &tets).unwrap();
        assert_eq!(s.faces.len(), 6);
        assert_eq!(s.nodes, vec![0, 1, 2, 3, 4]);
        assert!(s.tet.iter().filter(|t| **t == 0).count() == 3);
        // Split (a cohesive element between them): all 8 faces.
        let x0 = vec![TET[0], TET[1], TET[2], TET[3], APEX, TET[1], TET[2], TET[3]];
        let tets = vec![[0, 1, 2, 3], [4, 5, 7, 6]];
        let s = Surfaces::new(&x0, &tets).unwrap();
        assert_eq!(s.faces.len(), 8);
        // The split copies share a class; the neighbourhood rule keeps
        // every node of one tet off the other's faces (they share three
        // mesh nodes), except the apex of each, whose mesh node is not a
        // corner of the other tet.
        assert_eq!(s.class[1], s.class[5]);
        for node in 0..8 {
            for face in 0..8 {
                let own = s.tet[face] as usize == usize::from(node >= 4);
                let apex = node == 0 || node == 4;
                assert_eq!(s.may_touch(node, face), !own && apex, "node {node} face {face}");
            }
        }
    }

    #[test]
    fn a_bad_node_is_refused_works() {
        let err = Surfaces::new(&TET, &[[0, 1, 2, 7]]).unwrap_err();
        assert_eq!(
            err,
            SurfaceError::Node {
                tet: 0,
                node: 7,
                nodes: 4
            }
        );
    }
}
