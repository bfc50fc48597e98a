//! Fuzz target: the Gmsh MSH reader never panics, and whatever it accepts
//! is a valid mesh on which full cohesive insertion succeeds with
//! (4 N_tet - N_boundary) / 2 elements.
//!
//! Run: `cargo +nightly fuzz run gmsh_reader fuzz/corpus/gmsh_reader`.

#![no_main]

use std::path::Path;

use hfdem::gmsh::parse_msh;
use hfdem::insertion::{Region, insert};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(g) = parse_msh(data, Path::new("fuzz.msh")) {
        g.mesh.validate().expect("accepted mesh must validate");
        let nb = g.mesh.boundary_faces().expect("boundary faces").len();
        let c = insert(&g.mesh, &Region::All).expect("insertion of an accepted mesh");
        assert_eq!(c.cohesive.len(), (4 * g.mesh.tets.len() - nb) / 2);
    }
});
