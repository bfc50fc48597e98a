//! The C structs of the ABI: the caller-owned law, the strided arrays, the
//! block of points and its report. Plain data, laid out as in the header.

// For the doc links.
#[cfg(doc)]
use super::{
    HFDEM_LAW_TAG, hfdem_integrate_f32, hfdem_integrate_f64, hfdem_law_init_f32, hfdem_law_init_f64,
};

/// A validated cohesive law in double precision, filled by
/// [`hfdem_law_init_f64`]. Plain data owned by the caller: copy it, keep it
/// anywhere, no free needed.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HfdemLawF64 {
    /// The eight properties as given (see the module documentation).
    pub props: [f64; 8],
    /// [`HFDEM_LAW_TAG`] once initialised.
    pub tag: u32,
    /// Zero.
    pub reserved: u32,
}

/// A validated cohesive law in single precision, filled by
/// [`hfdem_law_init_f32`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HfdemLawF32 {
    /// The eight properties as given (see the module documentation).
    pub props: [f32; 8],
    /// [`HFDEM_LAW_TAG`] once initialised.
    pub tag: u32,
    /// Zero.
    pub reserved: u32,
}

/// A strided read-only array of doubles: component `c` of point `p` is
/// `data[p * point_stride + c * comp_stride]` (strides in elements; a
/// stride of 0 repeats one value).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct HfdemInF64 {
    /// First element.
    pub data: *const f64,
    /// Distance between two points (elements).
    pub point_stride: usize,
    /// Distance between two components of a point (elements).
    pub comp_stride: usize,
}

/// A strided writable array of doubles, laid out as [`HfdemInF64`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct HfdemOutF64 {
    /// First element (may be null for an optional output).
    pub data: *mut f64,
    /// Distance between two points (elements).
    pub point_stride: usize,
    /// Distance between two components of a point (elements).
    pub comp_stride: usize,
}

/// A strided read-only array of floats, laid out as [`HfdemInF64`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct HfdemInF32 {
    /// First element.
    pub data: *const f32,
    /// Distance between two points (elements).
    pub point_stride: usize,
    /// Distance between two components of a point (elements).
    pub comp_stride: usize,
}

/// A strided writable array of floats, laid out as [`HfdemInF64`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct HfdemOutF32 {
    /// First element (may be null for an optional output).
    pub data: *mut f32,
    /// Distance between two points (elements).
    pub point_stride: usize,
    /// Distance between two components of a point (elements).
    pub comp_stride: usize,
}

/// A strided writable array of `int32_t`, one value per point: point `p`
/// is `data[p * point_stride]`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct HfdemOutI32 {
    /// First element (may be null: the output is optional).
    pub data: *mut i32,
    /// Distance between two points (elements).
    pub point_stride: usize,
}

/// A block of `nblock` points in double precision for
/// [`hfdem_integrate_f64`].
///
/// Required when `nblock > 0`: `strength`, `opening`, `state_old`,
/// `state_new`, `traction`. Optional (null `data` skips them): `failed`,
/// `dissipated`, `dt_factor`. `state_new` may be the same array as
/// `state_old` (update in place); any other overlap between arrays gives
/// unspecified values (never undefined behaviour on the library's side).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct HfdemBlockF64 {
    /// Number of points.
    pub nblock: usize,
    /// Normal strength of each point's facet (MPa), 1 component; a point
    /// stride of 0 gives every point the same strength.
    pub strength: HfdemInF64,
    /// Opening at the end of the step (mm), 3 components: normal, shear 1,
    /// shear 2.
    pub opening: HfdemInF64,
    /// State at the start of the step, 3 components: delta_max (mm), D,
    /// dissipated energy (N/mm).
    pub state_old: HfdemInF64,
    /// State at the end of the step, same layout as `state_old`.
    pub state_new: HfdemOutF64,
    /// Traction at the end of the step (MPa), 3 components.
    pub traction: HfdemOutF64,
    /// Optional: 1 where the point has failed (D = 1) at the end of the
    /// step, else 0 (a host may delete the element).
    pub failed: HfdemOutI32,
    /// Optional: dissipated energy per unit area at the end of the step
    /// (N/mm), 1 component (a copy of state component 2 for hosts that keep
    /// energies apart from the state).
    pub dissipated: HfdemOutF64,
    /// Optional: stable time step factor `1/sqrt(k_max)` (s mm t^-1/2),
    /// 1 component, with `k_max = max(K1, (1-D) K2)` the stiffest response
    /// the point can show in the next step (a closing always engages K1).
    /// A point between lumped areal masses m1, m2 (t/mm^2) is stable for
    /// `dt <= 2 sqrt(m1 m2 / (m1 + m2)) dt_factor`.
    pub dt_factor: HfdemOutF64,
}

/// A block of `nblock` points in single precision for
/// [`hfdem_integrate_f32`]; fields as in [`HfdemBlockF64`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct HfdemBlockF32 {
    /// Number of points.
    pub nblock: usize,
    /// Normal strength of each point's facet (MPa), 1 component.
    pub strength: HfdemInF32,
    /// Opening at the end of the step (mm), 3 components.
    pub opening: HfdemInF32,
    /// State at the start of the step, 3 components.
    pub state_old: HfdemInF32,
    /// State at the end of the step, 3 components.
    pub state_new: HfdemOutF32,
    /// Traction at the end of the step (MPa), 3 components.
    pub traction: HfdemOutF32,
    /// Optional failure flag (1 where D = 1).
    pub failed: HfdemOutI32,
    /// Optional dissipated energy per unit area (N/mm), 1 component.
    pub dissipated: HfdemOutF32,
    /// Optional stable time step factor `1/sqrt(k_max)`, 1 component.
    pub dt_factor: HfdemOutF32,
}

/// What happened to a block, filled by `hfdem_integrate_*` when the
/// caller passes a non-null report.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct HfdemReport {
    /// Points integrated.
    pub n_ok: usize,
    /// Points rejected for a NaN or infinite opening.
    pub n_non_finite: usize,
    /// Points rejected for a strength outside `(0, strength_limit]`.
    pub n_invalid_strength: usize,
    /// Points failed (D = 1) at the end of the step.
    pub n_failed: usize,
    /// Index of the first rejected point, -1 if none.
    pub first_rejected: i64,
    /// `HFDEM_ERROR_*` code when the call failed, else 0.
    pub error: i32,
}
