//! Jittered point sets and their sliver-free Delaunay tetrahedralisation,
//! shared by the built-in meshers (the box, `boxmesh.rs`, and the
//! Brazilian disk, `disk.rs`).
//!
//! A mesher places base points (a lattice inside, regular points on the
//! boundary), moves each by a seeded uniform jitter within the freedom its
//! place allows (inside: any direction; on a boundary surface: within the
//! surface; on an edge: along the edge; at a corner: not at all), and
//! tetrahedralises the points by Bowyer–Watson Delaunay ([`super::delaunay`])
//! inserted along a Morton curve of the base points. Slivers (a dihedral
//! angle below [`SLIVER_DEG`]) are removed by re-jittering one of their
//! vertices with the most freedom, then tetrahedralising again, at most
//! [`SLIVER_ROUNDS`] rounds.

use rand_chacha::ChaCha12Rng;
use rand_core::Rng;

use super::delaunay::{self, DelaunayError};
use super::quality::dihedral_angles;
use super::spatial_order::morton_codes;
use crate::Error;

/// Maximum jitter, as a fraction of the lattice spacing, per axis.
pub const JITTER: f64 = 0.2;
/// Tets with a dihedral angle below this (degrees) are treated as slivers.
pub const SLIVER_DEG: f64 = 15.0;
/// At most this many re-jitter rounds to remove slivers.
pub const SLIVER_ROUNDS: usize = 30;

/// Uniform number in [-1, 1) from 53 random bits.
pub(super) fn signed_unit(rng: &mut ChaCha12Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (2.0 / 9_007_199_254_740_992.0) - 1.0
}

/// The Delaunay tetrahedralisation of the jittered points `pts` (base
/// points `base`, each with `freedom[i]` axes it may move along), slivers
/// removed as the module doc says: `rejitter(i)` draws a new jittered
/// position of point `i`; the tets `skip` picks are left as they are (the
/// disk's rim-only tets, which the disk mesher removes). The tets index `pts` (positively oriented, in
/// Delaunay order); `pts` holds the final positions. `element` names the
/// mesher in errors.
pub(super) fn tetrahedralize_without_slivers(
    element: &str,
    base: &[[f64; 3]],
    pts: &mut [[f64; 3]],
    freedom: &[usize],
    mut rejitter: impl FnMut(usize) -> [f64; 3],
    skip: impl Fn(&[u32; 4]) -> bool,
) -> Result<Vec<[u32; 4]>, Error> {
    // Insertion order along a Morton curve: `order[r]` is the point inserted r-th.
    let codes = morton_codes(base);
    let mut order: Vec<usize> = (0..base.len()).collect();
    order.sort_unstable_by_key(|&i| (codes[i], i));
    let min_dihedral = |p: [[f64; 3]; 4]| dihedral_angles(p).into_iter().fold(f64::INFINITY, f64::min);
    let sliver = SLIVER_DEG.to_radians();
    let mut tets;
    let mut round = 0;
    loop {
        let sorted: Vec<[f64; 3]> = order.iter().map(|&i| pts[i]).collect();
        tets = delaunay::tetrahedralize(&sorted).map_err(|e| Error::Mesh {
            element: element.into(),
            reason: match e {
                DelaunayError::NotFinite(i) => format!("point {} is not finite", order[i]),
                DelaunayError::Duplicate(i, j) => {
                    format!("points {} and {} coincide", order[i], order[j])
                }
                DelaunayError::Degenerate => "degenerate point set".into(),
            },
        })?;
        for t in &mut tets {
            *t = t.map(|v| order[v as usize] as u32);
        }
        if round == SLIVER_ROUNDS {
            break;
        }
        let mut moved = vec![false; pts.len()];
        let mut any = false;
        for t in &tets {
            let q = t.map(|v| pts[v as usize]);
            if min_dihedral(q) >= sliver || skip(t) {
                continue;
            }
            if t.iter().any(|&v| moved[v as usize]) {
                any = true;
                continue;
            }
            let best = t.iter().map(|&v| freedom[v as usize]).max().unwrap_or(0);
            let cands: Vec<u32> = t
                .iter()
                .copied()
                .filter(|&v| freedom[v as usize] == best)
                .collect();
            if best == 0 || cands.is_empty() {
                continue;
            }
            let v = cands[round % cands.len()] as usize;
            pts[v] = rejitter(v);
            moved[v] = true;
            any = true;
        }
        if !any {
            break;
        }
        round += 1;
    }
    Ok(tets)
}
