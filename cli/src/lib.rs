//! hfdem: hybrid finite-discrete element simulation of brittle fracture.
//!
//! Data flows through the modules in the order of the physics:
//! scene -> mesh -> insertion -> strengths -> explicit loop -> outputs/studies.
//! The cohesive point law itself lives in the `hfdem-kernel` crate.

pub mod error;
pub mod strengths_command;

pub use error::Error;
