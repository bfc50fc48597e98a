//! The C ABI of the cohesive law (feature `capi`), for host codes in C, C++
//! and Fortran. The header `kernel/include/hfdem.h` is generated from this
//! module (this file and the modules it declares) by cbindgen; the
//! staticlib and cdylib are built by the `hfdem-capi` package
//! (`kernel/capi`).
//!
//! The design follows MFront's generic interface (MGIS):
//!
//! - [`hfdem_law_init_f64`] validates a flat property array once and fills a
//!   caller-owned [`HfdemLawF64`] (plain data: nothing is allocated, so there
//!   is nothing to free and the struct may live on the stack, in a Fortran
//!   derived type or in a host's material table). Errors come back as a
//!   status and a NUL-terminated message in a caller buffer.
//! - [`hfdem_integrate_f64`] integrates a block of `nblock` points, Eqs.
//!   (1)-(6): strengths and openings in, start-of-step state in, end-of-step
//!   state out (kept apart, though they may be the same array), tractions
//!   out, and optional per-point outputs. Every array is described by a
//!   pointer and strides in elements, so that point-fastest (Abaqus VUMAT,
//!   Fortran `a(nblock, ncomp)`) and component-fastest (VUINTER, C arrays of
//!   structs) layouts both work without copies.
//! - Status codes: [`HFDEM_FAILED`] (-1), [`HFDEM_UNRELIABLE`] (0),
//!   [`HFDEM_OK`] (1).
//!
//! Property order (`props`, [`HFDEM_NPROPS`] = 8 values): K1 (N/mm^3),
//! K2 = K3 (N/mm^3), sigma_0 (MPa), tau_0 (MPa), G1c (N/mm), G_shear_c
//! (N/mm), the exponent of the mixed-mode criterion (gamma of the Eq. 5
//! power law, >= 1, or eta of Benzeggagh-Kenane, > 0), law options (0 =
//! energy-consistent linear softening and the power law, 1 = Eq. 2 as
//! printed and the power law, 2 = linear and Benzeggagh-Kenane, 3 = Eq. 2
//! as printed and Benzeggagh-Kenane: bit 0 the softening, bit 1 the
//! criterion).
//!
//! State per point ([`HFDEM_NSTATEV`] = 3): 0 largest effective opening
//! delta_max (mm), 1 damage D, 2 dissipated energy per unit area (N/mm).
//!
//! No function writes outside the arrays that the caller describes: the
//! extent of every array is computed from `nblock` and its strides (with
//! overflow checks) before any memory is touched, and nothing at all is
//! written when a call fails.
//!
//! The module's parts: the caller-owned C structs (`c_types`), the exported
//! functions (`entry_points`), and behind them the property checks
//! (`props`), the error message writer (`message`), the checked strided
//! arrays of a block (`strided`) and the integration of a block
//! (`integrate`); the Eq. (8) strengths of facets (`strengths`) and the
//! six-node facet element (`facet`).
#![allow(unsafe_code)]

mod c_types;
mod entry_points;
mod facet;
mod integrate;
mod message;
mod props;
mod strengths;
mod strided;

pub use c_types::{
    HfdemBlockF32, HfdemBlockF64, HfdemInF32, HfdemInF64, HfdemLawF32, HfdemLawF64, HfdemOutF32, HfdemOutF64,
    HfdemOutI32, HfdemReport,
};
pub use entry_points::{
    hfdem_error_message, hfdem_integrate_f32, hfdem_integrate_f64, hfdem_law_init_f32, hfdem_law_init_f64,
    hfdem_nprops, hfdem_nstatev, hfdem_stable_step_f32, hfdem_stable_step_f64, hfdem_strength_limit_f32,
    hfdem_strength_limit_f64, hfdem_version,
};
pub use facet::{
    HFDEM_RULE_GAUSS, HFDEM_RULE_NODAL, HfdemFacetInF32, HfdemFacetInF64, HfdemFacetOutF32, HfdemFacetOutF64,
    hfdem_facet_f32, hfdem_facet_f64,
};
pub use strengths::hfdem_facet_strengths;

/// Status: the call failed; nothing was written except the error message.
pub const HFDEM_FAILED: i32 = -1;
/// Status: some points were rejected (non-finite opening, or a strength
/// outside `(0, strength_limit]`): their state was kept and their traction
/// set to zero; every other point was integrated.
pub const HFDEM_UNRELIABLE: i32 = 0;
/// Status: success.
pub const HFDEM_OK: i32 = 1;

/// Number of material properties expected by `hfdem_law_init_*`.
pub const HFDEM_NPROPS: i32 = 8;
/// Number of state variables per point.
pub const HFDEM_NSTATEV: i32 = 3;
/// Number of Eq. (8) parameters of [`hfdem_facet_strengths`]: m0,
/// sigma_0 (MPa), A0 (mm^2), m_a.
pub const HFDEM_NWEIBULL: i32 = 4;
/// Number of opening (and traction) components per point: normal, shear 1,
/// shear 2.
pub const HFDEM_NCOMP: i32 = 3;
/// Value of `tag` in a law filled by `hfdem_law_init_*`.
pub const HFDEM_LAW_TAG: u32 = 0x4846_444d;

/// Error code in [`HfdemReport::error`]: none.
pub const HFDEM_ERROR_NONE: i32 = 0;
/// Error code: the law pointer is null.
pub const HFDEM_ERROR_NULL_LAW: i32 = 1;
/// Error code: the law was not filled by `hfdem_law_init_*` (wrong tag).
pub const HFDEM_ERROR_UNINITIALIZED_LAW: i32 = 2;
/// Error code: the law's properties no longer validate (modified by the
/// caller after `hfdem_law_init_*`).
pub const HFDEM_ERROR_INVALID_LAW: i32 = 3;
/// Error code: the block pointer is null.
pub const HFDEM_ERROR_NULL_BLOCK: i32 = 4;
/// Error code: a required array is null while `nblock > 0`.
pub const HFDEM_ERROR_NULL_ARRAY: i32 = 5;
/// Error code: the extent of an array (from `nblock` and its strides)
/// overflows the address space.
pub const HFDEM_ERROR_STRIDE_OVERFLOW: i32 = 6;
/// Error code: an array pointer is not aligned for its element type.
pub const HFDEM_ERROR_MISALIGNED: i32 = 7;
