//! Fragments: connected groups of tets, joined through the cohesive
//! elements that have not failed and through shared nodes (facets without
//! a cohesive element).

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
}
