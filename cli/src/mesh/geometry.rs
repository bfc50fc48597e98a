//! Small vector and simplex geometry: differences, dot and cross products,
//! lengths, the signed volume of a tetrahedron and the area and normal of a
//! triangle.

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Dot and cross products of 3-vectors (in any `hfdem_kernel::Real`:
/// the solver uses them in f32 too), the kernel's.
pub use hfdem_kernel::element::{cross, dot};

pub(crate) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// The corners `(lo, hi)` of the axis-aligned box around `points`
/// (`lo` +infinity and `hi` -infinity when there are none).
pub fn bounding_box<'a>(points: impl IntoIterator<Item = &'a [f64; 3]>) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    (lo, hi)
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
