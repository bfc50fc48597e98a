//! Bowyer–Watson Delaunay tetrahedralisation with exact predicates.
//!
//! Points are inserted one at a time into a triangulation of a large
//! enclosing tetrahedron: the tetrahedra whose circumsphere strictly contains
//! the new point (its *cavity*) are removed and the cavity's boundary faces
//! are joined to the point. Orientation and insphere tests are Shewchuk's
//! adaptive exact predicates (the `robust` crate), so the result is a valid
//! triangulation whatever the input, and the strict insphere test never
//! creates a flat tetrahedron (a point on the plane of a cavity face lies
//! strictly inside that face's circumcircle, hence in the conflict region
//! on both sides). Tetrahedra touching the enclosing vertices are dropped at
//! the end: for a point set whose convex hull is a box with points on its
//! faces, what is left is a tetrahedralisation of the box (the box mesher
//! checks the volume to be sure).

use robust::Coord3D;

const NONE: u32 = u32::MAX;

fn coord(p: [f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// Exact sign of `(b-a)·((c-a)×(d-a))` (six times the signed volume; only
/// the sign is exact): positive for a positively oriented tetrahedron.
pub fn orient(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> f64 {
    // Shewchuk's orient3d is positive for the opposite orientation.
    -robust::orient3d(coord(a), coord(b), coord(c), coord(d))
}

/// Exact sign of the insphere test: positive if `e` lies strictly inside
/// the circumsphere of the positively oriented tetrahedron `abcd`.
pub fn in_sphere(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3], e: [f64; 3]) -> f64 {
    // Shewchuk's insphere expects his positive orientation, which is ours
    // reversed; reversing the orientation flips the sign.
    -robust::insphere(coord(a), coord(b), coord(c), coord(d), coord(e))
}

/// Why a point set could not be tetrahedralised.
#[derive(Debug, Clone, PartialEq)]
pub enum DelaunayError {
    /// A coordinate is NaN or infinite.
    NotFinite(usize),
    /// Two points coincide exactly.
    Duplicate(usize, usize),
    /// Fewer than four points, or all of them coplanar.
    Degenerate,
}

struct Triangulation {
    pts: Vec<[f64; 3]>,
    tets: Vec<[u32; 4]>,
    nbr: Vec<[u32; 4]>,
    alive: Vec<bool>,
    free: Vec<u32>,
    /// Generation stamps for the cavity search.
    in_cavity: Vec<u32>,
    rejected: Vec<u32>,
    stamp: u32,
    // Scratch buffers reused by every insertion.
    cavity: Vec<u32>,
    boundary: Vec<(u32, usize, u32)>,
    made: Vec<([u32; 4], usize, u32)>,
    edges: Vec<(u64, u32, usize)>,
}

impl Triangulation {
    fn p(&self, i: u32) -> [f64; 3] {
        self.pts[i as usize]
    }

    fn alloc(&mut self, v: [u32; 4]) -> u32 {
        if let Some(t) = self.free.pop() {
            self.tets[t as usize] = v;
            self.nbr[t as usize] = [NONE; 4];
            self.alive[t as usize] = true;
            t
        } else {
            self.tets.push(v);
            self.nbr.push([NONE; 4]);
            self.alive.push(true);
            self.in_cavity.push(0);
            self.rejected.push(0);
            (self.tets.len() - 1) as u32
        }
    }

    /// Walks from `start` to a tetrahedron containing point `pi` (visibility
    /// walk; terminates in a Delaunay triangulation).
    fn locate(&self, start: u32, pi: u32) -> Option<u32> {
        let p = self.p(pi);
        let mut t = start;
        let mut guard = 0usize;
        'walk: loop {
            guard += 1;
            if guard > 10 * self.tets.len() + 100 {
                return None;
            }
            let v = self.tets[t as usize];
            // Rotate the starting face to avoid cycling on ties.
            let r = guard % 4;
            for s in 0..4 {
                let k = (s + r) % 4;
                let mut q = [self.p(v[0]), self.p(v[1]), self.p(v[2]), self.p(v[3])];
                q[k] = p;
                if orient(q[0], q[1], q[2], q[3]) < 0.0 {
                    let n = self.nbr[t as usize][k];
                    if n == NONE {
                        return None;
                    }
                    t = n;
                    continue 'walk;
                }
            }
            return Some(t);
        }
    }

    fn insphere_of(&self, t: u32, p: [f64; 3]) -> f64 {
        let v = self.tets[t as usize];
        in_sphere(self.p(v[0]), self.p(v[1]), self.p(v[2]), self.p(v[3]), p)
    }

    /// Inserts point `pi`, returning one of the new tetrahedra.
    fn insert(&mut self, start: u32, pi: u32) -> Result<u32, DelaunayError> {
        let p = self.p(pi);
        let t0 = self.locate(start, pi).ok_or(DelaunayError::Degenerate)?;
        for &v in &self.tets[t0 as usize] {
            if self.p(v) == p {
                return Err(DelaunayError::Duplicate(v as usize, pi as usize));
            }
        }
        self.stamp = self.stamp.wrapping_add(1);
        let stamp = self.stamp;
        let mut cavity = std::mem::take(&mut self.cavity);
        cavity.clear();
        cavity.push(t0);
        self.in_cavity[t0 as usize] = stamp;
        // (cavity tet, local face, outside neighbour)
        let mut boundary = std::mem::take(&mut self.boundary);
        boundary.clear();
        let mut i = 0;
        while i < cavity.len() {
            let t = cavity[i];
            i += 1;
            for k in 0..4 {
                let n = self.nbr[t as usize][k];
                if n == NONE {
                    boundary.push((t, k, n));
                    continue;
                }
                if self.in_cavity[n as usize] == stamp {
                    continue;
                }
                if self.rejected[n as usize] != stamp && self.insphere_of(n, p) > 0.0 {
                    self.in_cavity[n as usize] = stamp;
                    cavity.push(n);
                } else {
                    self.rejected[n as usize] = stamp;
                    boundary.push((t, k, n));
                }
            }
        }
        // Build the new tetrahedra from the boundary faces before freeing
        // the cavity slots, so that no slot is reused too early.
        let mut made = std::mem::take(&mut self.made);
        made.clear();
        for &(t, k, n) in &boundary {
            let mut v = self.tets[t as usize];
            v[k] = pi;
            let q = v.map(|x| self.p(x));
            if orient(q[0], q[1], q[2], q[3]) <= 0.0 {
                // The cavity was not star-shaped: only possible for a
                // degenerate (coplanar) input.
                return Err(DelaunayError::Degenerate);
            }
            made.push((v, k, n));
        }
        for &t in &cavity {
            self.alive[t as usize] = false;
            self.free.push(t);
        }
        let mut edges = std::mem::take(&mut self.edges);
        edges.clear();
        let mut last = NONE;
        for &(v, k, n) in &made {
            let nt = self.alloc(v);
            last = nt;
            self.nbr[nt as usize][k] = n;
            if n != NONE {
                // The local index in `n` of its vertex not on the face.
                let nv = self.tets[n as usize];
                let on_face = |x: u32| (0..4).any(|j| j != k && v[j] == x);
                if let Some(j) = (0..4).find(|&j| !on_face(nv[j])) {
                    self.nbr[n as usize][j] = nt;
                }
            }
            // Faces containing the new point: opposite each face vertex.
            for j in (0..4).filter(|&j| j != k) {
                let mut e = [0u32; 2];
                let mut m = 0;
                for (l, &x) in v.iter().enumerate() {
                    if l != j && l != k {
                        e[m] = x;
                        m += 1;
                    }
                }
                let key = (u64::from(e[0].min(e[1])) << 32) | u64::from(e[0].max(e[1]));
                edges.push((key, nt, j));
            }
        }
        // Each new interior face (an edge of the cavity boundary joined to
        // the point) is shared by exactly two new tets: pair them by edge.
        edges.sort_unstable_by_key(|x| x.0);
        if !edges.len().is_multiple_of(2) {
            return Err(DelaunayError::Degenerate);
        }
        for w in edges.chunks_exact(2) {
            let ((ka, ta, ja), (kb, tb, jb)) = (w[0], w[1]);
            if ka != kb {
                return Err(DelaunayError::Degenerate);
            }
            self.nbr[ta as usize][ja] = tb;
            self.nbr[tb as usize][jb] = ta;
        }
        self.cavity = cavity;
        self.boundary = boundary;
        self.made = made;
        self.edges = edges;
        Ok(last)
    }
}

/// Delaunay tetrahedralisation of `points`, returned as positively oriented
/// tetrahedra (indices into `points`). Insert the points in a spatially
/// coherent order (e.g. along a space-filling curve) for speed.
pub fn tetrahedralize(points: &[[f64; 3]]) -> Result<Vec<[u32; 4]>, DelaunayError> {
    if points.len() < 4 {
        return Err(DelaunayError::Degenerate);
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (i, p) in points.iter().enumerate() {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(DelaunayError::NotFinite(i));
        }
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let c = [0, 1, 2].map(|a| 0.5 * (lo[a] + hi[a]));
    let diag = ((0..3).map(|a| (hi[a] - lo[a]).powi(2)).sum::<f64>()).sqrt();
    if !(diag > 0.0) {
        return Err(DelaunayError::Degenerate);
    }
    // A regular tetrahedron whose inscribed sphere has radius 2 diag: far
    // enough for the box faces to come out Delaunay (the box mesher checks
    // the volume), near enough for the floating-point filters of the
    // predicates to stay effective.
    let r = 6.0 * diag;
    let s = r / 3f64.sqrt();
    let n = points.len() as u32;
    let mut pts = points.to_vec();
    pts.push([c[0] + s, c[1] + s, c[2] + s]);
    pts.push([c[0] + s, c[1] - s, c[2] - s]);
    pts.push([c[0] - s, c[1] + s, c[2] - s]);
    pts.push([c[0] - s, c[1] - s, c[2] + s]);
    let mut sup = [n, n + 1, n + 2, n + 3];
    if orient(
        pts[sup[0] as usize],
        pts[sup[1] as usize],
        pts[sup[2] as usize],
        pts[sup[3] as usize],
    ) < 0.0
    {
        sup.swap(0, 1);
    }
    let mut tri = Triangulation {
        pts,
        tets: Vec::with_capacity(points.len() * 7),
        nbr: Vec::with_capacity(points.len() * 7),
        alive: Vec::with_capacity(points.len() * 7),
        free: Vec::new(),
        in_cavity: Vec::with_capacity(points.len() * 7),
        rejected: Vec::with_capacity(points.len() * 7),
        stamp: 0,
        cavity: Vec::new(),
        boundary: Vec::new(),
        made: Vec::new(),
        edges: Vec::new(),
    };
    let mut last = tri.alloc(sup);
    for i in 0..n {
        last = tri.insert(last, i)?;
    }
    let out: Vec<[u32; 4]> = tri
        .tets
        .iter()
        .zip(&tri.alive)
        .filter(|&(v, &a)| a && v.iter().all(|&x| x < n))
        .map(|(v, _)| *v)
        .collect();
    if out.is_empty() {
        return Err(DelaunayError::Degenerate);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn predicates_sign_convention_works() {
        let a = [0.0, 0.0, 0.0];
        let b = [1.0, 0.0, 0.0];
        let c = [0.0, 1.0, 0.0];
        let d = [0.0, 0.0, 1.0];
        assert!(orient(a, b, c, d) > 0.0);
        assert!(orient(b, a, c, d) < 0.0);
        assert!(in_sphere(a, b, c, d, [0.2, 0.2, 0.2]) > 0.0);
        assert!(in_sphere(a, b, c, d, [2.0, 2.0, 2.0]) < 0.0);
        assert_eq!(in_sphere(a, b, c, d, [1.0, 1.0, 1.0]), 0.0);
    }

    #[test]
    fn tetrahedralize_cube_works() {
        let mut pts = Vec::new();
        for k in 0..3 {
            for j in 0..3 {
                for i in 0..3 {
                    // Slightly irregular so the Delaunay is unique.
                    let w = 0.01
                        * ((i * 7 + j * 3 + k * 5) % 5) as f64
                        * f64::from(u8::from(i == 1 && j == 1 && k == 1));
                    pts.push([i as f64 * 0.5 + w, j as f64 * 0.5, k as f64 * 0.5]);
                }
            }
        }
        let tets = tetrahedralize(&pts).unwrap();
        let vol: f64 = tets
            .iter()
            .map(|t| {
                let [a, b, c, d] = t.map(|i| pts[i as usize]);
                let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
                let w = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
                (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
                    + u[2] * (v[0] * w[1] - v[1] * w[0]))
                    / 6.0
            })
            .sum();
        assert!((vol - 1.0).abs() < 1e-12, "{vol}");
        assert!(tets.iter().all(|t| {
            let [a, b, c, d] = t.map(|i| pts[i as usize]);
            orient(a, b, c, d) > 0.0
        }));
    }

    #[test]
    fn tetrahedralize_duplicate_fails() {
        let pts = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
        ];
        assert!(matches!(
            tetrahedralize(&pts),
            Err(DelaunayError::Duplicate(_, 4))
        ));
    }
}
