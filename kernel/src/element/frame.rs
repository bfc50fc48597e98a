//! The orthonormal frame of a facet's current mid-surface: the map between
//! a global jump and the local opening of Eq. (1).

use crate::law::{Opening, Traction};
use crate::real::Real;

/// Dot product of two 3-vectors.
#[inline(always)]
pub fn dot<T: Real>(a: [T; 3], b: [T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product of two 3-vectors.
#[inline(always)]
pub fn cross<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Orthonormal frame of a facet: normal (A to B) and two tangents.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Frame<T = f64> {
    /// Unit normal.
    pub n: [T; 3],
    /// First unit tangent, along the triangle's first edge.
    pub t1: [T; 3],
    /// Second unit tangent, `n x t1`.
    pub t2: [T; 3],
}

impl<T: Real> Frame<T> {
    /// Frame of the triangle `x` (counter-clockwise seen from B): the
    /// normal of `(x1 - x0) x (x2 - x0)`, the first tangent along
    /// `x1 - x0`. A degenerate triangle gives a non-finite frame.
    #[inline(always)]
    pub fn of_triangle(x: &[[T; 3]; 3]) -> Self {
        let e1 = [x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]];
        let e2 = [x[2][0] - x[0][0], x[2][1] - x[0][1], x[2][2] - x[0][2]];
        let n = cross(e1, e2);
        let inv_n = T::ONE / dot(n, n).sqrt();
        let inv_t = T::ONE / dot(e1, e1).sqrt();
        let n = n.map(|v| v * inv_n);
        let t1 = e1.map(|v| v * inv_t);
        Frame {
            n,
            t1,
            t2: cross(n, t1),
        }
    }

    /// Global jump to local opening (normal, shear 1, shear 2).
    #[inline(always)]
    pub fn local(&self, d: [T; 3]) -> Opening<T> {
        Opening {
            normal: dot(d, self.n),
            shear1: dot(d, self.t1),
            shear2: dot(d, self.t2),
        }
    }

    /// Local traction to global.
    #[inline(always)]
    pub fn global(&self, t: &Traction<T>) -> [T; 3] {
        [0, 1, 2].map(|i| t.normal * self.n[i] + t.shear1 * self.t1[i] + t.shear2 * self.t2[i])
    }
}
