//! The built-in mesher of the Brazilian disk (issue 20): a cylinder of
//! diameter `D` and thickness `t`.
//!
//! Axes: the disk's axis is y, its flat faces the planes y = 0 and y = t;
//! its centre line is x = z = 0. The loaded diameter is along z, so the
//! platens press in z (on the poles z = +-R, R = D/2), and the plane of the
//! diametral crack the test expects is x = 0.
//!
//! Points, placed as the box mesher places them (`boxmesh.rs`,
//! [`super::jittered`]):
//! - inside: a body-centred cubic lattice of spacing about `h` in x and z
//!   (`n = round(D / h)` cells across the diameter, at least 2) and
//!   `a_y = t / round(t / h)` in y, kept where its distance from the axis
//!   is at most `R - sqrt(2/3) s - a/2` (half a cell clear of the inner
//!   ring below); the points of the
//!   flat faces move only within their face, the others in every direction,
//!   by up to `JITTER` times the spacing per axis;
//! - on the rim: circles of `N = round(2 pi R / h)` points (at least 8) at
//!   every lattice layer y = j a_y (the edge circles on the flat faces among
//!   them) and, rotated by half a spacing, at every mid layer
//!   y = (j + 1/2) a_y; each moves along its circle by up to `JITTER` times
//!   the angular spacing, and the mid-layer ones also in y; they stay on
//!   the cylinder exactly (to rounding);
//! - an inner ring under the rim: at every layer, `N` points at the depth
//!   `sqrt(2/3) s` (`s = 2 pi R / N` the rim spacing; the apex height of a
//!   regular tet on a rim triangle), half a spacing round from that layer's
//!   rim points, jittered as lattice points; the lattice keeps half a cell
//!   clear of it. Without it the rim's triangles have no apex near them
//!   and Delaunay fills the rim with slivers of four rim points.
//!
//! The convex hull of these points is a polyhedron inscribed in the
//! cylinder (its rim facets are chords of the circles), so Delaunay fills
//! the disk with no tet outside it: every tet's centroid lies within the
//! cylinder (a unit test checks it). Along y the cylinder is flat, so
//! four rim points close together are nearly coplanar, and Delaunay fills
//! the thin shell between the hull and the rim's inner triangles with
//! slivers of four rim points, which no jitter can mend: those tets (every
//! vertex on the rim) are removed, and the rim's boundary is their inner
//! faces, triangles of three rim points. The volume falls short of
//! `pi D^2 t / 4` by the chords' segments and the shell, a few tenths of a
//! per cent (about `(2 pi / N)^2 / 6` for the chords, 0.3 % at `N = 25`).
//! The other slivers are removed as in the box mesher. The rim facets are the triangles between neighbouring
//! circles, of sides about `h` (`hfdem mesh --disk-diameter D
//! --disk-thickness T` reports their quality with the rest).

use std::f64::consts::PI;

use rand_chacha::ChaCha12Rng;
use rand_core::SeedableRng;
use serde::Serialize;

use super::TetMesh;
use super::jittered::{JITTER, signed_unit, tetrahedralize_without_slivers};
use crate::Error;

/// The largest disk mesh the mesher accepts (points).
pub const MAX_DISK_POINTS: usize = 5_000_000;
/// How far below the cylinder's volume the mesh's may fall (fraction):
/// the chords' segments cost about `(2 pi / N)^2 / 6`, 1.4 % at N = 8.
pub const VOLUME_TOLERANCE: f64 = 0.05;

/// A disk specimen and its mesh size (see the module doc for the axes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DiskSpec {
    /// Diameter D (mm).
    pub diameter: f64,
    /// Thickness t along the axis y (mm).
    pub thickness: f64,
    /// Target point spacing (mm).
    pub h: f64,
    /// Seed of the jitter.
    pub seed: u64,
}

impl DiskSpec {
    /// Its radius R = D/2 (mm).
    pub fn radius(&self) -> f64 {
        0.5 * self.diameter
    }
}

/// True if node `x` is on the disk's rim (within `1e-9 R` of the cylinder).
pub fn on_rim(spec: &DiskSpec, x: [f64; 3]) -> bool {
    let r = spec.radius();
    ((x[0] * x[0] + x[2] * x[2]).sqrt() - r).abs() <= 1e-9 * r
}

/// Meshes the disk (see the module doc). Tets positively oriented, sorted
/// along a Morton curve of their centroids, nodes numbered in order of
/// first use; tags 0.
pub fn disk_mesh(spec: &DiskSpec) -> Result<TetMesh, Error> {
    let bad = |field: &str, reason: String| Error::InvalidValue {
        field: field.into(),
        reason,
    };
    for (name, v) in [
        ("diameter", spec.diameter),
        ("thickness", spec.thickness),
        ("h", spec.h),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(name, format!("{v} must be finite and positive (mm)")));
        }
    }
    let r = spec.radius();
    let n = (spec.diameter / spec.h).round().max(2.0);
    let ny = (spec.thickness / spec.h).round().max(1.0);
    let rim = (2.0 * PI * r / spec.h).round().max(8.0);
    let estimate = (n + 1.0) * (n + 1.0) * (ny + 1.0) * 2.0 + rim * (2.0 * ny + 1.0);
    if !(estimate <= MAX_DISK_POINTS as f64) {
        return Err(bad(
            "h",
            format!(
                "{} gives about {estimate:.0} points, more than {MAX_DISK_POINTS}",
                spec.h
            ),
        ));
    }
    let (n, ny, rim) = (n as usize, ny as usize, rim as usize);
    let a = spec.diameter / n as f64;
    let ay = spec.thickness / ny as f64;
    let y_of = |j: usize| if j == ny { spec.thickness } else { j as f64 * ay };

    // Base points: (position, kind). Kinds: lattice with y free or not,
    // rim with y free or not.
    #[derive(Clone, Copy)]
    enum Kind {
        Lattice { y_free: bool },
        Rim { theta: f64, y_free: bool },
    }
    let mut base: Vec<[f64; 3]> = Vec::new();
    let mut kind: Vec<Kind> = Vec::new();
    // The rim's spacing, and the inner ring's depth: the apex height of a
    // regular tet on a rim triangle, sqrt(2/3) s.
    let dtheta = 2.0 * PI / rim as f64;
    let s_rim = r * dtheta;
    let depth = (2.0f64 / 3.0).sqrt() * s_rim;
    let inside = r - depth - 0.5 * a;
    let mut lattice = |p: [f64; 3], y_free: bool| {
        if (p[0] * p[0] + p[2] * p[2]).sqrt() <= inside {
            base.push(p);
            kind.push(Kind::Lattice { y_free });
        }
    };
    for j in 0..=ny {
        for k in 0..=n {
            for i in 0..=n {
                let p = [-r + i as f64 * a, y_of(j), -r + k as f64 * a];
                lattice(p, j != 0 && j != ny);
            }
        }
    }
    for j in 0..ny {
        for k in 0..n {
            for i in 0..n {
                let p = [
                    -r + (i as f64 + 0.5) * a,
                    (j as f64 + 0.5) * ay,
                    -r + (k as f64 + 0.5) * a,
                ];
                lattice(p, true);
            }
        }
    }
    for layer in 0..=2 * ny {
        let (y, shift, y_free) = if layer % 2 == 0 {
            (y_of(layer / 2), 0.0, layer != 0 && layer != 2 * ny)
        } else {
            ((layer as f64 * 0.5) * ay, 0.5, true)
        };
        for m in 0..rim {
            let theta = (m as f64 + shift) * dtheta;
            base.push([r * theta.sin(), y, r * theta.cos()]);
            kind.push(Kind::Rim { theta, y_free });
            // The inner ring, half a spacing round from the rim's points.
            let inner = theta + 0.5 * dtheta;
            let ri = r - depth;
            base.push([ri * inner.sin(), y, ri * inner.cos()]);
            kind.push(Kind::Lattice { y_free });
        }
    }
    let freedom: Vec<usize> = kind
        .iter()
        .map(|k| match *k {
            Kind::Lattice { y_free } => 2 + y_free as usize,
            Kind::Rim { y_free, .. } => 1 + y_free as usize,
        })
        .collect();
    let mut rng = ChaCha12Rng::seed_from_u64(spec.seed);
    let jitter = |i: usize, rng: &mut ChaCha12Rng| {
        let u = [signed_unit(rng), signed_unit(rng), signed_unit(rng)];
        let b = base[i];
        match kind[i] {
            Kind::Lattice { y_free } => [
                b[0] + JITTER * a * u[0],
                if y_free { b[1] + JITTER * ay * u[1] } else { b[1] },
                b[2] + JITTER * a * u[2],
            ],
            Kind::Rim { theta, y_free } => {
                let th = theta + JITTER * dtheta * u[0];
                let y = if y_free { b[1] + JITTER * ay * u[1] } else { b[1] };
                [r * th.sin(), y, r * th.cos()]
            }
        }
    };
    let mut pts: Vec<[f64; 3]> = (0..base.len()).map(|i| jitter(i, &mut rng)).collect();
    let is_rim: Vec<bool> = kind.iter().map(|k| matches!(k, Kind::Rim { .. })).collect();
    let rim_only = |t: &[u32; 4]| t.iter().all(|&v| is_rim[v as usize]);
    let tets = tetrahedralize_without_slivers(
        "disk mesh",
        &base,
        &mut pts,
        &freedom,
        |v| jitter(v, &mut rng),
        rim_only,
    )?;
    // The shell between the hull and the rim: flat tets of four rim points.
    let tets: Vec<[u32; 4]> = tets.into_iter().filter(|t| !rim_only(t)).collect();
    let mut mesh = compact(pts, tets);
    let want = PI * r * r * spec.thickness;
    let got = mesh.volume();
    if !(got <= want * (1.0 + 1e-9) && got >= want * (1.0 - VOLUME_TOLERANCE)) {
        return Err(Error::Mesh {
            element: "disk mesh".into(),
            reason: format!(
                "volume {got} mm^3 is not within {VOLUME_TOLERANCE} below the cylinder's {want} mm^3"
            ),
        });
    }
    mesh.sort_spatially();
    Ok(mesh)
}

/// The mesh of the nodes `tets` use, in their order.
fn compact(pts: Vec<[f64; 3]>, tets: Vec<[u32; 4]>) -> TetMesh {
    let mut id = vec![u32::MAX; pts.len()];
    let mut nodes = Vec::with_capacity(pts.len());
    let tets: Vec<[u32; 4]> = tets
        .into_iter()
        .map(|t| {
            t.map(|v| {
                let slot = &mut id[v as usize];
                if *slot == u32::MAX {
                    *slot = nodes.len() as u32;
                    nodes.push(pts[v as usize]);
                }
                *slot
            })
        })
        .collect();
    let tags = vec![0; tets.len()];
    TetMesh { nodes, tets, tags }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::geometry::tet_volume;

    fn spec(d: f64, t: f64, h: f64) -> DiskSpec {
        DiskSpec {
            diameter: d,
            thickness: t,
            h,
            seed: 1,
        }
    }

    #[test]
    fn disk_fills_the_cylinder_works() {
        for s in [spec(2.0, 1.0, 0.25), spec(4.0, 2.0, 0.25)] {
            let m = disk_mesh(&s).unwrap();
            m.validate().unwrap();
            let want = PI * s.diameter * s.diameter * s.thickness / 4.0;
            let got = m.volume();
            assert!((got - want).abs() <= 0.03 * want, "{got} vs {want}");
            let r = s.radius();
            for t in 0..m.tets.len() {
                let p = m.tet_points(t);
                assert!(tet_volume(p) > 0.0, "tet {t}");
                let c = [0, 1, 2].map(|d| p.iter().map(|q| q[d]).sum::<f64>() / 4.0);
                assert!((c[0] * c[0] + c[2] * c[2]).sqrt() <= r, "tet {t} outside");
                assert!(c[1] >= 0.0 && c[1] <= s.thickness);
            }
            let q = m.stats();
            println!(
                "D {} t {} h {}: {} nodes, {} tets, volume {got:.5} of {want:.5} ({:+.2} %), dihedral {:.1}..{:.1} deg, radius ratio min {:.3} mean {:.3}",
                s.diameter,
                s.thickness,
                s.h,
                q.nodes,
                q.tets,
                100.0 * (got / want - 1.0),
                q.min_dihedral_deg,
                q.max_dihedral_deg,
                q.min_radius_ratio,
                q.mean_radius_ratio
            );
            assert!(q.min_dihedral_deg > 1.0, "{}", q.min_dihedral_deg);
            let rim = m.nodes.iter().filter(|x| on_rim(&s, **x)).count();
            assert!(rim >= 8 * 3, "{rim} rim nodes");
            assert_eq!(m, disk_mesh(&s).unwrap(), "deterministic for a seed");
        }
    }

    #[test]
    fn disk_bad_sizes_are_refused_by_name_works() {
        let e = disk_mesh(&spec(-1.0, 1.0, 0.25)).unwrap_err().to_string();
        assert!(e.contains("diameter"), "{e}");
        let e = disk_mesh(&spec(1.0, f64::NAN, 0.25)).unwrap_err().to_string();
        assert!(e.contains("thickness"), "{e}");
        let e = disk_mesh(&spec(1.0, 1.0, 1e-4)).unwrap_err().to_string();
        assert!(e.contains("h"), "{e}");
    }
}
