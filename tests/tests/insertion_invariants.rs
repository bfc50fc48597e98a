//! Goal: cohesive insertion builds the HFDEM topology correctly (paper
//! Section 3; issue 3's invariants).
//!
//! Geometry: unstructured and structured box meshes of 1 x 0.6 x 0.8 mm,
//! h = 0.1..0.25 mm, full, none, slab and box insertion.
//! Expected (exact, from the topology):
//! - full insertion: cohesive count = (4 N_tet - N_boundary_faces) / 2, and
//!   4 N_tet split nodes, each used by exactly one tet corner;
//! - no insertion: no cohesive element and the original node count;
//! - region insertion: exactly the interior facets whose centroid is inside;
//! - every split node sits on its parent; each pair nodes_a[k], nodes_b[k]
//!   coincides and has the same parent; the right-hand normal of nodes_a is
//!   the stored unit normal, its area the stored area, and it points from A
//!   into B (towards B's fourth node); total volume is unchanged;
//! - tets keep their order, orientation and parent nodes.

use hfdem::insertion::{CohesiveMesh, Region, insert};
use hfdem::mesh::{BoxMethod, BoxSpec, FACE_NODES, TetMesh, box_mesh, triangle_area_normal};
use proptest::prelude::*;

fn mesh(h: f64, seed: u64, method: BoxMethod) -> TetMesh {
    box_mesh(&BoxSpec {
        lx: 1.0,
        ly: 0.6,
        lz: 0.8,
        h,
        seed,
        method,
    })
    .unwrap()
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The checks that hold for any region.
fn check_common(m: &TetMesh, c: &CohesiveMesh) {
    assert_eq!(c.tets.len(), m.tets.len());
    assert_eq!(c.tags, m.tags);
    assert_eq!(c.parent.len(), c.nodes.len());
    for (t, (ct, mt)) in c.tets.iter().zip(&m.tets).enumerate() {
        for l in 0..4 {
            assert_eq!(c.parent[ct[l] as usize], mt[l], "tet {t} corner {l}");
        }
    }
    for (i, p) in c.nodes.iter().enumerate() {
        assert_eq!(*p, m.nodes[c.parent[i] as usize], "split node {i} moved");
    }
    let v0 = m.volume();
    assert!((c.volume() - v0).abs() <= 1e-12 * v0);
    let mut prev = None;
    for (i, e) in c.cohesive.iter().enumerate() {
        assert!(e.tets[0] < e.tets[1], "element {i}");
        assert!(prev < Some((e.tets[0], e.faces[0])), "element {i} out of order");
        prev = Some((e.tets[0], e.faces[0]));
        let ta = c.tets[e.tets[0] as usize];
        let tb = c.tets[e.tets[1] as usize];
        assert_eq!(e.nodes_a, FACE_NODES[e.faces[0] as usize].map(|l| ta[l]));
        let mut fb = FACE_NODES[e.faces[1] as usize].map(|l| tb[l]);
        let mut nb = e.nodes_b;
        fb.sort_unstable();
        nb.sort_unstable();
        assert_eq!(fb, nb, "element {i}: nodes_b are not B's face {}", e.faces[1]);
        for k in 0..3 {
            let (a, b) = (e.nodes_a[k] as usize, e.nodes_b[k] as usize);
            assert_eq!(c.nodes[a], c.nodes[b], "element {i} pair {k}");
            assert_eq!(c.parent[a], c.parent[b], "element {i} pair {k}");
        }
        let [p0, p1, p2] = e.nodes_a.map(|v| c.nodes[v as usize]);
        let (area, n) = triangle_area_normal(p0, p1, p2);
        assert!((area - e.area).abs() <= 1e-15 && area > 0.0);
        assert!((0..3).all(|a| (n[a] - e.normal[a]).abs() < 1e-12));
        // B's node off the facet lies on the +normal side, A's on the - side.
        let b_off = c.nodes[tb[e.faces[1] as usize] as usize];
        let a_off = c.nodes[ta[e.faces[0] as usize] as usize];
        assert!(
            dot(sub(b_off, p0), e.normal) > 0.0,
            "element {i}: normal does not point into B"
        );
        assert!(dot(sub(a_off, p0), e.normal) < 0.0, "element {i}");
        // nodes_b read in B's own outward order is reversed w.r.t. nodes_a.
        let [q0, q1, q2] = e.nodes_b.map(|v| c.nodes[v as usize]);
        let (_, nb) = triangle_area_normal(q0, q1, q2);
        assert!(dot(nb, e.normal) > 0.999_999);
    }
}

#[test]
fn full_insertion_counts_and_pairing() {
    for method in [BoxMethod::Unstructured, BoxMethod::Structured] {
        let m = mesh(0.12, 4, method);
        let nb = m.boundary_faces().unwrap().len();
        let c = insert(&m, &Region::All).unwrap();
        check_common(&m, &c);
        assert_eq!(c.cohesive.len(), (4 * m.tets.len() - nb) / 2);
        assert_eq!(c.nodes.len(), 4 * m.tets.len());
        let mut uses = vec![0u32; c.nodes.len()];
        for t in &c.tets {
            for &v in t {
                uses[v as usize] += 1;
            }
        }
        assert!(uses.iter().all(|&u| u == 1), "a split node is shared or unused");
        // Split nodes numbered in order of first use by the tets.
        assert_eq!(c.tets[0], [0, 1, 2, 3]);
    }
}

#[test]
fn no_insertion_keeps_the_continuum() {
    let m = mesh(0.15, 2, BoxMethod::Unstructured);
    let c = insert(&m, &Region::None).unwrap();
    check_common(&m, &c);
    assert!(c.cohesive.is_empty());
    assert_eq!(c.nodes.len(), m.nodes.len());
}

#[test]
fn region_insertion_counts() {
    let m = mesh(0.1, 8, BoxMethod::Unstructured);
    let f = m.facets().unwrap();
    let cent = |a| {
        let p = m.face_nodes(a).map(|v| m.nodes[v as usize]);
        [0, 1, 2].map(|x| (p[0][x] + p[1][x] + p[2][x]) / 3.0)
    };
    let regions = [
        Region::Slab {
            axis: 2,
            lo: 0.35,
            hi: 0.45,
        },
        Region::Box {
            min: [0.2, 0.0, 0.2],
            max: [0.7, 0.6, 0.5],
        },
    ];
    for r in regions {
        let want = f.interior.iter().filter(|(a, _)| r.contains(cent(*a))).count();
        let c = insert(&m, &r).unwrap();
        check_common(&m, &c);
        assert!(want > 50, "region too small to test: {want}");
        assert_eq!(c.cohesive.len(), want, "{r:?}");
        assert!(c.cohesive.iter().all(|e| {
            let p = e.nodes_a.map(|v| c.nodes[v as usize]);
            r.contains([0, 1, 2].map(|x| (p[0][x] + p[1][x] + p[2][x]) / 3.0))
        }));
        // Fewer split nodes than full insertion, more than none.
        assert!(c.nodes.len() > m.nodes.len() && c.nodes.len() < 4 * m.tets.len());
    }
    // A slab crossing the whole section (a pre-crack plane) cuts the mesh:
    // nodes below and above are never shared by a tet of the other side.
    let c = insert(
        &m,
        &Region::Slab {
            axis: 2,
            lo: 0.0,
            hi: 0.8,
        },
    )
    .unwrap();
    assert_eq!(c.cohesive.len(), f.interior.len());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]
    #[test]
    fn insertion_invariants_hold_for_any_seed_and_slab(seed in 0u64..1000, lo in 0.0f64..0.8, w in 0.0f64..0.4, axis in 0usize..3) {
        let m = mesh(0.2, seed, BoxMethod::Unstructured);
        let c = insert(&m, &Region::Slab { axis, lo, hi: lo + w }).unwrap();
        check_common(&m, &c);
        let full = insert(&m, &Region::All).unwrap();
        prop_assert!(c.cohesive.len() <= full.cohesive.len());
    }
}
