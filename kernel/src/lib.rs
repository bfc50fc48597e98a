//! hfdem-kernel: the cohesive material routine of hfdem, embeddable in any
//! finite element code.
//!
//! - [`CohesiveLaw`]: the traction-separation law of Eqs. (1)-(6) of the
//!   paper (Zhou et al., Modelling 4(1) 2023), energy-consistent linear
//!   softening by default, mixed-mode onset (Eqs. 3-4) and Camanho-Davila
//!   energy criterion (Eq. 5), or the Benzeggagh-Kenane criterion
//!   ([`MixedMode`]).
//! - [`ExtrinsicLaw`]: the extrinsic law of docs/theory.md#extrinsic-law
//!   for facets inserted when their traction reaches their strength:
//!   no elastic branch, Camacho-Ortiz effective opening, power-law mixed
//!   toughness, and the matching insertion criterion.
//! - [`element::facet`]: the six-node cohesive facet (COH3D6-like) around
//!   the law: node positions in, node forces, tractions, states, energies
//!   and the stable-step stiffness out, nodal or Gauss rule.
//! - [`integrate_block`]: the batch entry point over `nblock` points
//!   ([`integrate_block_scaled`] with a penalty scale per point).
//! - [`Weibull`]: facet strengths of Eq. (8), sampled by inverse transform
//!   from any `rand_core` generator or from per-facet positions of a seeded
//!   ChaCha12 stream.
//!
//! `#![no_std]`, no allocation, no panics after construction; generic over
//! `f32` and `f64`. Units: mm, N, s, MPa, N/mm, N/mm^3.
//!
//! ```
//! use hfdem_kernel::{CohesiveLaw, CohesiveState, LawParams, Opening, Softening};
//! let law = CohesiveLaw::new(LawParams::PAPER, Softening::Linear)?;
//! let open = Opening { normal: 5e-5, shear1: 0.0, shear2: 0.0 };
//! let up = law.update(440.0, &CohesiveState::default(), &open);
//! assert!(up.state.damage > 0.0 && up.traction.normal < 440.0);
//! # Ok::<(), hfdem_kernel::LawError>(())
//! ```

#![no_std]
#![cfg_attr(not(feature = "capi"), forbid(unsafe_code))]
#![cfg_attr(feature = "capi", deny(unsafe_code))]
#![warn(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]

#[cfg(feature = "std")]
extern crate std;

pub mod block;
pub mod element;
pub mod extrinsic;
#[cfg(feature = "capi")]
pub mod ffi;
pub mod law;
pub mod real;
pub mod strength;

pub use block::{
    BlockError, BlockInput, BlockOutput, BlockReport, integrate_block, integrate_block_in_place,
    integrate_block_scaled,
};
pub use extrinsic::ExtrinsicLaw;
pub use law::{
    CohesiveLaw, CohesiveState, LawError, LawParams, MIN_MODE_RATIO, MIN_SOFTENING, MIN_STRENGTH_FRACTION,
    MixedMode, Opening, PointStatus, Softening, Traction, Update,
};
/// The `nalgebra` the element API is written in (re-exported so that a host
/// names the same version).
pub use nalgebra;
pub use real::Real;
pub use strength::{StrengthError, Weibull, WeibullParams};
