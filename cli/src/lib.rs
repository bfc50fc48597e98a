//! hfdem: hybrid finite-discrete element simulation of brittle fracture.
//!
//! Data flows through the modules in the order of the physics:
//! scene -> mesh -> insertion -> strengths -> explicit loop -> outputs/studies.
//! The cohesive point law itself lives in the `hfdem-kernel` crate.

#![deny(unsafe_code)]

pub mod allocator;
pub mod bench_command;
pub mod checkpoint;
pub mod disjoint_sets;
pub mod disk_stress;
pub mod drive;
pub mod error;
pub mod flaws;
pub mod fragmentation;
pub mod fragments;
pub mod gmsh;
pub mod insertion;
pub mod mesh;
pub mod mesh_command;
pub mod output;
pub mod run;
pub mod run_command;
pub mod scaled_penalty;
pub mod scene;
pub mod solver;
pub mod strength;
pub mod strength_stats;
pub mod strengths_command;
pub mod study;
pub mod study_command;
pub mod vtu;

pub use error::Error;
