//! Goal: the box mesher's meshes are valid, deterministic, fill the box
//! exactly, and the unstructured one is not a cube split in disguise.
//!
//! Geometry: boxes of a few mm with h = 0.1..0.3 mm, both methods.
//! Expected (exact, from the geometry): volume lx ly lz; boundary faces lie on
//! the six box planes and their areas add up to 2 (lx ly + ly lz + lz lx);
//! structured: 6 n_x n_y n_z tets whose facet normals take at most 13
//! directions (the Kuhn split's planes); unstructured: hundreds of distinct
//! facet directions, same mesh for the same seed, another for another seed.

use hfdem::mesh::{BoxMethod, BoxSpec, TetMesh, box_mesh, triangle_area_normal};

fn spec(h: f64, seed: u64, method: BoxMethod) -> BoxSpec {
    BoxSpec {
        lx: 1.2,
        ly: 0.5,
        lz: 0.9,
        h,
        seed,
        method,
    }
}

fn boundary_area(m: &TetMesh, dims: [f64; 3]) -> f64 {
    let mut total = 0.0;
    for f in m.boundary_faces().unwrap() {
        let p = f.nodes.map(|v| m.nodes[v as usize]);
        let (a, n) = triangle_area_normal(p[0], p[1], p[2]);
        // On one of the six planes, with the outward normal.
        let on = (0..3).any(|ax| {
            let lo = p.iter().all(|q| q[ax] == 0.0) && n[ax] < -0.999_999;
            let hi = p.iter().all(|q| q[ax] == dims[ax]) && n[ax] > 0.999_999;
            lo || hi
        });
        assert!(on, "boundary face {:?} not on a box face (normal {n:?})", f.nodes);
        total += a;
    }
    total
}

/// Number of distinct facet normal directions (up to sign, to 1e-6).
fn directions(m: &TetMesh) -> usize {
    let mut dirs: Vec<[i64; 3]> = Vec::new();
    for t in 0..m.tets.len() {
        let p = m.tet_points(t);
        for f in hfdem::mesh::FACE_NODES {
            let (_, mut n) = triangle_area_normal(p[f[0]], p[f[1]], p[f[2]]);
            let s = n.iter().find(|x| x.abs() > 1e-9).copied().unwrap_or(1.0).signum();
            n = n.map(|x| x * s);
            dirs.push(n.map(|x| (x * 1e6).round() as i64));
        }
    }
    dirs.sort_unstable();
    dirs.dedup();
    dirs.len()
}

#[test]
fn unstructured_box_is_valid_and_exact() {
    let dims = [1.2, 0.5, 0.9];
    let m = box_mesh(&spec(0.15, 5, BoxMethod::Unstructured)).unwrap();
    m.validate().unwrap();
    let s = m.stats();
    assert!((s.volume - 0.54).abs() < 1e-12, "{}", s.volume);
    let area = boundary_area(&m, dims);
    assert!((area - 2.0 * (0.6 + 0.45 + 1.08)).abs() < 1e-12, "{area}");
    assert!(s.min_dihedral_deg >= 15.0, "{}", s.min_dihedral_deg);
    assert!(directions(&m) > 500, "{} directions", directions(&m));
    // Euler-type consistency: every interior facet counted once per side.
    assert_eq!(4 * s.tets, 2 * s.interior_facets + s.boundary_facets);
}

#[test]
fn unstructured_box_is_deterministic() {
    let a = box_mesh(&spec(0.2, 9, BoxMethod::Unstructured)).unwrap();
    let b = box_mesh(&spec(0.2, 9, BoxMethod::Unstructured)).unwrap();
    let c = box_mesh(&spec(0.2, 10, BoxMethod::Unstructured)).unwrap();
    assert_eq!(a, b);
    assert_ne!(a.nodes, c.nodes);
}

#[test]
fn structured_box_is_a_kuhn_split() {
    let dims = [1.2, 0.5, 0.9];
    let m = box_mesh(&spec(0.1, 0, BoxMethod::Structured)).unwrap();
    m.validate().unwrap();
    assert_eq!(m.tets.len(), 6 * 12 * 5 * 9);
    assert_eq!(m.nodes.len(), 13 * 6 * 10);
    let area = boundary_area(&m, dims);
    assert!((area - 2.0 * (0.6 + 0.45 + 1.08)).abs() < 1e-12, "{area}");
    assert!(directions(&m) <= 13, "{} directions", directions(&m));
    assert!((m.volume() - 0.54).abs() < 1e-12);
}

#[test]
fn box_mesh_rejects_bad_specs() {
    for bad in [f64::NAN, 0.0, -1.0, f64::INFINITY] {
        assert!(box_mesh(&spec(bad, 0, BoxMethod::Unstructured)).is_err());
    }
    // Far too many points: refused, not attempted.
    let e = box_mesh(&spec(1e-4, 0, BoxMethod::Unstructured)).unwrap_err();
    assert!(e.to_string().contains("lattice points"), "{e}");
}
