//! Goal: the built-in box mesher reproduces the four meshes of the paper's
//! Table 2 (`hfdem mesh --case 1..4`).
//!
//! Geometry: the specimen 1.5 x 0.5 x 2.5 mm, unstructured mesher, h from
//! `paper_case` (0.33, 0.186, 0.13, 0.096 mm).
//! Expected: the average interior facet area is 0.038, 0.01268, 0.00611,
//! 0.00336 mm^2 (Table 2, `tests/fixtures/table2_mesh.json`) within 5 % for
//! several seeds; the box volume is exact; every tet has all dihedral angles
//! above the sliver threshold (15 degrees) and below 165 degrees, so none
//! is a sliver or a cap (radius ratio above 0.15).

use hfdem::mesh::{PAPER_CASES, box_mesh, paper_case};
use serde::Deserialize;

#[derive(Deserialize)]
struct Case {
    case: u8,
    paper_h: f64,
    mean_facet_area: f64,
}

#[derive(Deserialize)]
struct Table2 {
    tolerance: f64,
    cases: Vec<Case>,
}

fn table2() -> Table2 {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/table2_mesh.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn table2_facet_areas_within_5_percent() {
    let t = table2();
    assert_eq!(t.cases.len(), 4);
    for c in &t.cases {
        let entry = PAPER_CASES.iter().find(|p| p.case == c.case).unwrap();
        assert_eq!(entry.mean_facet_area, c.mean_facet_area);
        assert_eq!(entry.paper_h, c.paper_h);
        // The big case once, the small ones for three seeds.
        let seeds: &[u64] = if c.case == 4 { &[0] } else { &[0, 1, 2] };
        for &seed in seeds {
            let spec = paper_case(c.case, seed).unwrap();
            assert_eq!((spec.lx, spec.ly, spec.lz), (1.5, 0.5, 2.5));
            let m = box_mesh(&spec).unwrap();
            let s = m.stats();
            let err = s.mean_facet_area / c.mean_facet_area - 1.0;
            assert!(
                err.abs() <= t.tolerance,
                "case {} seed {seed}: mean facet area {} vs {} ({:+.1} %)",
                c.case,
                s.mean_facet_area,
                c.mean_facet_area,
                100.0 * err
            );
            assert!((s.volume - 1.875).abs() < 1e-9, "volume {}", s.volume);
            assert!(
                s.min_dihedral_deg >= 15.0,
                "case {}: min dihedral {}",
                c.case,
                s.min_dihedral_deg
            );
            assert!(
                s.max_dihedral_deg < 165.0,
                "case {}: max dihedral {}",
                c.case,
                s.max_dihedral_deg
            );
            assert!(
                s.min_radius_ratio > 0.15,
                "case {}: min radius ratio {}",
                c.case,
                s.min_radius_ratio
            );
        }
    }
}

#[test]
fn table2_case4_size_matches_issue() {
    // Issue 3: the h = 0.075 mm case has "order of 20k tets, 40k cohesive".
    let m = box_mesh(&paper_case(4, 0).unwrap()).unwrap();
    let s = m.stats();
    assert!((15_000..35_000).contains(&s.tets), "{} tets", s.tets);
    assert!(
        (30_000..70_000).contains(&s.interior_facets),
        "{} facets",
        s.interior_facets
    );
}
