//! The C ABI of the cohesive law (feature `capi`), for host codes in C, C++
//! and Fortran. The header `kernel/include/hfdem.h` is generated from this
//! file by cbindgen; the staticlib and cdylib are built by the `hfdem-capi`
//! package (`kernel/capi`).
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
//! (N/mm), gamma (Eq. 5 exponent, >= 1), softening flag (0 = energy-
//! consistent linear, 1 = Eq. 2 as printed).
//!
//! State per point ([`HFDEM_NSTATEV`] = 3): 0 largest effective opening
//! delta_max (mm), 1 damage D, 2 dissipated energy per unit area (N/mm).
//!
//! No function writes outside the arrays that the caller describes: the
//! extent of every array is computed from `nblock` and its strides (with
//! overflow checks) before any memory is touched, and nothing at all is
//! written when a call fails.
#![allow(unsafe_code)]

use core::ffi::c_char;
use core::fmt::Write;

use crate::law::{CohesiveLaw, CohesiveState, LawError, LawParams, Opening, PointStatus, Softening};
use crate::real::Real;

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

/// The library version, a static NUL-terminated string such as `"0.1.0"`.
#[unsafe(no_mangle)]
pub extern "C" fn hfdem_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// Number of state variables per point ([`HFDEM_NSTATEV`] = 3).
#[unsafe(no_mangle)]
pub extern "C" fn hfdem_nstatev() -> i32 {
    HFDEM_NSTATEV
}

/// Number of material properties ([`HFDEM_NPROPS`] = 8).
#[unsafe(no_mangle)]
pub extern "C" fn hfdem_nprops() -> i32 {
    HFDEM_NPROPS
}

/// A static NUL-terminated description of an `HFDEM_ERROR_*` code.
#[unsafe(no_mangle)]
pub extern "C" fn hfdem_error_message(error: i32) -> *const c_char {
    let text: &'static str = match error {
        HFDEM_ERROR_NONE => "no error\0",
        HFDEM_ERROR_NULL_LAW => "the law pointer is null\0",
        HFDEM_ERROR_UNINITIALIZED_LAW => "the law was not filled by hfdem_law_init_*\0",
        HFDEM_ERROR_INVALID_LAW => "the law's properties do not validate\0",
        HFDEM_ERROR_NULL_BLOCK => "the block pointer is null\0",
        HFDEM_ERROR_NULL_ARRAY => "a required array is null\0",
        HFDEM_ERROR_STRIDE_OVERFLOW => "an array extent overflows the address space\0",
        HFDEM_ERROR_MISALIGNED => "an array is misaligned for its element type\0",
        _ => "unknown error code\0",
    };
    text.as_ptr().cast()
}

/// Fills `law` from the flat property array `props` (`nprops` must be
/// [`HFDEM_NPROPS`]), validating it as `CohesiveLaw::new` does (all values
/// finite and positive, gamma >= 1, no snap-back, softening flag 0 or 1).
///
/// Returns [`HFDEM_OK`], or [`HFDEM_FAILED`] with `law` untouched if `law`
/// or `props` is null, `nprops` is wrong or a property is rejected. When
/// `msg` is not null and `msg_len > 0`, a NUL-terminated message (empty on
/// success) is written into `msg[0..msg_len]`, truncated to fit.
///
/// # Safety
/// `law` must be null or valid for writing one `HfdemLawF64`; `props` must
/// be null or point to `nprops` readable doubles; `msg` must be null or
/// valid for writing `msg_len` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_law_init_f64(
    law: *mut HfdemLawF64,
    props: *const f64,
    nprops: i32,
    msg: *mut c_char,
    msg_len: usize,
) -> i32 {
    // SAFETY: the caller guarantees `msg` is null or writable for `msg_len` bytes.
    let mut message = unsafe { Message::new(msg, msg_len) };
    // SAFETY: the caller guarantees `props` is null or readable for `nprops` doubles.
    let result = unsafe { read_props(props, nprops) }.and_then(validate::<f64>);
    match result {
        Ok(props) if !law.is_null() && law.is_aligned() => {
            let value = HfdemLawF64 {
                props,
                tag: HFDEM_LAW_TAG,
                reserved: 0,
            };
            // SAFETY: `law` is non-null and aligned, and the caller guarantees it is writable.
            unsafe { law.write(value) };
            message.finish(HFDEM_OK)
        }
        Ok(_) => {
            let _ = message.write_str("the law pointer is null or misaligned");
            message.finish(HFDEM_FAILED)
        }
        Err(error) => {
            let _ = write!(message, "{error}");
            message.finish(HFDEM_FAILED)
        }
    }
}

/// Single-precision twin of [`hfdem_law_init_f64`].
///
/// # Safety
/// As for [`hfdem_law_init_f64`], with `props` pointing to floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_law_init_f32(
    law: *mut HfdemLawF32,
    props: *const f32,
    nprops: i32,
    msg: *mut c_char,
    msg_len: usize,
) -> i32 {
    // SAFETY: the caller guarantees `msg` is null or writable for `msg_len` bytes.
    let mut message = unsafe { Message::new(msg, msg_len) };
    // SAFETY: the caller guarantees `props` is null or readable for `nprops` floats.
    let result = unsafe { read_props(props, nprops) }.and_then(validate::<f32>);
    match result {
        Ok(props) if !law.is_null() && law.is_aligned() => {
            let value = HfdemLawF32 {
                props,
                tag: HFDEM_LAW_TAG,
                reserved: 0,
            };
            // SAFETY: `law` is non-null and aligned, and the caller guarantees it is writable.
            unsafe { law.write(value) };
            message.finish(HFDEM_OK)
        }
        Ok(_) => {
            let _ = message.write_str("the law pointer is null or misaligned");
            message.finish(HFDEM_FAILED)
        }
        Err(error) => {
            let _ = write!(message, "{error}");
            message.finish(HFDEM_FAILED)
        }
    }
}

/// The largest admissible facet normal strength (MPa) of `law` (see
/// `CohesiveLaw::strength_limit`), or NaN if `law` is null or invalid.
///
/// # Safety
/// `law` must be null or valid for reading one `HfdemLawF64`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_strength_limit_f64(law: *const HfdemLawF64) -> f64 {
    // SAFETY: the caller guarantees `law` is null or readable.
    match unsafe { load_law(law, |l| (l.props, l.tag)) } {
        Ok(law) => law.strength_limit(),
        Err(_) => f64::NAN,
    }
}

/// Single-precision twin of [`hfdem_strength_limit_f64`].
///
/// # Safety
/// `law` must be null or valid for reading one `HfdemLawF32`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_strength_limit_f32(law: *const HfdemLawF32) -> f32 {
    // SAFETY: the caller guarantees `law` is null or readable.
    match unsafe { load_law(law, |l| (l.props, l.tag)) } {
        Ok(law) => law.strength_limit(),
        Err(_) => f32::NAN,
    }
}

/// Eqs. (1)-(6) over a block of points: point `p` goes from `state_old`
/// to `state_new` under `opening` with facet strength `strength`, exactly
/// as `CohesiveLaw::update` (bit for bit the same as the Rust
/// `integrate_block`).
///
/// Returns [`HFDEM_OK`] if every point was integrated; [`HFDEM_UNRELIABLE`]
/// if some points were rejected (NaN or infinite opening, strength outside
/// `(0, strength_limit]`: state copied, traction zero); [`HFDEM_FAILED`] if
/// the call was refused before any point was touched (see the
/// `HFDEM_ERROR_*` code in `report`): null or uninitialised `law`, null
/// `block`, a null required array with `nblock > 0`, an array extent that
/// overflows, a misaligned pointer. `nblock = 0` is [`HFDEM_OK`] and reads
/// no array. `report` may be null.
///
/// # Safety
/// `law` and `block` must each be null or valid for reading. Every non-null
/// array of the block must be valid for reading (inputs) or writing
/// (outputs) at every element `p * point_stride + c * comp_stride` for
/// `p < nblock` and `c` below its component count. `report` must be null or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_integrate_f64(
    law: *const HfdemLawF64,
    block: *const HfdemBlockF64,
    report: *mut HfdemReport,
) -> i32 {
    // SAFETY: forwarded caller guarantees on `law`, `block`, `report` and the arrays.
    unsafe { integrate(law, block, report, |l| (l.props, l.tag), View::from_f64) }
}

/// Single-precision twin of [`hfdem_integrate_f64`].
///
/// # Safety
/// As for [`hfdem_integrate_f64`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_integrate_f32(
    law: *const HfdemLawF32,
    block: *const HfdemBlockF32,
    report: *mut HfdemReport,
) -> i32 {
    // SAFETY: forwarded caller guarantees on `law`, `block`, `report` and the arrays.
    unsafe { integrate(law, block, report, |l| (l.props, l.tag), View::from_f32) }
}

/// Why properties were rejected.
#[derive(Debug, Clone, Copy)]
enum PropsError {
    Null,
    Count(i32),
    Softening,
    Law(LawError),
}

impl core::fmt::Display for PropsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            PropsError::Null => f.write_str("the props pointer is null"),
            PropsError::Count(n) => write!(f, "expected {HFDEM_NPROPS} properties, got {n}"),
            PropsError::Softening => {
                f.write_str("props[7] (softening flag) must be 0 (linear) or 1 (printed Eq. 2)")
            }
            PropsError::Law(error) => write!(f, "{error}"),
        }
    }
}

/// Copies the eight properties out of caller memory.
///
/// # Safety
/// `props` must be null or readable for `nprops` elements.
unsafe fn read_props<T: Copy>(props: *const T, nprops: i32) -> Result<[T; 8], PropsError> {
    if props.is_null() || !props.is_aligned() {
        return Err(PropsError::Null);
    }
    if nprops != HFDEM_NPROPS {
        return Err(PropsError::Count(nprops));
    }
    // SAFETY: non-null and aligned, and the caller guarantees 8 readable elements.
    Ok(unsafe { props.cast::<[T; 8]>().read() })
}

/// Splits the flat properties into the law's parameters and softening.
fn parse<T: Real>(props: &[T; 8]) -> Result<(LawParams<T>, Softening), PropsError> {
    let [k1, k2, s0, t0, g1, gs, gamma, flag] = *props;
    let softening = if flag == T::ZERO {
        Softening::Linear
    } else if flag == T::ONE {
        Softening::PrintedEq2
    } else {
        return Err(PropsError::Softening);
    };
    let params = LawParams {
        normal_stiffness: k1,
        shear_stiffness: k2,
        normal_strength: s0,
        shear_strength: t0,
        normal_toughness: g1,
        shear_toughness: gs,
        exponent: gamma,
    };
    Ok((params, softening))
}

fn validate<T: Real>(props: [T; 8]) -> Result<[T; 8], PropsError> {
    let (params, softening) = parse(&props)?;
    CohesiveLaw::new(params, softening).map_err(PropsError::Law)?;
    Ok(props)
}

/// Rebuilds the validated law from a caller's law struct. The struct is
/// plain data, so any bytes in it are valid; only a struct that passes the
/// tag and the validation is used.
///
/// # Safety
/// `law` must be null or readable.
unsafe fn load_law<L: Copy, T: Real>(
    law: *const L,
    parts: fn(&L) -> ([T; 8], u32),
) -> Result<CohesiveLaw<T>, i32> {
    if law.is_null() || !law.is_aligned() {
        return Err(HFDEM_ERROR_NULL_LAW);
    }
    // SAFETY: non-null and aligned; the caller guarantees it is readable.
    let (props, tag) = parts(&unsafe { law.read() });
    if tag != HFDEM_LAW_TAG {
        return Err(HFDEM_ERROR_UNINITIALIZED_LAW);
    }
    let (params, softening) = parse(&props).map_err(|_| HFDEM_ERROR_INVALID_LAW)?;
    CohesiveLaw::new(params, softening).map_err(|_| HFDEM_ERROR_INVALID_LAW)
}

/// A NUL-terminated, truncating writer into a caller buffer.
struct Message {
    buf: *mut c_char,
    cap: usize,
    len: usize,
}

impl Message {
    /// # Safety
    /// `buf` must be null or writable for `len` bytes.
    unsafe fn new(buf: *mut c_char, len: usize) -> Self {
        let cap = if buf.is_null() { 0 } else { len };
        Message { buf, cap, len: 0 }
    }

    /// Writes the terminating NUL and returns `status`.
    fn finish(self, status: i32) -> i32 {
        if self.cap > 0 {
            // SAFETY: `len < cap` is kept by `write_str`, and `buf` is writable for `cap` bytes.
            unsafe { self.buf.add(self.len).write(0) };
        }
        status
    }
}

impl Write for Message {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        for byte in s.bytes() {
            // Keep one byte for the NUL.
            if self.len + 1 >= self.cap {
                break;
            }
            // SAFETY: `len + 1 < cap`, and `buf` is writable for `cap` bytes.
            unsafe { self.buf.add(self.len).write(byte as c_char) };
            self.len += 1;
        }
        Ok(())
    }
}

/// A checked strided array: every element that will be touched lies
/// within `extent` elements of `data`.
#[derive(Clone, Copy)]
struct Strided<P> {
    data: P,
    point: usize,
    comp: usize,
}

/// The block with its precision erased into generic strided arrays.
#[derive(Clone, Copy)]
struct View<T> {
    n: usize,
    strength: Strided<*const T>,
    opening: Strided<*const T>,
    old: Strided<*const T>,
    new: Strided<*mut T>,
    traction: Strided<*mut T>,
    failed: Strided<*mut i32>,
    dissipated: Strided<*mut T>,
    dt_factor: Strided<*mut T>,
}

macro_rules! view_from {
    ($name:ident, $block:ty, $t:ty) => {
        impl View<$t> {
            fn $name(b: &$block) -> Self {
                View {
                    n: b.nblock,
                    strength: Strided {
                        data: b.strength.data,
                        point: b.strength.point_stride,
                        comp: 0,
                    },
                    opening: Strided {
                        data: b.opening.data,
                        point: b.opening.point_stride,
                        comp: b.opening.comp_stride,
                    },
                    old: Strided {
                        data: b.state_old.data,
                        point: b.state_old.point_stride,
                        comp: b.state_old.comp_stride,
                    },
                    new: Strided {
                        data: b.state_new.data,
                        point: b.state_new.point_stride,
                        comp: b.state_new.comp_stride,
                    },
                    traction: Strided {
                        data: b.traction.data,
                        point: b.traction.point_stride,
                        comp: b.traction.comp_stride,
                    },
                    failed: Strided {
                        data: b.failed.data,
                        point: b.failed.point_stride,
                        comp: 0,
                    },
                    dissipated: Strided {
                        data: b.dissipated.data,
                        point: b.dissipated.point_stride,
                        comp: 0,
                    },
                    dt_factor: Strided {
                        data: b.dt_factor.data,
                        point: b.dt_factor.point_stride,
                        comp: 0,
                    },
                }
            }
        }
    };
}

view_from!(from_f64, HfdemBlockF64, f64);
view_from!(from_f32, HfdemBlockF32, f32);

/// Checks that the `ncomp` components of `n > 0` points of a strided array
/// stay within the address space and that the pointer is aligned.
fn check<E>(data: *const E, point: usize, comp: usize, n: usize, ncomp: usize) -> Result<(), i32> {
    let last = (n - 1)
        .checked_mul(point)
        .and_then(|a| (ncomp - 1).checked_mul(comp).and_then(|b| a.checked_add(b)))
        .ok_or(HFDEM_ERROR_STRIDE_OVERFLOW)?;
    let bytes = last
        .checked_add(1)
        .and_then(|e| e.checked_mul(core::mem::size_of::<E>()))
        .filter(|&b| b <= isize::MAX as usize)
        .ok_or(HFDEM_ERROR_STRIDE_OVERFLOW)?;
    if (data as usize).checked_add(bytes).is_none() {
        return Err(HFDEM_ERROR_STRIDE_OVERFLOW);
    }
    if !data.is_aligned() {
        return Err(HFDEM_ERROR_MISALIGNED);
    }
    Ok(())
}

impl<T> View<T> {
    /// Validates every array before any is touched.
    fn check(&self) -> Result<(), i32> {
        let n = self.n;
        let required = [
            (self.strength.data, self.strength.point, 0, 1),
            (self.opening.data, self.opening.point, self.opening.comp, 3),
            (self.old.data, self.old.point, self.old.comp, 3),
            (self.new.data.cast_const(), self.new.point, self.new.comp, 3),
            (
                self.traction.data.cast_const(),
                self.traction.point,
                self.traction.comp,
                3,
            ),
        ];
        if required.iter().any(|r| r.0.is_null()) {
            return Err(HFDEM_ERROR_NULL_ARRAY);
        }
        for (data, point, comp, ncomp) in required {
            check(data, point, comp, n, ncomp)?;
        }
        for opt in [self.dissipated, self.dt_factor] {
            if !opt.data.is_null() {
                check(opt.data.cast_const(), opt.point, 0, n, 1)?;
            }
        }
        if !self.failed.data.is_null() {
            check(self.failed.data.cast_const(), self.failed.point, 0, n, 1)?;
        }
        Ok(())
    }
}

impl<P> Strided<P> {
    #[inline(always)]
    fn offset(&self, p: usize, c: usize) -> usize {
        p * self.point + c * self.comp
    }
}

impl<T: Copy> Strided<*const T> {
    /// # Safety
    /// The array was checked for `p`, `c` and the caller's contract holds.
    #[inline(always)]
    unsafe fn get(&self, p: usize, c: usize) -> T {
        // SAFETY: within the checked extent of a readable, aligned array.
        unsafe { self.data.add(self.offset(p, c)).read() }
    }
}

impl<T> Strided<*mut T> {
    /// # Safety
    /// The array was checked for `p`, `c` and the caller's contract holds.
    #[inline(always)]
    unsafe fn set(&self, p: usize, c: usize, value: T) {
        // SAFETY: within the checked extent of a writable, aligned array.
        unsafe { self.data.add(self.offset(p, c)).write(value) }
    }
}

/// The shared body of `hfdem_integrate_*`.
///
/// # Safety
/// The caller contract of [`hfdem_integrate_f64`].
unsafe fn integrate<L: Copy, B: Copy, T: Real>(
    law: *const L,
    block: *const B,
    report: *mut HfdemReport,
    parts: fn(&L) -> ([T; 8], u32),
    view: fn(&B) -> View<T>,
) -> i32 {
    let mut summary = HfdemReport {
        first_rejected: -1,
        ..HfdemReport::default()
    };
    // SAFETY: the caller guarantees `law` and `block` are null or readable.
    let status = match unsafe { prepare(law, block, parts, view) } {
        Err(error) => {
            summary.error = error;
            HFDEM_FAILED
        }
        Ok((law, view)) => {
            // SAFETY: `view` was checked, and the caller guarantees the arrays.
            unsafe { run(&law, &view, &mut summary) };
            if summary.first_rejected < 0 {
                HFDEM_OK
            } else {
                HFDEM_UNRELIABLE
            }
        }
    };
    if !report.is_null() && report.is_aligned() {
        // SAFETY: non-null and aligned; the caller guarantees it is writable.
        unsafe { report.write(summary) };
    }
    status
}

/// # Safety
/// `law` and `block` null or readable.
unsafe fn prepare<L: Copy, B: Copy, T: Real>(
    law: *const L,
    block: *const B,
    parts: fn(&L) -> ([T; 8], u32),
    view: fn(&B) -> View<T>,
) -> Result<(CohesiveLaw<T>, View<T>), i32> {
    // SAFETY: the caller guarantees `law` is null or readable.
    let law = unsafe { load_law(law, parts) }?;
    if block.is_null() || !block.is_aligned() {
        return Err(HFDEM_ERROR_NULL_BLOCK);
    }
    // SAFETY: non-null and aligned; the caller guarantees it is readable.
    let view = view(&unsafe { block.read() });
    if view.n > 0 {
        view.check()?;
    }
    Ok((law, view))
}

/// Integrates every point of a checked view.
///
/// # Safety
/// `view` passed [`View::check`] and the caller's arrays satisfy the
/// contract of [`hfdem_integrate_f64`].
unsafe fn run<T: Real>(law: &CohesiveLaw<T>, view: &View<T>, report: &mut HfdemReport) {
    let params = law.params();
    // Counted in a local, so that the writes through the caller's raw
    // pointers cannot force it through memory on every point.
    let mut local = *report;
    let summary = &mut local;
    for p in 0..view.n {
        // Every input of the point is read before any output is written,
        // so that `state_new` may alias `state_old`.
        // SAFETY (this block): `p < n` and every index is within the checked
        // extents; the caller guarantees the arrays are readable/writable.
        unsafe {
            let strength = view.strength.get(p, 0);
            let opening = Opening {
                normal: view.opening.get(p, 0),
                shear1: view.opening.get(p, 1),
                shear2: view.opening.get(p, 2),
            };
            let old = CohesiveState {
                max_opening: view.old.get(p, 0),
                damage: view.old.get(p, 1),
                dissipated: view.old.get(p, 2),
            };
            let up = law.update(strength, &old, &opening);
            let new = up.state;
            view.new.set(p, 0, new.max_opening);
            view.new.set(p, 1, new.damage);
            view.new.set(p, 2, new.dissipated);
            view.traction.set(p, 0, up.traction.normal);
            view.traction.set(p, 1, up.traction.shear1);
            view.traction.set(p, 2, up.traction.shear2);
            let failed = new.is_failed();
            if !view.failed.data.is_null() {
                view.failed.set(p, 0, i32::from(failed));
            }
            if !view.dissipated.data.is_null() {
                view.dissipated.set(p, 0, new.dissipated);
            }
            if !view.dt_factor.data.is_null() {
                let shear = (T::ONE - new.damage) * params.shear_stiffness;
                // `shear` first: a NaN damage falls back to K1.
                let k_max = shear.max(params.normal_stiffness);
                view.dt_factor.set(p, 0, T::ONE / k_max.sqrt());
            }
            match up.status {
                PointStatus::Ok => summary.n_ok += 1,
                PointStatus::NonFinite => summary.n_non_finite += 1,
                PointStatus::InvalidStrength => summary.n_invalid_strength += 1,
            }
            if up.status != PointStatus::Ok && summary.first_rejected < 0 {
                summary.first_rejected = p as i64;
            }
            summary.n_failed += usize::from(failed);
        }
    }
    *report = local;
}
