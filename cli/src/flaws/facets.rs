//! The facets each flaw weakens, and the facet strengths that follow
//! (docs/theory.md#flaw-model).
//!
//! A flaw *cuts* a facet when its disc (centre, normal, radius) meets the
//! facet's triangle. A flaw that cuts no facet (it lies inside one tet, as
//! flaws smaller than a coarse mesh do) is given to the *nearest* facets:
//! those whose bounding sphere (centroid, farthest vertex) meets the
//! flaw's, the best aligned of them (largest `(n_f.n)^2`, then the
//! nearest centroid, then the lowest index), so that no flaw is lost on
//! any mesh. A touched facet's normal strength is the flaw's
//! [`Flaw::failure_stress`] under tension along the facet's normal,
//! `min(sigma_i, sigma_c(a)/(n_f.n)^2)`, the smallest over its flaws; an
//! untouched facet gets `sigma_i`.
//!
//! Facets are binned by centroid in a uniform grid whose cell is twice the
//! largest facet reach, and each flaw looks only at the cells within its
//! radius plus that reach: O(facets + flaws) for meshes of bounded grading.
//! Serial, so the result depends on nothing but `(params, size, seed,
//! mesh)`.

use super::{Flaw, FlawParams, dot, generate};
use crate::insertion::CohesiveMesh;

/// How a flaw touches a facet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// The flaw's disc meets the facet's triangle.
    Cut,
    /// The flaw cuts no facet; this is its best-aligned nearby facet.
    Nearest,
}

/// One flaw-facet contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Touch {
    /// Index into [`FlawStrengths::flaws`].
    pub flaw: u32,
    /// Index of the cohesive element.
    pub facet: u32,
    /// How.
    pub contact: Contact,
}

/// The flaws of a specimen and the facet strengths they give a mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct FlawStrengths {
    /// The flaws, from `(seed, box)` only.
    pub flaws: Vec<Flaw>,
    /// Normal strength of each cohesive element (MPa), at most `sigma_i`.
    pub strength: Vec<f64>,
    /// Every flaw-facet contact, by flaw then facet.
    pub touches: Vec<Touch>,
}

/// A facet's reference triangle, centroid, reach (farthest vertex from
/// the centroid) and unit normal.
#[derive(Debug, Clone, Copy)]
struct Triangle {
    p: [[f64; 3]; 3],
    centroid: [f64; 3],
    reach: f64,
    normal: [f64; 3],
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn triangles(cmesh: &CohesiveMesh) -> Vec<Triangle> {
    cmesh
        .cohesive
        .iter()
        .map(|c| {
            let p = c.nodes_a.map(|v| cmesh.nodes[v as usize]);
            let centroid = [0, 1, 2].map(|a| (p[0][a] + p[1][a] + p[2][a]) / 3.0);
            let reach = p.iter().map(|q| norm(sub(*q, centroid))).fold(0.0, f64::max);
            Triangle {
                p,
                centroid,
                reach,
                normal: c.normal,
            }
        })
        .collect()
}

/// Distance from `q` to the segment `[a, b]`.
fn segment_distance(q: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 {
        (dot(sub(q, a), ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(q, [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]]))
}

/// Distance from `q` to a triangle lying in the plane through `q` with
/// unit normal `n` (the coplanar case of [`cuts`]).
fn in_plane_distance(q: [f64; 3], p: &[[f64; 3]; 3], n: [f64; 3]) -> f64 {
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let side = |i: usize| dot(cross(sub(p[(i + 1) % 3], p[i]), sub(q, p[i])), n);
    let s = [side(0), side(1), side(2)];
    if s.iter().all(|x| *x >= 0.0) || s.iter().all(|x| *x <= 0.0) {
        return 0.0;
    }
    (0..3)
        .map(|i| segment_distance(q, p[i], p[(i + 1) % 3]))
        .fold(f64::INFINITY, f64::min)
}

/// Whether the flaw's disc meets the triangle: the triangle crosses the
/// flaw's plane along a segment (or lies in it) within the radius of the
/// centre.
fn cuts(t: &Triangle, f: &Flaw) -> bool {
    let tol = 1e-12 * (t.reach + f.radius);
    let d = t.p.map(|q| dot(sub(q, f.centre), f.normal));
    if d.iter().all(|x| *x > tol) || d.iter().all(|x| *x < -tol) {
        return false;
    }
    if d.iter().all(|x| x.abs() <= tol) {
        return in_plane_distance(f.centre, &t.p, f.normal) <= f.radius;
    }
    let mut on = [[0.0; 3]; 3];
    let mut k = 0;
    for i in 0..3 {
        let j = (i + 1) % 3;
        if d[i].abs() <= tol {
            on[k] = t.p[i];
            k += 1;
        } else if d[j].abs() > tol && (d[i] > 0.0) != (d[j] > 0.0) {
            let s = d[i] / (d[i] - d[j]);
            on[k] = [0, 1, 2].map(|a| t.p[i][a] + s * (t.p[j][a] - t.p[i][a]));
            k += 1;
        }
        if k == 3 {
            break;
        }
    }
    let dist = match k {
        0 => f64::INFINITY,
        1 => norm(sub(on[0], f.centre)),
        _ => (0..k)
            .flat_map(|i| (i + 1..k).map(move |j| (i, j)))
            .map(|(i, j)| segment_distance(f.centre, on[i], on[j]))
            .fold(f64::INFINITY, f64::min),
    };
    dist <= f.radius
}

/// Facets binned by centroid in a uniform grid (compressed rows).
#[derive(Debug)]
struct Grid {
    origin: [f64; 3],
    cell: f64,
    dims: [usize; 3],
    start: Vec<u32>,
    facets: Vec<u32>,
    /// The largest facet reach (mm).
    reach: f64,
}

impl Grid {
    fn new(tris: &[Triangle]) -> Grid {
        let reach = tris.iter().map(|t| t.reach).fold(0.0, f64::max);
        let (mut lo, mut hi) = crate::mesh::bounding_box(tris.iter().map(|t| &t.centroid));
        if tris.is_empty() {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        // Cells of twice the largest reach, at most about 4 facets' worth
        // of cells per facet along the longest side.
        let extent = (0..3).map(|a| hi[a] - lo[a]).fold(0.0, f64::max);
        let cap = 4.0 * (tris.len().max(1) as f64).cbrt();
        let cell = (2.0 * reach).max(extent / cap).max(f64::MIN_POSITIVE);
        let dims = [0, 1, 2].map(|a| ((hi[a] - lo[a]) / cell) as usize + 1);
        let cells = dims[0] * dims[1] * dims[2];
        let index: Vec<usize> = tris
            .iter()
            .map(|t| {
                let c = [0, 1, 2].map(|a| (((t.centroid[a] - lo[a]) / cell) as usize).min(dims[a] - 1));
                (c[2] * dims[1] + c[1]) * dims[0] + c[0]
            })
            .collect();
        let mut start = vec![0u32; cells + 1];
        for &i in &index {
            start[i + 1] += 1;
        }
        for i in 0..cells {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut facets = vec![0u32; tris.len()];
        for (f, &i) in index.iter().enumerate() {
            facets[fill[i] as usize] = f as u32;
            fill[i] += 1;
        }
        Grid {
            origin: lo,
            cell,
            dims,
            start,
            facets,
            reach,
        }
    }

    /// The facets whose centroid lies in the cells that meet the cube of
    /// half-side `r` around `q`, ascending.
    fn near(&self, q: [f64; 3], r: f64) -> Vec<u32> {
        let range = |a: usize| {
            let lo = ((q[a] - r - self.origin[a]) / self.cell).floor();
            let hi = ((q[a] + r - self.origin[a]) / self.cell).floor();
            let top = (self.dims[a] - 1) as f64;
            if hi < 0.0 || lo > top {
                None
            } else {
                Some((lo.max(0.0) as usize, hi.min(top) as usize))
            }
        };
        let (Some(x), Some(y), Some(z)) = (range(0), range(1), range(2)) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for k in z.0..=z.1 {
            for j in y.0..=y.1 {
                let row = (k * self.dims[1] + j) * self.dims[0];
                let (s, e) = (self.start[row + x.0] as usize, self.start[row + x.1 + 1] as usize);
                out.extend_from_slice(&self.facets[s..e]);
            }
        }
        out.sort_unstable();
        out
    }
}

/// The facets `f` touches (see the module doc), ascending, with how.
fn touched(grid: &Grid, tris: &[Triangle], f: &Flaw) -> (Vec<u32>, Contact) {
    let cut: Vec<u32> = grid
        .near(f.centre, f.radius + grid.reach)
        .into_iter()
        .filter(|&i| cuts(&tris[i as usize], f))
        .collect();
    if !cut.is_empty() || tris.is_empty() {
        return (cut, Contact::Cut);
    }
    // Nearest: bounding spheres meeting the flaw's; if none, widen.
    let distance = |i: u32| norm(sub(tris[i as usize].centroid, f.centre));
    let mut r = f.radius + 2.0 * grid.reach;
    let mut near: Vec<u32> = grid
        .near(f.centre, r)
        .into_iter()
        .filter(|&i| distance(i) <= f.radius + tris[i as usize].reach)
        .collect();
    while near.is_empty() {
        r *= 2.0;
        near = grid
            .near(f.centre, r)
            .into_iter()
            .filter(|&i| distance(i) <= r)
            .collect();
    }
    let key = |i: u32| {
        let c = dot(tris[i as usize].normal, f.normal);
        (c * c, -distance(i))
    };
    let best = near
        .into_iter()
        .reduce(|b, i| if key(i) > key(b) { i } else { b })
        .into_iter()
        .collect();
    (best, Contact::Nearest)
}

/// The flaw model's facet strengths of `cmesh` (docs/theory.md#flaw-model):
/// the flaws of `(params, size, seed)` ([`generate`]), the facets each
/// touches, and each facet's normal strength (MPa): the smallest
/// [`Flaw::failure_stress`] of its flaws along its normal, `sigma_i` if it
/// has none.
pub fn facet_strengths(
    params: &FlawParams,
    size: [f64; 3],
    seed: u64,
    cmesh: &CohesiveMesh,
) -> FlawStrengths {
    let flaws = generate(params, size, seed);
    let tris = triangles(cmesh);
    let grid = Grid::new(&tris);
    let mut strength = vec![params.intrinsic_strength; tris.len()];
    let mut touches = Vec::new();
    for (k, f) in flaws.iter().enumerate() {
        let (facets, contact) = touched(&grid, &tris, f);
        for i in facets {
            let s = &mut strength[i as usize];
            *s = s.min(f.failure_stress(params, tris[i as usize].normal));
            touches.push(Touch {
                flaw: k as u32,
                facet: i,
                contact,
            });
        }
    }
    FlawStrengths {
        flaws,
        strength,
        touches,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(p: [[f64; 3]; 3]) -> Triangle {
        let centroid = [0, 1, 2].map(|a| (p[0][a] + p[1][a] + p[2][a]) / 3.0);
        Triangle {
            p,
            centroid,
            reach: p.iter().map(|q| norm(sub(*q, centroid))).fold(0.0, f64::max),
            normal: [0.0, 0.0, 1.0],
        }
    }

    #[test]
    fn cuts_crossing_and_missing_works() {
        // Triangle in z = 0; flaw plane x = 0.5 crossing it along y in [0, 0.5].
        let t = tri([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        let f = |centre: [f64; 3], radius: f64| Flaw {
            centre,
            normal: [1.0, 0.0, 0.0],
            radius,
        };
        assert!(cuts(&t, &f([0.5, 0.25, 0.0], 0.01)));
        assert!(cuts(&t, &f([0.5, 0.25, 0.3], 0.31)));
        assert!(!cuts(&t, &f([0.5, 0.25, 0.3], 0.29)));
        assert!(!cuts(&t, &f([1.5, 0.25, 0.0], 10.0)));
        // Coplanar: inside, and 0.2 beyond the hypotenuse.
        let g = |centre: [f64; 3], radius: f64| Flaw {
            centre,
            normal: [0.0, 0.0, 1.0],
            radius,
        };
        assert!(cuts(&t, &g([0.2, 0.2, 0.0], 1e-6)));
        let q = [0.5 + 0.2 / 2f64.sqrt(), 0.5 + 0.2 / 2f64.sqrt(), 0.0];
        assert!(cuts(&t, &g(q, 0.21)) && !cuts(&t, &g(q, 0.19)));
    }

    #[test]
    fn grid_near_finds_all_works() {
        let tris: Vec<Triangle> = (0..500)
            .map(|i| {
                let x = (i % 10) as f64 * 0.1;
                let y = ((i / 10) % 10) as f64 * 0.1;
                let z = (i / 100) as f64 * 0.1;
                tri([[x, y, z], [x + 0.05, y, z], [x, y + 0.05, z]])
            })
            .collect();
        let g = Grid::new(&tris);
        let q = [0.33, 0.41, 0.2];
        let r = 0.15;
        let near = g.near(q, r);
        for (i, t) in tris.iter().enumerate() {
            if (0..3).all(|a| (t.centroid[a] - q[a]).abs() <= r) {
                assert!(near.binary_search(&(i as u32)).is_ok(), "{i}");
            }
        }
        assert!(near.len() < tris.len());
    }
}
