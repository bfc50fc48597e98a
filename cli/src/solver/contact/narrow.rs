//! The narrow phase: the penalty contact of one node with one triangular
//! face of a tet (node-to-face, frictionless).
//!
//! Face `k` of a tet (the face opposite its local node `k`, nodes
//! [`FACE_NODES`]`[k] = a b c`) has the right-hand unit normal `n = (b - a)
//! x (c - a) / |...|`, pointing out of the tet. A node at `p` has the
//! signed gap `g = n . (p - a)`. It touches the face when
//! - it is inside the tet: behind all four face planes (`g_j < 0`);
//! - this face is the nearest of the four (`g_k >= g_j`, the lowest `k`
//!   on a tie), so each node inside a tet touches one face of it, and the
//!   node is pushed out the nearest way;
//! - it is less deep than the cap (`g > -depth`).
//!
//! The nearest face's plane of a point inside a convex cell is met inside
//! the face (the way to any other point of that plane crosses another
//! face first), so the barycentric weights `w = (w_a, w_b, w_c)` of the
//! node's projection on the face are those of a point of the face (`w_i
//! >= 0` up to rounding, `w_a + w_b + w_c = 1` exactly). The penalty `k`
//! then pushes the node out along `n` with the force `-k g`, and the face
//! back with that force spread by `w` ([`Touch::forces`]); the energy
//! stored is `k g^2 / 2`, continuous where the nearest face changes
//! inside the tet (both gaps are equal there) and where the node enters
//! it (`g = 0`).
//!
//! A node outside every tet of a piece feels nothing from it, however
//! near its faces' planes: a node beside a sharp edge is not pulled in.

use crate::mesh::{FACE_NODES, cross, dot};

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// A node in contact with a face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// The signed gap `g` (mm; negative: the node is behind the face).
    pub gap: f64,
    /// The face's unit normal, out of its tet.
    pub normal: [f64; 3],
    /// The barycentric weights of the node's projection on the face, in
    /// the order of [`FACE_NODES`]`[k]`.
    pub weights: [f64; 3],
}

impl Touch {
    /// The internal (resisting) forces (N) of the penalty `k` (N/mm): on
    /// the node `k g n` (so that the node accelerates out of the face,
    /// along `n`, since `g < 0`), on the face's nodes `-w_i k g n`. They
    /// sum to zero (the weights sum to one), and their moment is zero too:
    /// the node and its projection `sum w_i x_i` differ by `g n`, parallel
    /// to the force, so contact conserves both momenta.
    pub fn forces(&self, k: f64) -> ([f64; 3], [[f64; 3]; 3]) {
        let f = self.normal.map(|c| k * self.gap * c);
        let face = self.weights.map(|w| f.map(|c| -w * c));
        (f, face)
    }

    /// The energy the penalty `k` stores, `k g^2 / 2` (N mm).
    pub fn energy(&self, k: f64) -> f64 {
        0.5 * k * self.gap * self.gap
    }
}

/// The unit right-hand normal of the triangle `t`, or `None` for a
/// degenerate (or non-finite) one.
fn plane(t: [[f64; 3]; 3]) -> Option<[f64; 3]> {
    let m = cross(sub(t[1], t[0]), sub(t[2], t[0]));
    let m2 = dot(m, m);
    if !(m2 > 0.0 && m2.is_finite()) {
        return None;
    }
    let len = m2.sqrt();
    Some(m.map(|x| x / len))
}

/// The unit right-hand normal of the face at `face` (mm), NaN for a
/// degenerate (or non-finite) one, so that it touches nothing: taken once
/// per face and step, before the pairs.
pub fn normal(face: [[f64; 3]; 3]) -> [f64; 3] {
    plane(face).unwrap_or([f64::NAN; 3])
}

/// The gap `g = n . (p - a)` of the node at `p` behind the face through
/// `a` with unit normal `n`, if `-depth < g < 0`: the first test of
/// [`touch`], which most candidate pairs fail, on the face's first corner
/// alone.
#[inline]
pub fn behind(p: [f64; 3], a: [f64; 3], normal: [f64; 3], depth: f64) -> Option<f64> {
    let gap = dot(normal, sub(p, a));
    (gap < 0.0 && gap > -depth).then_some(gap)
}

/// Whether the node at `p` touches face `k` of a tet (see the module
/// docs), the face's corners at `face` (in the order of
/// [`FACE_NODES`]`[k]`), its unit normal `normal` ([`normal`]) and the
/// tet's fourth corner, opposite it, at `apex()` (asked for only if the
/// node is behind the face, within the cap); if so its gap, the normal
/// and the weights. A degenerate face or non-finite positions touch
/// nothing.
pub fn touch(
    p: [f64; 3],
    face: [[f64; 3]; 3],
    normal: [f64; 3],
    k: usize,
    apex: impl FnOnce() -> [f64; 3],
    depth: f64,
) -> Option<Touch> {
    let gap = behind(p, face[0], normal, depth)?;
    let mut tet = [apex(); 4];
    for (i, x) in FACE_NODES[k].iter().zip(face) {
        tet[*i] = x;
    }
    for (j, other) in FACE_NODES.iter().enumerate() {
        if j == k {
            continue;
        }
        let t = other.map(|i| tet[i]);
        let gj = dot(plane(t)?, sub(p, t[0]));
        // Outside the tet, a nearer face, or an equally near one first.
        if !(gj <= gap) || (gj == gap && j < k) {
            return None;
        }
    }
    // Signed areas of the sub-triangles at the projection, over the
    // face's: the components of (b - p) x (c - p) along n do not change
    // when p moves along n.
    let [a, b, c] = face;
    let m = cross(sub(b, a), sub(c, a));
    let m2 = dot(m, m);
    let wa = dot(m, cross(sub(b, p), sub(c, p))) / m2;
    let wb = dot(m, cross(sub(c, p), sub(a, p))) / m2;
    Some(Touch {
        gap,
        normal,
        weights: [wa, wb, 1.0 - wa - wb],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit tet under z = 0 whose face 0 (nodes 1, 2, 3) is the unit
    /// right triangle in z = 0, normal +z.
    const TET: [[f64; 3]; 4] = [
        [0.2, 0.2, -1.0],
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
    ];

    /// [`touch`] of face `k` of a tet given by its corners.
    fn touch_tet(p: [f64; 3], tet: [[f64; 3]; 4], k: usize, depth: f64) -> Option<Touch> {
        let face = FACE_NODES[k].map(|i| tet[i]);
        touch(p, face, normal(face), k, || tet[k], depth)
    }

    #[test]
    fn the_tet_is_positive_and_face_0_faces_up_works() {
        assert!(crate::mesh::tet_volume(TET) > 0.0);
        assert_eq!(plane(FACE_NODES[0].map(|i| TET[i])), Some([0.0, 0.0, 1.0]));
    }

    #[test]
    fn a_node_just_inside_is_pushed_out_of_the_nearest_face_works() {
        let p = [0.25, 0.25, -1e-3];
        let t = touch_tet(p, TET, 0, 0.1).unwrap();
        assert!((t.gap + 1e-3).abs() <= 1e-18, "{t:?}");
        assert_eq!(t.normal, [0.0, 0.0, 1.0]);
        let w = t.weights;
        assert!((w[0] - 0.5).abs() <= 1e-15 && (w[1] - 0.25).abs() <= 1e-15 && (w[2] - 0.25).abs() <= 1e-15);
        // The other faces are farther: they do not touch it.
        for k in 1..4 {
            assert_eq!(touch_tet(p, TET, k, 0.1), None, "face {k}");
        }
        let k = 1e3;
        let (f, face) = t.forces(k);
        // Internal force k g n: the node accelerates along +n.
        assert!(f[2] < 0.0 && f[0] == 0.0 && f[1] == 0.0);
        let sum: Vec<f64> = (0..3)
            .map(|d| f[d] + face.iter().map(|x| x[d]).sum::<f64>())
            .collect();
        assert!(sum.iter().all(|s| s.abs() <= 1e-15 * k * 1e-3), "{sum:?}");
        // Zero moment about the origin.
        let pts = [p, TET[1], TET[2], TET[3]];
        let forces = [f, face[0], face[1], face[2]];
        let moment = (0..4).fold([0.0; 3], |m, i| {
            let c = cross(pts[i], forces[i]);
            [m[0] + c[0], m[1] + c[1], m[2] + c[2]]
        });
        assert!(moment.iter().all(|x| x.abs() <= 1e-16), "{moment:?}");
        assert!((t.energy(k) - 0.5 * k * 1e-6).abs() <= 1e-18);
    }

    #[test]
    fn a_node_outside_the_tet_or_too_deep_touches_nothing_works() {
        // In front of the face, exactly on it.
        assert_eq!(touch_tet([0.25, 0.25, 1e-3], TET, 0, 0.1), None);
        assert_eq!(touch_tet([0.25, 0.25, 0.0], TET, 0, 0.1), None);
        // Behind the face's plane but beside the tet.
        assert_eq!(touch_tet([0.8, 0.8, -1e-3], TET, 0, 0.1), None);
        assert_eq!(touch_tet([-0.1, 0.5, -1e-3], TET, 0, 0.1), None);
        // Deeper than the cap.
        assert_eq!(touch_tet([0.25, 0.25, -0.2], TET, 0, 0.1), None);
        // Non-finite, and a flat tet.
        assert_eq!(touch_tet([f64::NAN, 0.25, -1e-3], TET, 0, 0.1), None);
        let mut flat = TET;
        flat[0] = [0.3, 0.3, 0.0];
        assert_eq!(touch_tet([0.25, 0.25, -1e-3], flat, 0, 0.1), None);
    }

    #[test]
    fn near_an_edge_the_nearer_face_takes_the_node_works() {
        // Just inside, near the edge (1, 2) (y = 0, z = 0) shared by faces
        // 0 (z = 0) and 3 (nodes 0, 2, 1; the plane y = -0.2 z): 3e-4 / |(1,
        // 0.2)| from face 3's plane, 1e-3 from face 0's.
        let p = [0.5, 5e-4, -1e-3];
        assert_eq!(touch_tet(p, TET, 0, 0.1), None);
        let t = touch_tet(p, TET, 3, 0.1).unwrap();
        assert!((t.gap + 3e-4 / 1.04f64.sqrt()).abs() <= 1e-15, "{t:?}");
        assert!(t.weights.iter().all(|w| *w >= 0.0), "{t:?}");
        assert!((t.weights.iter().sum::<f64>() - 1.0).abs() <= 1e-15);
    }
}
