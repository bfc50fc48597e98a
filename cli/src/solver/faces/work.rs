//! What a part's passes of the face assembly share: the model's arrays
//! they read, the elements' states and slots they write, and what a pass
//! returns.

use hfdem_kernel::{CohesiveLaw, CohesiveState};

use crate::solver::layout::Energy;

/// A part's range of cohesive elements, mutable.
#[derive(Debug)]
pub struct ElementShare<'a, T> {
    /// Elements (model order).
    pub range: core::ops::Range<usize>,
    /// Point states.
    pub state: &'a mut [CohesiveState<T>],
    /// Elastic flags.
    pub elastic: &'a mut [bool],
    /// Node-force slots.
    pub forces: &'a mut [[T; 3]],
}

/// What the first pass reads of the whole model.
#[derive(Debug, Clone, Copy)]
pub struct Shared<'a, T> {
    /// Node displacements.
    pub u: &'a [[f64; 3]],
    /// Lamé constants.
    pub lambda: T,
    /// See `lambda`.
    pub mu: T,
    /// Point law.
    pub law: &'a CohesiveLaw<T>,
    /// Cohesive element data.
    pub cohesive: CohesiveData<'a, T>,
}

/// The read-only cohesive arrays.
#[derive(Debug, Clone, Copy)]
pub struct CohesiveData<'a, T> {
    /// Node ids.
    pub nodes: &'a [[u32; 6]],
    /// Reference positions.
    pub x0: &'a [[[T; 3]; 3]],
    /// Point weights.
    pub weight: &'a [T],
    /// Point strengths.
    pub strength: &'a [T],
    /// Fast-path limits.
    pub limit2: &'a [T],
    /// Penalty scales (empty: the law's).
    pub scale: &'a [T],
}

/// Result of a part's first pass.
#[derive(Debug, Clone, Copy, Default)]
pub struct PassResult {
    /// Energies (when asked for).
    pub energy: Energy,
    /// Points the kernel rejected.
    pub rejected: usize,
    /// Tets with a slow face.
    pub slow_tets: usize,
}
