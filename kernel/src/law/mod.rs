//! The cohesive traction-separation law, Eqs. (1)-(6) of the paper, with the
//! corrections of docs/theory.md (#cohesive-law-eqs-1-6, #eq-2-energy-consistent-softening).
//!
//! A point of a cohesive facet carries a local opening `delta = (d1, d2, d3)`
//! (normal, shear 1, shear 2) and returns the traction
//! `t = (1 - D) K delta` (Eq. 1), except that a closing normal opening
//! (`d1 < 0`) carries the undamaged penalty contact traction `K1 d1` and never
//! damages. Damage `D` is irreversible: it is a function of the largest
//! effective opening reached, `delta_max`, and never decreases.
//!
//! Every facet has its own normal strength `s` (drawn from Eq. 8); its shear
//! strength is `s tau_0/sigma_0`, the penalty stiffnesses and fracture
//! energies are the law's. The final opening of each facet therefore follows
//! from its own strength.
//!
//! The law's parts: [`LawParams`] and their errors (`params`), the point
//! state and update types (`state`), the validated [`CohesiveLaw`] and its
//! derived constants (`construction`), the mixed-mode onset and final
//! openings of Eqs. (3)-(5) (`mixed_mode`), the damage of Eq. (2) and its
//! softening envelope (`softening`), the point update of Eqs. (1)-(6)
//! (`update`), the energies (`energy`) and the stable step a point allows
//! (`stable_step`).

mod construction;
mod energy;
mod mixed_mode;
mod params;
mod softening;
mod stable_step;
mod state;
mod update;

#[cfg(test)]
mod friction_tests;
#[cfg(test)]
mod scaled_tests;
#[cfg(test)]
mod tests;

use mixed_mode::Criterion;
pub use params::{LawError, LawParams, MIN_MODE_RATIO, MIN_SOFTENING, MIN_STRENGTH_FRACTION, MixedMode};
pub use softening::Softening;
pub use state::{CohesiveState, Opening, PointStatus, Traction, Update};

/// A validated cohesive law. Construct with [`CohesiveLaw::new`]; after
/// that every method is infallible and panic-free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CohesiveLaw<T> {
    params: LawParams<T>,
    softening: Softening,
    criterion: Criterion<T>,
    inv_k1: T,
    /// (tau_0/sigma_0) / K2: shear onset opening per unit normal strength.
    shear_onset_per_strength: T,
    k1_over_g1: T,
    k2_over_gs: T,
    strength_limit: T,
    min_strength: T,
    /// mu of the pressure-dependent shear onset (0: the paper's law), see
    /// [`CohesiveLaw::with_shear_friction`].
    shear_friction: T,
}
