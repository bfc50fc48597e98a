//! The batch entry point: `nblock` points at once, the shape in which
//! Abaqus/Explicit (VUMAT, VUINTER), LS-DYNA and OpenRadioss call user
//! material routines. The caller owns every array; nothing is allocated.

use crate::law::{CohesiveLaw, CohesiveState, Opening, PointStatus, Traction};
use crate::real::Real;

/// Inputs of a block of points. All slices must have the same length.
#[derive(Debug, Clone, Copy)]
pub struct BlockInput<'a, T> {
    /// Normal strength of each point's facet (MPa), e.g. from Eq. (8).
    pub strength: &'a [T],
    /// Local opening of each point at the end of the step (mm).
    pub opening: &'a [Opening<T>],
    /// State at the start of the step (kept apart from the new one).
    pub old: &'a [CohesiveState<T>],
}

/// Outputs of a block of points. All slices must have the input's length.
#[derive(Debug)]
pub struct BlockOutput<'a, T> {
    /// State at the end of the step.
    pub new: &'a mut [CohesiveState<T>],
    /// Traction at the end of the step (MPa).
    pub traction: &'a mut [Traction<T>],
}

/// Why a block call was refused before any point was touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockError {
    /// The slices do not all have the same length.
    Length,
}

impl core::fmt::Display for BlockError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("block arrays differ in length")
    }
}

impl core::error::Error for BlockError {}

/// What happened to a block of points.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BlockReport {
    /// Points integrated.
    pub ok: usize,
    /// Points with a NaN or infinite opening (state kept, zero traction).
    pub non_finite: usize,
    /// Points whose strength is not admissible, e.g. so high that the law
    /// would snap back (state kept, zero traction).
    pub invalid_strength: usize,
    /// Points failed (D = 1) at the end of the step.
    pub failed: usize,
    /// Index of the first point that was not integrated, if any.
    pub first_rejected: Option<usize>,
}

impl BlockReport {
    #[inline(always)]
    fn record<T: Real>(&mut self, index: usize, status: PointStatus, state: &CohesiveState<T>) {
        match status {
            PointStatus::Ok => self.ok += 1,
            PointStatus::NonFinite => self.non_finite += 1,
            PointStatus::InvalidStrength => self.invalid_strength += 1,
        }
        if status != PointStatus::Ok && self.first_rejected.is_none() {
            self.first_rejected = Some(index);
        }
        self.failed += usize::from(state.is_failed());
    }

    /// True if every point was integrated.
    pub fn all_ok(&self) -> bool {
        self.first_rejected.is_none()
    }
}

/// Eqs. (1)-(6) over a block: point `i` goes from `input.old[i]` to
/// `output.new[i]` under `input.opening[i]` with strength
/// `input.strength[i]` (see [`CohesiveLaw::update`]).
pub fn integrate_block<T: Real>(
    law: &CohesiveLaw<T>,
    input: BlockInput<'_, T>,
    output: BlockOutput<'_, T>,
) -> Result<BlockReport, BlockError> {
    let n = input.strength.len();
    if input.opening.len() != n || input.old.len() != n || output.new.len() != n || output.traction.len() != n
    {
        return Err(BlockError::Length);
    }
    let mut report = BlockReport::default();
    let points = input.strength.iter().zip(input.opening).zip(input.old);
    let outs = output.new.iter_mut().zip(output.traction.iter_mut());
    for (i, (((strength, opening), old), (new, traction))) in points.zip(outs).enumerate() {
        let up = law.update(*strength, old, opening);
        *new = up.state;
        *traction = up.traction;
        report.record(i, up.status, new);
    }
    Ok(report)
}

/// Eqs. (1)-(6) over a block of points with size-scaled penalties: point
/// `i` is integrated with its penalties multiplied by `scale[i]` (see
/// [`CohesiveLaw::update_scaled`]); otherwise as [`integrate_block`].
pub fn integrate_block_scaled<T: Real>(
    law: &CohesiveLaw<T>,
    scale: &[T],
    input: BlockInput<'_, T>,
    output: BlockOutput<'_, T>,
) -> Result<BlockReport, BlockError> {
    let n = input.strength.len();
    if scale.len() != n
        || input.opening.len() != n
        || input.old.len() != n
        || output.new.len() != n
        || output.traction.len() != n
    {
        return Err(BlockError::Length);
    }
    let mut report = BlockReport::default();
    let points = input.strength.iter().zip(scale).zip(input.opening).zip(input.old);
    let outs = output.new.iter_mut().zip(output.traction.iter_mut());
    for (i, ((((strength, c), opening), old), (new, traction))) in points.zip(outs).enumerate() {
        let up = law.update_scaled(*strength, *c, old, opening);
        *new = up.state;
        *traction = up.traction;
        report.record(i, up.status, new);
    }
    Ok(report)
}

/// Like [`integrate_block`], updating `state` in place (for callers that do
/// not need the start-of-step state afterwards, such as an explicit loop).
pub fn integrate_block_in_place<T: Real>(
    law: &CohesiveLaw<T>,
    strength: &[T],
    opening: &[Opening<T>],
    state: &mut [CohesiveState<T>],
    traction: &mut [Traction<T>],
) -> Result<BlockReport, BlockError> {
    let n = strength.len();
    if opening.len() != n || state.len() != n || traction.len() != n {
        return Err(BlockError::Length);
    }
    let mut report = BlockReport::default();
    let points = strength.iter().zip(opening);
    let outs = state.iter_mut().zip(traction.iter_mut());
    for (i, ((strength, opening), (st, traction))) in points.zip(outs).enumerate() {
        let up = law.update(*strength, st, opening);
        *st = up.state;
        *traction = up.traction;
        report.record(i, up.status, st);
    }
    Ok(report)
}
