//! Goal: meshes made by gmsh (the usual input in this field) read correctly
//! in MSH 4.1 and 2.2 ASCII, with physical groups kept as tags and other
//! element types skipped and counted.
//!
//! Geometry: `tests/fixtures/*.msh` (see its README): a 1 x 0.5 x 0.75 mm box
//! at size 0.3 mm, and a unit cube made of two volumes.
//! Expected (from the files, counted by gmsh): box 78 nodes, 184 tets, 22
//! boundary triangles of physical surface 3 skipped (MSH 4.1 and 2.2 agree
//! exactly), all tets tagged 7, volume 0.375 mm^3; without physical groups
//! the points, lines and triangles are skipped (8 + 36 + 148) and tags are
//! 0; the two-volume cube has tags 11 below z = 0.5 and 12 above, volume 1,
//! and full insertion gives (4 N_tet - N_boundary) / 2 cohesive elements.

use std::path::Path;

use hfdem::gmsh::read_msh;
use hfdem::insertion::{Region, insert};

fn fixture(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures").join(name)
}

#[test]
fn box_v41_and_v22_agree() {
    let a = read_msh(&fixture("box_v41.msh")).unwrap();
    let b = read_msh(&fixture("box_v22.msh")).unwrap();
    assert_eq!(a.report.version, "4.1");
    assert_eq!(b.report.version, "2.2");
    for g in [&a, &b] {
        assert_eq!(g.mesh.nodes.len(), 78);
        assert_eq!(g.mesh.tets.len(), 184);
        assert!(g.mesh.tags.iter().all(|&t| t == 7));
        assert_eq!(g.report.skipped.get(&2), Some(&22));
        assert_eq!(g.report.skipped_total(), 22);
        assert_eq!(g.report.reoriented, 0);
        assert!((g.mesh.volume() - 0.375).abs() < 1e-9);
        g.mesh.validate().unwrap();
        assert!(g.report.physical_names.contains(&(3, 7, "specimen".to_string())));
    }
    assert_eq!(a.mesh.tets, b.mesh.tets);
    assert_eq!(a.mesh.nodes, b.mesh.nodes);
}

#[test]
fn box_without_physical_groups() {
    let g = read_msh(&fixture("box_nophys_v41.msh")).unwrap();
    assert_eq!(g.mesh.tets.len(), 184);
    assert!(g.mesh.tags.iter().all(|&t| t == 0));
    assert_eq!(g.report.skipped.get(&15), Some(&8));
    assert_eq!(g.report.skipped.get(&1), Some(&36));
    assert_eq!(g.report.skipped.get(&2), Some(&148));
    // The 148 boundary triangles are exactly the mesh's boundary faces.
    assert_eq!(g.mesh.boundary_faces().unwrap().len(), 148);
}

#[test]
fn two_volumes_keep_their_tags() {
    let g = read_msh(&fixture("two_volumes_v41.msh")).unwrap();
    let m = &g.mesh;
    m.validate().unwrap();
    assert!((m.volume() - 1.0).abs() < 1e-9);
    let mut seen = [0usize; 2];
    for t in 0..m.tets.len() {
        let p = m.tet_points(t);
        let zc = p.iter().map(|q| q[2]).sum::<f64>() / 4.0;
        match m.tags[t] {
            11 => {
                assert!(zc < 0.5);
                seen[0] += 1;
            }
            12 => {
                assert!(zc > 0.5);
                seen[1] += 1;
            }
            other => panic!("tet {t} has tag {other}"),
        }
    }
    assert!(seen[0] > 10 && seen[1] > 10);
    let nb = m.boundary_faces().unwrap().len();
    let c = insert(m, &Region::All).unwrap();
    assert_eq!(c.cohesive.len(), (4 * m.tets.len() - nb) / 2);
}
