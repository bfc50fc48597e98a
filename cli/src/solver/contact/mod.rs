//! Fragment-fragment contact (issue 20): the penalty contact of surface
//! nodes with the surface faces of other parts of the model, as a
//! [`Contributor`]; docs/theory.md#fragment-contact.
//!
//! - [`surface`]: which faces can touch (the free boundary and the faces
//!   of the cohesive elements) and the *neighbourhood rule* of who may
//!   touch whom (a node never touches a face of a tet at its own mesh
//!   node, so intact neighbours never repel each other);
//! - [`grid`]: the broad phase, the candidate (node, face) pairs of a
//!   uniform grid, kept until some node has moved more than half the
//!   skin;
//! - [`narrow`]: the node-to-face penalty of one pair (frictionless): a
//!   node inside a tet of another piece, less deep than the cap, is pushed
//!   out through the tet's nearest face if that face is a surface.
//!
//! The contact of a failed cohesive element's own two faces is not here:
//! the cohesive law's compression penalty carries it
//! (`tests/tests/solver_crack_contact.rs`), and the neighbourhood rule
//! leaves those pairs out. What this adds is the contact of surfaces that
//! no cohesive element pairs: fragments that separate and hit each other
//! elsewhere, or slide past their partner faces.
//!
//! The faces of intact cohesive elements inside a fragment are surfaces
//! too (the contact does not read the cohesive states): the penalty
//! vanishes on them as on the fragment's boundary, so it resists a
//! penetration well below the mesh size only (the cap, and a penalty that
//! keeps the penetration there; docs/theory.md#fragment-contact).
//!
//! Energy: each touching pair stores `k g^2 / 2`, reported as
//! [`crate::solver::Energy::other`]; it is continuous where a node enters
//! a tet and where the nearest face changes, not at the cap. The force
//! `k g n` on the node and `-w_i k g n` on the face's nodes is the
//! gradient of that energy with the face's normal held fixed: it conserves
//! momentum and angular momentum exactly, energy up to the work of the
//! normal's rotation (relative order `|g| / h`).
//!
//! Stable step: every surface node's rows of the stiffness gain `2 k`
//! ([`Contributor::stiffness_rows`], [`Contributor::stiffness_apply`]):
//! one touching pair's stiffness `k b b^T (x) n n^T`, `b = (1, -w_a,
//! -w_b, -w_c)`, is below `k |b|^2 <= 2 k` times the identity on its four
//! nodes, so the step holds with every node in one pair.
//!
//! Determinism and cost: one thread, the pairs in (node, face) order, so
//! the forces are bitwise the same on any thread count. A model without
//! a `Contact` pays nothing.
//!
//! Limits: the node numbering is the model's at construction, so a model
//! rebuilt by extrinsic insertion (which renumbers its nodes) needs a new
//! `Contact` (a node count that changed is refused by its
//! `add_forces`); no friction.

pub mod grid;
pub mod narrow;
pub mod surface;

use super::contributor::{Contributor, NodeForceSink};
pub use surface::{SurfaceError, Surfaces};

/// The contact's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Penalty `k` of each node-face pair (N/mm), positive.
    pub penalty: f64,
    /// Skin (mm), positive: the broad phase's margin; its pairs are
    /// rebuilt when some surface node has moved more than half of it.
    pub skin: f64,
    /// Depth cap (mm), positive: a node deeper behind a face touches it
    /// no more (so that it is not pushed through a thin piece's far side,
    /// nor by faces inside the piece). Well below the smallest tet
    /// altitude (docs/theory.md#fragment-contact).
    pub depth: f64,
}

/// Why a contact is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// A parameter is not positive and finite.
    #[error("contact {0} = {1} must be finite and positive")]
    Parameter(&'static str, f64),
    /// The mesh is not one the surfaces can be taken of.
    #[error(transparent)]
    Surface(#[from] SurfaceError),
}

/// Fragment-fragment contact (see the module docs).
#[derive(Debug, Clone)]
pub struct Contact {
    params: ContactParams,
    surfaces: Surfaces,
    /// Reference positions of the model's nodes (mm).
    x0: Vec<[f64; 3]>,
    /// Current positions of the surface nodes (mm), scratch.
    x: Vec<[f64; 3]>,
    /// Current unit normals of the surface faces, scratch
    /// ([`narrow::normal`]; only those of the faces in `used` are taken).
    normals: Vec<[f64; 3]>,
    /// The faces in some candidate pair, ascending.
    used: Vec<u32>,
    /// Displacements of the surface nodes at the last build (mm).
    built_u: Vec<[f64; 3]>,
    /// Candidate pairs `[node, face]` (local indices), by (node, face);
    /// `None` before the first build.
    pairs: Option<Vec<[u32; 2]>>,
    /// Pairs the neighbourhood rule refused at the last build.
    refused: usize,
    /// Broad-phase builds so far.
    builds: usize,
    /// Pairs in contact at the last evaluation.
    active: usize,
    /// The deepest gap at the last evaluation (mm, 0 or negative).
    deepest: f64,
}

impl Contact {
    /// The contact of the surfaces of the mesh `tets` on the nodes at
    /// reference positions `x0` (mm), the model's (see [`surface`]).
    /// Refuses a penalty, skin or depth that is not positive and finite,
    /// and a tet naming a missing node.
    pub fn new(x0: &[[f64; 3]], tets: &[[u32; 4]], params: ContactParams) -> Result<Self, ContactError> {
        for (name, x) in [
            ("penalty", params.penalty),
            ("skin", params.skin),
            ("depth", params.depth),
        ] {
            if !(x.is_finite() && x > 0.0) {
                return Err(ContactError::Parameter(name, x));
            }
        }
        let surfaces = Surfaces::new(x0, tets)?;
        let n = surfaces.nodes.len();
        Ok(Contact {
            params,
            x: surfaces.nodes.iter().map(|v| x0[*v as usize]).collect(),
            normals: vec![[0.0; 3]; surfaces.faces.len()],
            used: Vec::new(),
            surfaces,
            x0: x0.to_vec(),
            built_u: vec![[0.0; 3]; n],
            pairs: None,
            refused: 0,
            builds: 0,
            active: 0,
            deepest: 0.0,
        })
    }

    /// The surfaces and the neighbourhood rule.
    pub fn surfaces(&self) -> &Surfaces {
        &self.surfaces
    }

    /// Candidate pairs of the last build (0 before the first evaluation).
    pub fn candidates(&self) -> usize {
        self.pairs.as_ref().map_or(0, Vec::len)
    }

    /// Pairs the neighbourhood rule refused at the last build.
    pub fn refused(&self) -> usize {
        self.refused
    }

    /// Broad-phase builds so far.
    pub fn builds(&self) -> usize {
        self.builds
    }

    /// Pairs in contact at the last evaluation.
    pub fn active(&self) -> usize {
        self.active
    }

    /// The deepest penetration at the last evaluation (mm, >= 0).
    pub fn deepest(&self) -> f64 {
        -self.deepest
    }

    /// The current positions of the surface nodes at displacements `u`;
    /// whether some node moved more than half the skin since the last
    /// build (or there was none).
    fn positions(&mut self, u: &[[f64; 3]]) -> bool {
        let half = 0.5 * self.params.skin;
        let mut stale = self.pairs.is_none();
        for (i, node) in self.surfaces.nodes.iter().enumerate() {
            let ui = u.get(*node as usize).copied().unwrap_or([0.0; 3]);
            let b = self.built_u[i];
            let d = [ui[0] - b[0], ui[1] - b[1], ui[2] - b[2]];
            stale |= !(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= half * half);
            let x0 = self.x0[*node as usize];
            self.x[i] = [x0[0] + ui[0], x0[1] + ui[1], x0[2] + ui[2]];
        }
        stale
    }

    /// The broad phase at the current positions ([`grid::candidates`],
    /// reach = depth + skin).
    fn build(&mut self, u: &[[f64; 3]]) {
        let reach = self.params.depth + self.params.skin;
        let s = &self.surfaces;
        let (pairs, refused) = grid::candidates(&self.x, &s.faces, reach, |i, f| s.may_touch(i, f));
        for (i, node) in s.nodes.iter().enumerate() {
            self.built_u[i] = u.get(*node as usize).copied().unwrap_or([0.0; 3]);
        }
        let mut used: Vec<u32> = pairs.iter().map(|p| p[1]).collect();
        used.sort_unstable();
        used.dedup();
        self.used = used;
        self.pairs = Some(pairs);
        self.refused = refused;
        self.builds += 1;
    }
}

impl Contributor for Contact {
    /// The node-to-face penalty of every candidate pair in contact
    /// ([`narrow::touch`]), in (node, face) order; the broad phase rebuilt
    /// first if some node moved more than half the skin. The energy is
    /// `sum k g^2 / 2` over the touching pairs.
    ///
    /// Panics if `u` has not the node count the contact was built for (a
    /// model rebuilt by extrinsic insertion renumbers its nodes: the
    /// contact would push the wrong ones).
    fn add_forces(&mut self, u: &[[f64; 3]], force: &mut dyn NodeForceSink, energy: bool) -> f64 {
        assert_eq!(
            u.len(),
            self.x0.len(),
            "contact built for {} nodes, the model has {}: build a new one after a rebuild",
            self.x0.len(),
            u.len()
        );
        if self.positions(u) {
            self.build(u);
        }
        let (k, depth) = (self.params.penalty, self.params.depth);
        let s = &self.surfaces;
        for f in &self.used {
            let face = s.faces[*f as usize];
            self.normals[*f as usize] = narrow::normal(face.map(|v| self.x[v as usize]));
        }
        let mut stored = 0.0;
        let mut active = 0;
        let mut deepest = 0.0f64;
        for &[i, f] in self.pairs.as_deref().unwrap_or(&[]) {
            let (f, face) = (f as usize, s.faces[f as usize]);
            let (p, normal) = (self.x[i as usize], self.normals[f]);
            if narrow::behind(p, self.x[face[0] as usize], normal, depth).is_none() {
                continue;
            }
            let side = s.side[f] as usize;
            let apex = || {
                let v = s.corners[f][side] as usize;
                let (x, d) = (self.x0[v], u.get(v).copied().unwrap_or([0.0; 3]));
                [x[0] + d[0], x[1] + d[1], x[2] + d[2]]
            };
            let at = face.map(|v| self.x[v as usize]);
            let Some(t) = narrow::touch(p, at, normal, side, apex, depth) else {
                continue;
            };
            let (on_node, on_face) = t.forces(k);
            force.add(s.nodes[i as usize] as usize, on_node);
            for (v, fv) in face.iter().zip(on_face) {
                force.add(s.nodes[*v as usize] as usize, fv);
            }
            active += 1;
            deepest = deepest.min(t.gap);
            if energy {
                stored += t.energy(k);
            }
        }
        self.active = active;
        self.deepest = deepest;
        stored
    }

    fn stiffness_apply(&self, z: &[[f64; 3]], out: &mut [[f64; 3]]) {
        let k2 = 2.0 * self.params.penalty;
        for node in &self.surfaces.nodes {
            let n = *node as usize;
            if let (Some(zi), Some(o)) = (z.get(n).copied(), out.get_mut(n)) {
                for d in 0..3 {
                    o[d] += k2 * zi[d];
                }
            }
        }
    }

    fn stiffness_rows(&self, rows: &mut [[f64; 3]]) {
        let k2 = 2.0 * self.params.penalty;
        for node in &self.surfaces.nodes {
            if let Some(r) = rows.get_mut(*node as usize) {
                for x in r.iter_mut() {
                    *x += k2;
                }
            }
        }
    }

    fn boxed(&self) -> Box<dyn Contributor> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Node forces by node.
    struct Sink(Vec<[f64; 3]>);

    impl NodeForceSink for Sink {
        fn add(&mut self, node: usize, f: [f64; 3]) {
            for (x, fd) in self.0[node].iter_mut().zip(f) {
                *x += fd;
            }
        }
    }

    const PARAMS: ContactParams = ContactParams {
        penalty: 1e3,
        skin: 0.05,
        depth: 0.1,
    };

    /// Two separate unit tets, B's apex (node 7) pointing down at A's
    /// face 3 (z = 0 side flipped: A is below z = 0, face up), `gap`
    /// above it.
    fn two_tets(gap: f64) -> (Vec<[f64; 3]>, Vec<[u32; 4]>) {
        // A: below z = 0, its face 0 (nodes 1, 2, 3) in z = 0 normal +z.
        let a = [
            [0.2, 0.2, -1.0],
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ];
        // B: apex (0.25, 0.25, gap) and a base above it.
        let b = [
            [0.25, 0.25, gap],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        let mut x0 = a.to_vec();
        x0.extend(b);
        // Positively oriented: check through the surfaces' normals below.
        (x0, vec![[0, 1, 2, 3], [4, 6, 5, 7]])
    }

    fn orient(x0: &[[f64; 3]], tets: &mut [[u32; 4]]) {
        for t in tets.iter_mut() {
            if crate::mesh::tet_volume(t.map(|v| x0[v as usize])) < 0.0 {
                t.swap(1, 2);
            }
        }
    }

    #[test]
    fn a_node_pushed_into_a_face_is_pushed_back_works() {
        let (x0, mut tets) = two_tets(0.01);
        orient(&x0, &mut tets);
        let mut c = Contact::new(&x0, &tets, PARAMS).unwrap();
        assert_eq!(c.surfaces().faces.len(), 8);
        let mut u = vec![[0.0; 3]; 8];
        let mut sink = Sink(vec![[0.0; 3]; 8]);
        assert_eq!(c.add_forces(&u, &mut sink, true), 0.0);
        assert_eq!(c.active(), 0);
        assert!(c.candidates() > 0);
        // Push B down by 0.02: its apex is 0.01 behind A's top face.
        for ui in &mut u[4..] {
            ui[2] = -0.02;
        }
        let e = c.add_forces(&u, &mut sink, true);
        assert_eq!(c.active(), 1);
        assert!((c.deepest() - 0.01).abs() <= 1e-15);
        assert!((e - 0.5 * PARAMS.penalty * 1e-4).abs() <= 1e-15, "{e}");
        // Internal force on the apex: -k 0.01 along z (it is pushed up).
        let f = sink.0[4];
        assert!(
            (f[2] + PARAMS.penalty * 0.01).abs() <= 1e-12 && f[0] == 0.0 && f[1] == 0.0,
            "{f:?}"
        );
        let total: Vec<f64> = (0..3).map(|d| sink.0.iter().map(|x| x[d]).sum::<f64>()).collect();
        assert!(total.iter().all(|x| x.abs() <= 1e-15), "{total:?}");
        // The move is below half the skin: no second build; beyond it, one.
        assert_eq!(c.builds(), 1);
        for ui in &mut u[4..] {
            ui[2] = -0.03;
        }
        c.add_forces(&u, &mut sink, false);
        assert_eq!((c.builds(), c.active()), (2, 1));
    }

    #[test]
    #[should_panic(expected = "contact built for 8 nodes")]
    fn a_renumbered_model_is_refused_works() {
        let (x0, mut tets) = two_tets(0.01);
        orient(&x0, &mut tets);
        let mut c = Contact::new(&x0, &tets, PARAMS).unwrap();
        let mut sink = Sink(vec![[0.0; 3]; 9]);
        c.add_forces(&[[0.0; 3]; 9], &mut sink, false);
    }

    #[test]
    fn stiffness_rows_and_product_work() {
        let (x0, mut tets) = two_tets(0.01);
        orient(&x0, &mut tets);
        let c = Contact::new(&x0, &tets, PARAMS).unwrap();
        let mut rows = vec![[0.0; 3]; 9];
        c.stiffness_rows(&mut rows);
        assert!(rows[..8].iter().all(|r| *r == [2e3; 3]) && rows[8] == [0.0; 3]);
        let mut out = vec![[0.0; 3]; 8];
        c.stiffness_apply(&[[1.0, 2.0, 3.0]; 8], &mut out);
        assert!(out.iter().all(|o| *o == [2e3, 4e3, 6e3]));
    }

    #[test]
    fn bad_parameters_are_refused_works() {
        let (x0, tets) = two_tets(0.01);
        for (name, bad) in [("penalty", 0.0), ("skin", -1.0), ("depth", f64::NAN)] {
            let mut p = PARAMS;
            match name {
                "penalty" => p.penalty = bad,
                "skin" => p.skin = bad,
                _ => p.depth = bad,
            }
            let err = Contact::new(&x0, &tets, p).unwrap_err();
            assert!(matches!(err, ContactError::Parameter(n, _) if n == name), "{err}");
        }
        assert!(matches!(
            Contact::new(&x0, &[[0, 1, 2, 9]], PARAMS),
            Err(ContactError::Surface(SurfaceError::Node { node: 9, .. }))
        ));
    }
}
