//! The data of one cohesive point: its opening, traction and history, and
//! the outcome of an update.

use crate::real::Real;

// For the doc links.
#[cfg(doc)]
use super::{CohesiveLaw, MIN_STRENGTH_FRACTION};

/// Local opening of a cohesive point (mm): normal, shear 1, shear 2.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct Opening<T> {
    /// delta_1, positive when the faces separate.
    pub normal: T,
    /// delta_2.
    pub shear1: T,
    /// delta_3.
    pub shear2: T,
}

/// Local traction of a cohesive point (MPa): normal, shear 1, shear 2.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct Traction<T> {
    /// sigma_1.
    pub normal: T,
    /// tau_1.
    pub shear1: T,
    /// tau_2.
    pub shear2: T,
}

/// History of a cohesive point. `Default` is the virgin state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct CohesiveState<T> {
    /// Largest effective opening reached, delta_max (mm).
    pub max_opening: T,
    /// Damage D in [0, 1]; 1 means failed.
    pub damage: T,
    /// Energy dissipated per unit area (N/mm).
    pub dissipated: T,
}

impl<T: Real> CohesiveState<T> {
    /// True once the point has failed (D = 1).
    #[inline]
    pub fn is_failed(&self) -> bool {
        self.damage >= T::ONE
    }
}

/// Outcome of one point update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum PointStatus {
    /// Integrated.
    Ok = 0,
    /// The opening was NaN or infinite: state kept, zero traction returned.
    NonFinite = 1,
    /// The point's strength was not admissible (see
    /// [`CohesiveLaw::admits`]): NaN, below [`MIN_STRENGTH_FRACTION`] of
    /// the limit, or so high that the law would snap back
    /// (`strength > strength_limit()`): state kept, zero traction returned.
    InvalidStrength = 2,
}

/// Result of [`CohesiveLaw::update`]: the new state and traction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update<T> {
    /// Traction at the new opening (MPa).
    pub traction: Traction<T>,
    /// State after the step.
    pub state: CohesiveState<T>,
    /// Whether the point was integrated.
    pub status: PointStatus,
}

impl<T: Real> Update<T> {
    /// The input check both laws make before integrating a point: a
    /// non-finite opening, then a strength the law does not admit
    /// (`admitted`), leave `old` unchanged with zero traction and the
    /// status saying why; `None` for valid input.
    #[inline(always)]
    pub(crate) fn rejected(old: &CohesiveState<T>, opening: &Opening<T>, admitted: bool) -> Option<Self> {
        let finite = opening.normal.is_finite() && opening.shear1.is_finite() && opening.shear2.is_finite();
        let status = if !finite {
            PointStatus::NonFinite
        } else if !admitted {
            PointStatus::InvalidStrength
        } else {
            return None;
        };
        Some(Update {
            traction: Traction::default(),
            state: *old,
            status,
        })
    }
}
