//! Reader for Gmsh MSH files, formats 4.1 and 2.2 (also 2.0/2.1), ASCII.
//!
//! Linear tetrahedra (element type 4) become the [`TetMesh`]; every other
//! element type is skipped and counted. The physical group of each tet is
//! kept as its tag (MSH 4.1: the first physical tag of its volume entity in
//! `$Entities`; MSH 2.2: the element's first tag), 0 if it has none.
//! Inverted tets are reoriented (swapping their first two nodes) and counted;
//! flat tets, duplicate node tags, coincident nodes, nodes used by no element
//! (dangling), unknown node references, facets shared by more than two tets,
//! unsupported versions or binary files and truncated or garbled input are
//! errors that name the line or the element. Nodes used only by skipped
//! elements are dropped and counted. The reader never panics, whatever the
//! input (it is fuzzed: `fuzz/fuzz_targets/gmsh_reader.rs`).
//!
//! One file per part: `reader.rs` (the section loop), `lexer.rs` (tokens
//! and line-numbered errors), `parser.rs` (what is collected, the node and
//! element records), `msh41.rs` and `msh22.rs` (each format's sections) and
//! `conversion.rs` (the checks and the [`TetMesh`]).

mod conversion;
mod lexer;
mod msh22;
mod msh41;
mod parser;
mod reader;

use std::collections::BTreeMap;

use serde::Serialize;

pub use reader::{parse_msh, read_msh};

use crate::mesh::TetMesh;

/// What the reader did besides building the mesh.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ReadReport {
    /// The `$MeshFormat` version, e.g. "4.1".
    pub version: String,
    /// Skipped (non-tet) elements: count per Gmsh element type.
    pub skipped: BTreeMap<u32, usize>,
    /// Inverted tets that were reoriented.
    pub reoriented: usize,
    /// Nodes used only by skipped elements, dropped from the mesh.
    pub dropped_nodes: usize,
    /// `$PhysicalNames`: (dimension, tag, name).
    pub physical_names: Vec<(i32, i32, String)>,
    /// The file's element tag of each tet, in mesh order.
    pub element_tags: Vec<u64>,
    /// The file's node tag of each mesh node.
    pub node_tags: Vec<u64>,
}

impl ReadReport {
    /// Total number of skipped elements.
    pub fn skipped_total(&self) -> usize {
        self.skipped.values().sum()
    }
}

/// A mesh read from a Gmsh file.
#[derive(Debug, Clone, PartialEq)]
pub struct GmshMesh {
    /// The tetrahedra, validated.
    pub mesh: TetMesh,
    /// What was skipped, dropped or reoriented.
    pub report: ReadReport,
}
