//! Goal: a bad or malformed mesh file gives an error that names the line or
//! the element, and never a panic (issue 3).
//!
//! Geometry: small hand-written MSH 2.2 files around two tets sharing a face
//! (nodes (0,0,0), (1,0,0), (0,1,0), (0,0,1), (1,1,1)), and the gmsh-made
//! fixtures truncated at every byte or with bytes garbled.
//! Expected: inverted tets are reoriented and counted; flat tets, duplicate
//! node tags, coincident nodes, dangling nodes, undefined node references,
//! a facet shared by three tets, unsupported versions, binary files and
//! truncation are errors with the stated reason; no input panics.

use std::path::Path;

use hfdem::gmsh::parse_msh;

const NODES: &str = "1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n";

fn v22(nodes: &str, elements: &[&str]) -> String {
    format!(
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n{}\n{nodes}$EndNodes\n$Elements\n{}\n{}\n$EndElements\n",
        nodes.lines().count(),
        elements.len(),
        elements.join("\n")
    )
}

fn err(text: &str) -> String {
    match parse_msh(text.as_bytes(), Path::new("bad.msh")) {
        Ok(_) => panic!("parsed:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn good_two_tets_parse() {
    let g = parse_msh(
        v22(NODES, &["1 4 2 1 1 1 2 3 4", "2 4 2 1 1 5 4 3 2"]).as_bytes(),
        Path::new("ok.msh"),
    )
    .unwrap();
    assert_eq!(g.mesh.tets.len(), 2);
    assert_eq!(g.report.reoriented, 0);
}

#[test]
fn inverted_tet_is_reoriented_and_counted() {
    let g = parse_msh(
        v22(NODES, &["1 4 2 1 1 2 1 3 4", "2 4 2 1 1 5 4 3 2"]).as_bytes(),
        Path::new("inv.msh"),
    )
    .unwrap();
    assert_eq!(g.report.reoriented, 1);
    g.mesh.validate().unwrap();
    assert!((g.mesh.volume() - (1.0 / 6.0 + 1.0 / 3.0)).abs() < 1e-12);
}

#[test]
fn zero_volume_tet_fails_naming_the_element() {
    let nodes = "1 0 0 0\n2 1 0 0\n3 0 1 0\n4 1 1 0\n5 0 0 1\n";
    let e = err(&v22(nodes, &["1 4 2 1 1 1 2 3 5", "17 4 2 1 1 1 2 3 4"]));
    assert!(e.contains("element 17") && e.contains("zero volume"), "{e}");
    assert!(e.contains("bad.msh:"), "{e}");
}

#[test]
fn node_errors_fail() {
    let e = err(&v22(
        "1 0 0 0\n2 1 0 0\n2 0 1 0\n4 0 0 1\n",
        &["1 4 2 1 1 1 2 3 4"],
    ));
    assert!(e.contains("duplicate node tag 2"), "{e}");
    // Nodes 2 and 6 coincide.
    let nodes = "1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n6 1 0 0\n";
    let e = err(&v22(nodes, &["1 4 2 1 1 1 2 3 4", "2 4 2 1 1 1 6 4 3"]));
    assert!(e.contains("duplicate nodes 2 and 6"), "{e}");
    let e = err(&v22(&format!("{NODES}9 3 3 3\n"), &["1 4 2 1 1 1 2 3 4"]));
    assert!(e.contains("dangling node"), "{e}");
    let e = err(&v22(NODES, &["1 4 2 1 1 1 2 3 8"]));
    assert!(e.contains("undefined node 8") && e.contains(":14:"), "{e}");
}

#[test]
fn facet_shared_by_three_tets_fails() {
    let nodes = format!("{NODES}6 1 1 2\n");
    let e = err(&v22(
        &nodes,
        &["1 4 2 1 1 1 2 3 4", "2 4 2 1 1 5 4 3 2", "3 4 2 1 1 6 4 3 2"],
    ));
    assert!(e.contains("non-manifold") || e.contains("same side"), "{e}");
}

#[test]
fn format_errors_fail() {
    let e = err("$MeshFormat\n3.0 0 8\n$EndMeshFormat\n");
    assert!(e.contains("unsupported MSH version"), "{e}");
    let e = err("$MeshFormat\n4.1 1 8\n$EndMeshFormat\n");
    assert!(e.contains("binary"), "{e}");
    let e = err("");
    assert!(e.contains("empty"), "{e}");
    let e = err("$Nodes\n");
    assert!(e.contains("$MeshFormat"), "{e}");
    let e = err(&v22(NODES, &["1 2 2 1 1 1 2 3"]));
    assert!(e.contains("no linear tetrahedra"), "{e}");
    let e = err(&v22(NODES, &["1 4 2 1 1 1 2 3"]));
    assert!(e.contains("has 3 nodes, expected 4"), "{e}");
    let e = err(&v22(
        "1 0 0 nan\n2 1 0 0\n3 0 1 0\n4 0 0 1\n",
        &["1 4 2 1 1 1 2 3 4"],
    ));
    assert!(e.contains("not finite"), "{e}");
}

fn fixture(name: &str) -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures").join(name)).unwrap()
}

#[test]
fn truncated_fixtures_fail_at_every_byte() {
    for name in ["box_v22.msh", "box_v41.msh"] {
        let bytes = fixture(name);
        // Whole file (with or without its last newline) parses.
        assert!(parse_msh(&bytes, Path::new(name)).is_ok());
        for cut in 0..bytes.len() - 1 {
            let r = std::panic::catch_unwind(|| parse_msh(&bytes[..cut], Path::new(name)));
            let r = r.unwrap_or_else(|_| panic!("{name}: panic when cut at byte {cut}"));
            assert!(r.is_err(), "{name} cut at byte {cut} parsed");
        }
    }
}

#[test]
fn garbled_fixtures_never_panic() {
    let bytes = fixture("box_v41.msh");
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let alphabet = b"0123456789 -.\n$eE+xX\xff";
    let mut ok = 0;
    for _ in 0..400 {
        let mut b = bytes.clone();
        for _ in 0..1 + next() % 4 {
            let at = (next() % b.len() as u64) as usize;
            match next() % 3 {
                0 => b[at] = alphabet[(next() % alphabet.len() as u64) as usize],
                1 => {
                    b.remove(at);
                }
                _ => b.insert(at, alphabet[(next() % alphabet.len() as u64) as usize]),
            }
        }
        let r = std::panic::catch_unwind(|| parse_msh(&b, Path::new("garbled.msh")));
        let r = r.expect("the reader panicked on garbled input");
        if let Ok(g) = r {
            // Whatever parses is a usable mesh.
            g.mesh.validate().unwrap();
            ok += 1;
        }
    }
    assert!(ok < 400, "no mutation was ever detected");
}

#[test]
fn fuzz_corpus_replays() {
    // The invariant of `fuzz/fuzz_targets/gmsh_reader.rs`, on its corpus.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/gmsh_reader");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 3, "corpus {}", dir.display());
    for f in files {
        let data = std::fs::read(&f).unwrap();
        if let Ok(g) = parse_msh(&data, &f) {
            g.mesh.validate().unwrap();
            let nb = g.mesh.boundary_faces().unwrap().len();
            let c = hfdem::insertion::insert(&g.mesh, &hfdem::insertion::Region::All).unwrap();
            assert_eq!(
                c.cohesive.len(),
                (4 * g.mesh.tets.len() - nb) / 2,
                "{}",
                f.display()
            );
        }
    }
}
