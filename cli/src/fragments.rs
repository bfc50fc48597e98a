//! Fragments: connected groups of tets, joined through the cohesive
//! elements that have not failed and through shared nodes (facets without
//! a cohesive element), and what each fragment carries (`fragments.csv`).

use std::fmt::Write;

use serde::Serialize;

use crate::disjoint_sets::DisjointSets;

/// Fragment id of every tet (0.. in order of each fragment's first tet)
/// and the number of fragments. `links` lists tet pairs still bonded.
pub fn label(
    n_tets: usize,
    tets: &[[u32; 4]],
    n_nodes: usize,
    links: impl Iterator<Item = [u32; 2]>,
) -> (Vec<u32>, usize) {
    let mut sets = DisjointSets::new(n_tets);
    for [a, b] in links {
        sets.union(a, b);
    }
    // Tets sharing a node are one piece.
    let mut owner = vec![u32::MAX; n_nodes];
    for (t, tet) in tets.iter().enumerate() {
        for v in tet {
            let o = &mut owner[*v as usize];
            if *o == u32::MAX {
                *o = t as u32;
            } else {
                sets.union(*o, t as u32);
            }
        }
    }
    let mut id = vec![u32::MAX; n_tets];
    let mut label = vec![0u32; n_tets];
    let mut count = 0u32;
    for (t, l) in label.iter_mut().enumerate() {
        let root = sets.find(t as u32) as usize;
        if id[root] == u32::MAX {
            id[root] = count;
            count += 1;
        }
        *l = id[root];
    }
    (label, count as usize)
}

/// Volume of each fragment (mm^3), largest first.
pub fn volumes(label: &[u32], count: usize, tet_volume: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v = vec![0.0; count];
    for (l, vol) in label.iter().zip(tet_volume) {
        v[*l as usize] += vol;
    }
    v.sort_by(|a, b| b.total_cmp(a));
    v
}

/// One fragment of a state: a row of `fragments.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fragment {
    /// Fragment id (the label of its tets, 0.. in order of first tet).
    pub id: u32,
    /// Tets.
    pub tets: usize,
    /// Reference volume (mm^3).
    pub volume: f64,
    /// Lumped mass of its nodes (tonne).
    pub mass: f64,
    /// Centre of mass in the current configuration (mm).
    pub centroid: [f64; 3],
    /// Velocity of the centre of mass (mm/s).
    pub velocity: [f64; 3],
    /// Kinetic energy of its nodes, sum m |v|^2 / 2 (N mm): the motion
    /// of the centre of mass and the vibration about it.
    pub kinetic: f64,
    /// Equivalent size: the diameter of the sphere of its volume,
    /// (6 V / pi)^(1/3) (mm).
    pub size: f64,
}

/// The nodes a fragment table is taken of: lumped masses, current
/// positions and velocities, one entry per node.
#[derive(Debug, Clone, Copy)]
pub struct Nodes<'a> {
    /// Lumped mass (tonne).
    pub mass: &'a [f64],
    /// Current position (mm).
    pub position: &'a [[f64; 3]],
    /// Velocity (mm/s).
    pub velocity: &'a [[f64; 3]],
}

/// The fragments of `label` (from [`label`]): each node belongs to the
/// fragment of the tets that hold it (one by construction, since tets
/// sharing a node are one piece), so the fragments' masses, momenta and
/// kinetic energies sum to those of the nodes held by tets.
pub fn table(
    label: &[u32],
    count: usize,
    tets: &[[u32; 4]],
    tet_volume: &[f64],
    nodes: Nodes<'_>,
) -> Vec<Fragment> {
    let mut out: Vec<Fragment> = (0..count as u32)
        .map(|id| Fragment {
            id,
            tets: 0,
            volume: 0.0,
            mass: 0.0,
            centroid: [0.0; 3],
            velocity: [0.0; 3],
            kinetic: 0.0,
            size: 0.0,
        })
        .collect();
    let mut seen = vec![false; nodes.mass.len()];
    for ((tet, l), vol) in tets.iter().zip(label).zip(tet_volume) {
        let f = &mut out[*l as usize];
        f.tets += 1;
        f.volume += vol;
        for v in tet.iter().map(|v| *v as usize) {
            if std::mem::replace(&mut seen[v], true) {
                continue;
            }
            let (m, x, u) = (nodes.mass[v], nodes.position[v], nodes.velocity[v]);
            f.mass += m;
            for d in 0..3 {
                // Mass-weighted sums, divided by the mass below.
                f.centroid[d] += m * x[d];
                f.velocity[d] += m * u[d];
            }
            f.kinetic += 0.5 * m * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        }
    }
    for f in &mut out {
        if f.mass > 0.0 {
            f.centroid = f.centroid.map(|c| c / f.mass);
            f.velocity = f.velocity.map(|p| p / f.mass);
        }
        f.size = (6.0 * f.volume / std::f64::consts::PI).cbrt();
    }
    out
}

/// The fragment table as CSV, one row per fragment in id order.
pub fn csv(fragments: &[Fragment]) -> String {
    let mut out = String::from(
        "id,tets,volume_mm3,mass_t,x_mm,y_mm,z_mm,vx_mm_s,vy_mm_s,vz_mm_s,kinetic_nmm,size_mm\n",
    );
    for f in fragments {
        let [x, y, z] = f.centroid;
        let [vx, vy, vz] = f.velocity;
        let _ = writeln!(
            out,
            "{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
            f.id, f.tets, f.volume, f.mass, x, y, z, vx, vy, vz, f.kinetic, f.size
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_works() {
        // Tets 0-1 bonded, 2 alone, 3 shares a node with 2.
        let tets = [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 11], [11, 12, 13, 14]];
        let (l, n) = label(4, &tets, 15, [[0u32, 1u32]].into_iter());
        assert_eq!(n, 2);
        assert_eq!(l, vec![0, 0, 1, 1]);
        let v = volumes(&l, n, [1.0, 2.0, 0.5, 0.25].into_iter());
        assert_eq!(v, vec![3.0, 0.75]);
    }

    #[test]
    fn table_sums_to_the_nodes_mass_and_momentum() {
        // Tets 0-1 bonded (own nodes), 2 and 3 share node 11.
        let tets = [[0, 1, 2, 3], [4, 5, 6, 7], [8, 9, 10, 11], [11, 12, 13, 14]];
        let (l, n) = label(4, &tets, 15, [[0u32, 1u32]].into_iter());
        let mass: Vec<f64> = (0..15).map(|i| 1.0 + i as f64).collect();
        let position: Vec<[f64; 3]> = (0..15).map(|i| [i as f64, 0.5 * i as f64, -(i as f64)]).collect();
        let velocity: Vec<[f64; 3]> = (0..15).map(|i| [1.0, i as f64, (i % 3) as f64]).collect();
        let nodes = Nodes {
            mass: &mass,
            position: &position,
            velocity: &velocity,
        };
        let t = table(&l, n, &tets, &[1.0, 2.0, 0.5, 0.25], nodes);
        assert_eq!(t.iter().map(|f| f.tets).collect::<Vec<_>>(), [2, 2]);
        assert_eq!(t[1].volume, 0.75);
        let total: f64 = mass.iter().sum();
        assert!((t.iter().map(|f| f.mass).sum::<f64>() - total).abs() < 1e-12);
        // Node 11 counts once: fragment 1 holds nodes 8..=14.
        assert_eq!(t[1].mass, (9..=15).sum::<i32>() as f64);
        for d in 0..3 {
            let p: f64 = mass.iter().zip(&velocity).map(|(m, v)| m * v[d]).sum();
            let q: f64 = t.iter().map(|f| f.mass * f.velocity[d]).sum();
            assert!(
                (p - q).abs() < 1e-9 * p.abs().max(1.0),
                "momentum {d}: {p} vs {q}"
            );
        }
        let k: f64 = (0..15)
            .map(|i| 0.5 * mass[i] * velocity[i].iter().map(|v| v * v).sum::<f64>())
            .sum();
        assert!((t.iter().map(|f| f.kinetic).sum::<f64>() - k).abs() < 1e-9 * k);
        // A sphere's volume gives its diameter back.
        assert!((t[0].size - (6.0 * 3.0 / std::f64::consts::PI).cbrt()).abs() < 1e-15);
        let csv = csv(&t);
        assert_eq!(csv.lines().count(), 3);
        assert!(csv.starts_with("id,tets,volume_mm3,mass_t,"));
    }
}
