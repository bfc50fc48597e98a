//! The scalar type of the explicit loop's element arithmetic.

use serde::{Deserialize, Serialize};

/// Scalar type of the explicit loop (`precision = "f64"` or `"f32"`).
///
/// With `F32`, everything the loop stores per element and per point is
/// f32, and so is the element arithmetic: tet gradients and volumes,
/// strains, stresses and tet node forces; cohesive reference positions,
/// weights, strengths, fast-path limits and kernel states (damage,
/// largest opening, dissipation); jumps, frames, openings, the point law
/// itself (`CohesiveLaw<f32>`) and tractions; the node force array.
///
/// Always f64: the node displacements and velocities (the accumulators
/// of the central-difference update: a step's increment `dt v`, about
/// 1e-9 mm on the default scene, is a few f32 units in the last place of
/// a top-face displacement of a few 1e-3 mm, and rounds the same way
/// every step: stored in f32, the default run's top-face strain drifted
/// by 1.1 % and its energy balance error grew from 0.08 % to 2.4 %), each
/// cohesive jump `u_B - u_A` and mid-surface position
/// (formed in f64, then rounded), masses, reference node positions, the
/// set-up (mesh, geometry, masses, strengths, time step, all built in
/// f64 and rounded once), and every sum over the model: top and bottom
/// reactions, strain, external work, energies (each element's energy is
/// computed in f32 and summed in f64).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// Double precision throughout (default).
    #[default]
    F64,
    /// Single-precision elements and forces, f64 node state and sums.
    F32,
}

impl Precision {
    /// The scene-file spelling: `"f64"` or `"f32"`.
    pub fn name(&self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }
}
