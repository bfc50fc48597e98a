//! The built-in box mesher for the specimen `[0,lx] x [0,ly] x [0,lz]`.
//!
//! [`BoxMethod::Unstructured`] (default): a body-centred cubic (BCC) point
//! lattice of cell size about `h` (`n_i = round(L_i / h)` cells per axis,
//! spacing `a_i = L_i / n_i`), every point jittered by a seeded uniform
//! offset of up to `JITTER a_i` per axis, except that points on the box faces
//! move only within their face, points on the box edges only along their
//! edge, and the corners not at all; the point set is tetrahedralised by
//! Bowyer–Watson Delaunay with exact predicates. Slivers (tets with a
//! dihedral angle below `SLIVER_DEG`) are then removed by re-jittering one of
//! their vertices (the one with the most freedom) and tetrahedralising again,
//! a few rounds at most. The result is deterministic for a seed and has
//! Delaunay/frontal-like facets in every direction, unlike a cube split:
//! interior facets average about 0.35-0.37 h^2 (so the paper's Table 2 areas,
//! quoted for gmsh sizes 0.25..0.075 mm, need h = 0.33..0.096 mm here: see
//! [`PAPER_CASES`](super::cases::PAPER_CASES)).
//!
//! [`BoxMethod::Structured`]: `n_i` cubes per axis, each split into six tets
//! around its main diagonal (Kuhn/Freudenthal); facets on a few planes only.

use rand_chacha::ChaCha12Rng;
use rand_core::SeedableRng;
use serde::Serialize;

use super::TetMesh;
use super::geometry::tet_volume;
use super::jittered::{JITTER, signed_unit, tetrahedralize_without_slivers};
use crate::Error;

/// Weight of the cell aspect ratio against the cell volume error when
/// choosing the number of cells per axis.
pub const ASPECT_WEIGHT: f64 = 0.5;
/// The largest mesh the box mesher accepts (lattice points).
pub const MAX_POINTS: usize = 20_000_000;

/// How to fill the box with tetrahedra.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum BoxMethod {
    /// Jittered BCC lattice + Delaunay + sliver removal (default).
    #[default]
    Unstructured,
    /// Cubes split into six tets each.
    Structured,
}

/// A box specimen `[0,lx] x [0,ly] x [0,lz]` (mm) and its mesh size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoxSpec {
    /// Size along x (mm).
    pub lx: f64,
    /// Size along y (mm).
    pub ly: f64,
    /// Size along z (mm).
    pub lz: f64,
    /// Target cell size (mm): the lattice spacing before rounding to a whole
    /// number of cells per axis.
    pub h: f64,
    /// Seed of the jitter (unstructured only).
    pub seed: u64,
    /// Mesh method.
    pub method: BoxMethod,
}

/// Cells per axis: `n_i` is within 1 of `floor` or `ceil` of `L_i / h` (at least 1),
/// the combination whose cell volume is closest to `h^3` (in log), with a
/// penalty on the cell aspect ratio; so the cell volume follows `h` in small
/// steps even where a box side holds only one or two cells.
fn cells(spec: &BoxSpec) -> Result<[usize; 3], Error> {
    let bad = |field: &str, reason: String| Error::InvalidValue {
        field: field.into(),
        reason,
    };
    for (name, v) in [("lx", spec.lx), ("ly", spec.ly), ("lz", spec.lz), ("h", spec.h)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(name, format!("{v} must be finite and positive (mm)")));
        }
    }
    let l = [spec.lx, spec.ly, spec.lz];
    let r = l.map(|x| x / spec.h);
    let total = (r[0] + 2.0) * (r[1] + 2.0) * (r[2] + 2.0) * 2.0;
    if !(total <= MAX_POINTS as f64) {
        return Err(bad(
            "h",
            format!(
                "{} gives about {total:.0} lattice points, more than {MAX_POINTS}",
                spec.h
            ),
        ));
    }
    let opts = r.map(|x| [-1.0, 0.0, 1.0, 2.0].map(|d| (x.floor() + d).max(1.0)));
    let mut best = ([1.0; 3], f64::INFINITY);
    for i in 0..64 {
        let n = [opts[0][i & 3], opts[1][(i >> 2) & 3], opts[2][(i >> 4) & 3]];
        let a = [0, 1, 2].map(|d| l[d] / n[d]);
        let vol = (a[0] * a[1] * a[2] / spec.h.powi(3)).ln().abs();
        let amax = a.iter().copied().fold(0.0, f64::max);
        let amin = a.iter().copied().fold(f64::INFINITY, f64::min);
        let cost = vol + ASPECT_WEIGHT * (amax / amin).ln();
        if cost < best.1 {
            best = (n, cost);
        }
    }
    Ok(best.0.map(|x| x as usize))
}

/// Meshes the box `[0,lx] x [0,ly] x [0,lz]` (see the module doc). The tets
/// are positively oriented, sorted along a Morton curve of their centroids,
/// with nodes numbered in order of first use; tags are 0.
pub fn box_mesh(spec: &BoxSpec) -> Result<TetMesh, Error> {
    let n = cells(spec)?;
    let a = [
        spec.lx / n[0] as f64,
        spec.ly / n[1] as f64,
        spec.lz / n[2] as f64,
    ];
    let mut mesh = match spec.method {
        BoxMethod::Structured => structured(n, a, [spec.lx, spec.ly, spec.lz]),
        BoxMethod::Unstructured => unstructured(n, a, [spec.lx, spec.ly, spec.lz], spec.seed)?,
    };
    let want = spec.lx * spec.ly * spec.lz;
    let got = mesh.volume();
    if !((got - want).abs() <= 1e-9 * want) {
        return Err(Error::Mesh {
            element: "box mesh".into(),
            reason: format!("volume {got} mm^3 differs from the box's {want} mm^3"),
        });
    }
    mesh.sort_spatially();
    Ok(mesh)
}

/// Lattice coordinate `i a` with the far box face exactly at `n a = L`.
fn lattice(i: usize, n: usize, a: f64, l: f64) -> f64 {
    if i == n { l } else { i as f64 * a }
}

fn structured(n: [usize; 3], a: [f64; 3], l: [f64; 3]) -> TetMesh {
    let id = |i: usize, j: usize, k: usize| (i + (n[0] + 1) * (j + (n[1] + 1) * k)) as u32;
    let mut nodes = Vec::with_capacity((n[0] + 1) * (n[1] + 1) * (n[2] + 1));
    for k in 0..=n[2] {
        for j in 0..=n[1] {
            for i in 0..=n[0] {
                nodes.push([
                    lattice(i, n[0], a[0], l[0]),
                    lattice(j, n[1], a[1], l[1]),
                    lattice(k, n[2], a[2], l[2]),
                ]);
            }
        }
    }
    const PERMS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    let mut tets = Vec::with_capacity(6 * n[0] * n[1] * n[2]);
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                for p in PERMS {
                    // Kuhn path from corner (0,0,0) to (1,1,1) of the cube.
                    let mut c = [i, j, k];
                    let mut tet = [id(c[0], c[1], c[2]); 4];
                    for (s, &axis) in p.iter().enumerate() {
                        c[axis] += 1;
                        tet[s + 1] = id(c[0], c[1], c[2]);
                    }
                    let q = tet.map(|v| nodes[v as usize]);
                    if tet_volume(q) < 0.0 {
                        tet.swap(0, 1);
                    }
                    tets.push(tet);
                }
            }
        }
    }
    let tags = vec![0; tets.len()];
    TetMesh { nodes, tets, tags }
}

fn unstructured(n: [usize; 3], a: [f64; 3], l: [f64; 3], seed: u64) -> Result<TetMesh, Error> {
    // Base positions and which axes may move.
    let mut base: Vec<[f64; 3]> = Vec::new();
    let mut free: Vec<[bool; 3]> = Vec::new();
    for k in 0..=n[2] {
        for j in 0..=n[1] {
            for i in 0..=n[0] {
                let idx = [i, j, k];
                base.push([0, 1, 2].map(|d| lattice(idx[d], n[d], a[d], l[d])));
                free.push([0, 1, 2].map(|d| idx[d] != 0 && idx[d] != n[d]));
            }
        }
    }
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let idx = [i, j, k];
                base.push([0, 1, 2].map(|d| (idx[d] as f64 + 0.5) * a[d]));
                free.push([true; 3]);
            }
        }
    }
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    let jitter = |b: [f64; 3], f: [bool; 3], rng: &mut ChaCha12Rng| {
        let mut p = b;
        for d in 0..3 {
            let u = signed_unit(rng);
            if f[d] {
                p[d] += JITTER * a[d] * u;
            }
        }
        p
    };
    let mut pts: Vec<[f64; 3]> = base
        .iter()
        .zip(&free)
        .map(|(&b, &f)| jitter(b, f, &mut rng))
        .collect();
    let freedom: Vec<usize> = free.iter().map(|f| f.iter().filter(|&&x| x).count()).collect();
    let tets = tetrahedralize_without_slivers(
        "box mesh",
        &base,
        &mut pts,
        &freedom,
        |v| jitter(base[v], free[v], &mut rng),
        |_| false,
    )?;
    let tags = vec![0; tets.len()];
    Ok(TetMesh {
        nodes: pts,
        tets,
        tags,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structured_box_works() {
        let spec = BoxSpec {
            lx: 1.0,
            ly: 0.5,
            lz: 0.5,
            h: 0.25,
            seed: 0,
            method: BoxMethod::Structured,
        };
        let m = box_mesh(&spec).unwrap();
        assert_eq!(m.tets.len(), 6 * 4 * 2 * 2);
        m.validate().unwrap();
    }

    #[test]
    fn unstructured_box_works() {
        let spec = BoxSpec {
            lx: 1.0,
            ly: 0.5,
            lz: 0.7,
            h: 0.2,
            seed: 3,
            method: BoxMethod::Unstructured,
        };
        let m = box_mesh(&spec).unwrap();
        m.validate().unwrap();
        assert!((m.volume() - 0.35).abs() < 1e-12);
        assert_eq!(m, box_mesh(&spec).unwrap(), "deterministic for a seed");
    }

    #[test]
    fn box_mesh_bad_size_fails() {
        let spec = BoxSpec {
            lx: 1.0,
            ly: -0.5,
            lz: 0.7,
            h: 0.2,
            seed: 3,
            method: BoxMethod::Unstructured,
        };
        assert!(box_mesh(&spec).unwrap_err().to_string().contains("ly"));
    }
}

#[cfg(test)]
mod fingerprint {
    use super::*;
    use crate::mesh::paper_case;

    /// FNV-1a over the node coordinates' bits and the tets' node indices.
    pub(crate) fn hash(m: &TetMesh) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |x: u64| {
            for b in x.to_le_bytes() {
                h ^= b as u64;
                h = h.wrapping_mul(0x100_0000_01b3);
            }
        };
        for p in &m.nodes {
            p.iter().for_each(|c| eat(c.to_bits()));
        }
        for t in &m.tets {
            t.iter().for_each(|&v| eat(v as u64));
        }
        h
    }

    /// The box mesher's output on the default Case meshes (seed 1), bit for
    /// bit as it was before the jittered-lattice machinery was shared with
    /// the disk mesher.
    #[test]
    fn box_meshes_unchanged_by_the_shared_jitter_works() {
        let got: Vec<(u8, usize, u64)> = (1..=3)
            .map(|c| {
                let m = box_mesh(&paper_case(c, 1).unwrap()).unwrap();
                (c, m.tets.len(), hash(&m))
            })
            .collect();
        println!("{got:?}");
        assert_eq!(got, EXPECTED);
    }

    const EXPECTED: &[(u8, usize, u64)] = &[
        (1, 681, 3853477379324576846),
        (2, 3478, 3178801779196445769),
        (3, 10117, 4093284169838469486),
    ];
}
