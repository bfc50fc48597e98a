//! The narrow phase: the penalty contact of one node with one triangular
//! face (node-to-face, frictionless).
//!
//! The face `a b c` has the right-hand unit normal `n = (b - a) x (c - a)
//! / |...|`, pointing out of its tet. A node at `p` has the signed gap
//! `g = n . (p - a)` and its projection on the face's plane the
//! barycentric weights `w = (w_a, w_b, w_c)`, `w_a + w_b + w_c = 1`. It
//! touches the face when it is behind it (`g < 0`), less deep than the
//! cap (`g > -depth`, so that a node is never pushed through the far side
//! of a thin piece) and its projection is on the face (every `w_i >= 0`).
//! The penalty `k` then pushes it out along `n` with the force `-k g`,
//! and the face back with that force spread by `w`
//! ([`Touch::forces`]); the energy stored is `k g^2 / 2`.

use crate::mesh::{cross, dot};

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
    /// The barycentric weights of the node's projection on the face.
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

/// Whether the node at `p` touches the face `[a, b, c]` (right-hand
/// normal out of its tet) no deeper than `depth` (see the module docs),
/// and if so its gap, the normal and the weights. A degenerate face
/// (zero area) or non-finite positions touch nothing.
pub fn touch(p: [f64; 3], face: [[f64; 3]; 3], depth: f64) -> Option<Touch> {
    let [a, b, c] = face;
    let m = cross(sub(b, a), sub(c, a));
    let m2 = dot(m, m);
    if !(m2 > 0.0 && m2.is_finite()) {
        return None;
    }
    let len = m2.sqrt();
    let normal = m.map(|x| x / len);
    let gap = dot(normal, sub(p, a));
    if !(gap < 0.0 && gap > -depth) {
        return None;
    }
    // Signed areas of the sub-triangles at the projection, over the
    // face's: the components of (b - p) x (c - p) along n do not change
    // when p moves along n.
    let wa = dot(m, cross(sub(b, p), sub(c, p))) / m2;
    let wb = dot(m, cross(sub(c, p), sub(a, p))) / m2;
    let wc = 1.0 - wa - wb;
    if wa >= 0.0 && wb >= 0.0 && wc >= 0.0 {
        Some(Touch {
            gap,
            normal,
            weights: [wa, wb, wc],
        })
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit right triangle in z = 0, normal +z.
    const FACE: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    #[test]
    fn a_node_behind_the_face_is_pushed_out_works() {
        let t = touch([0.25, 0.25, -1e-3], FACE, 0.1).unwrap();
        assert!((t.gap + 1e-3).abs() <= 1e-18, "{t:?}");
        assert_eq!(t.normal, [0.0, 0.0, 1.0]);
        let w = t.weights;
        assert!((w[0] - 0.5).abs() <= 1e-15 && (w[1] - 0.25).abs() <= 1e-15 && (w[2] - 0.25).abs() <= 1e-15);
        let k = 1e3;
        let (f, face) = t.forces(k);
        // Internal force k g n: the node accelerates along +n.
        assert!(f[2] < 0.0 && f[0] == 0.0 && f[1] == 0.0);
        let sum: Vec<f64> = (0..3).map(|d| f[d] + face.iter().map(|x| x[d]).sum::<f64>()).collect();
        assert!(sum.iter().all(|s| s.abs() <= 1e-15 * k * 1e-3), "{sum:?}");
        // Zero moment about the origin.
        let pts = [[0.25, 0.25, -1e-3], FACE[0], FACE[1], FACE[2]];
        let forces = [f, face[0], face[1], face[2]];
        let moment = (0..4).fold([0.0; 3], |m, i| {
            let c = cross(pts[i], forces[i]);
            [m[0] + c[0], m[1] + c[1], m[2] + c[2]]
        });
        assert!(moment.iter().all(|x| x.abs() <= 1e-16), "{moment:?}");
        assert!((t.energy(k) - 0.5 * k * 1e-6).abs() <= 1e-18);
    }

    #[test]
    fn a_node_in_front_outside_or_too_deep_touches_nothing_works() {
        // In front of the face.
        assert_eq!(touch([0.25, 0.25, 1e-3], FACE, 0.1), None);
        // Exactly on it.
        assert_eq!(touch([0.25, 0.25, 0.0], FACE, 0.1), None);
        // Behind the plane but beside the triangle.
        assert_eq!(touch([0.8, 0.8, -1e-3], FACE, 0.1), None);
        assert_eq!(touch([-0.1, 0.5, -1e-3], FACE, 0.1), None);
        // Deeper than the cap.
        assert_eq!(touch([0.25, 0.25, -0.2], FACE, 0.1), None);
        // A flat face, a non-finite node.
        let flat = [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
        assert_eq!(touch([0.5, 0.0, -1e-3], flat, 0.1), None);
        assert_eq!(touch([f64::NAN, 0.25, -1e-3], FACE, 0.1), None);
    }

    #[test]
    fn the_weights_follow_the_projection_works() {
        // Behind a tilted face the weights are those of the projection.
        let face = [[0.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 1.0, 0.0]];
        let q = [0.3, 0.2, 0.3];
        let t0 = touch(q.map(|x| x), face, 1.0);
        // q is on the plane: no contact; moved back along the normal, the
        // same weights.
        assert_eq!(t0, None);
        let m = cross(sub(face[1], face[0]), sub(face[2], face[0]));
        let l = dot(m, m).sqrt();
        let p = [0, 1, 2].map(|d| q[d] - 0.01 * m[d] / l);
        let t = touch(p, face, 1.0).unwrap();
        assert!((t.gap + 0.01).abs() <= 1e-15);
        let back: Vec<f64> = (0..3)
            .map(|d| (0..3).map(|i| t.weights[i] * face[i][d]).sum::<f64>())
            .collect();
        for d in 0..3 {
            assert!((back[d] - q[d]).abs() <= 1e-15, "{back:?}");
        }
    }
}
