//! The exported C functions (`#[unsafe(no_mangle)] extern "C"`), in the
//! order of the header.

use crate::real::Real;
use core::ffi::c_char;
use core::fmt::Write;

use super::c_types::{HfdemBlockF32, HfdemBlockF64, HfdemLawF32, HfdemLawF64, HfdemReport};
use super::integrate::integrate;
use super::message::Message;
use super::props::{load_law, read_props, validate};
use super::strided::View;
use super::{
    HFDEM_ERROR_INVALID_LAW, HFDEM_ERROR_MISALIGNED, HFDEM_ERROR_NONE, HFDEM_ERROR_NULL_ARRAY,
    HFDEM_ERROR_NULL_BLOCK, HFDEM_ERROR_NULL_LAW, HFDEM_ERROR_STRIDE_OVERFLOW, HFDEM_ERROR_UNINITIALIZED_LAW,
    HFDEM_FAILED, HFDEM_LAW_TAG, HFDEM_NPROPS, HFDEM_NSTATEV, HFDEM_OK,
};

// For the doc links.
#[cfg(doc)]
use super::HFDEM_UNRELIABLE;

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
/// finite and positive, gamma >= 1 or eta > 0, no snap-back, law options 0-3).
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
    // SAFETY: the caller's guarantees, passed on.
    unsafe {
        law_init(law, props, nprops, msg, msg_len, |props| HfdemLawF64 {
            props,
            tag: HFDEM_LAW_TAG,
            reserved: 0,
        })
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
    // SAFETY: the caller's guarantees, passed on.
    unsafe {
        law_init(law, props, nprops, msg, msg_len, |props| HfdemLawF32 {
            props,
            tag: HFDEM_LAW_TAG,
            reserved: 0,
        })
    }
}

/// The body of [`hfdem_law_init_f64`] and [`hfdem_law_init_f32`]: `make`
/// builds the law struct from its validated properties.
///
/// # Safety
/// As for [`hfdem_law_init_f64`], with `props` pointing to `T`s.
unsafe fn law_init<T: Real, L>(
    law: *mut L,
    props: *const T,
    nprops: i32,
    msg: *mut c_char,
    msg_len: usize,
    make: fn([T; 8]) -> L,
) -> i32 {
    // SAFETY: the caller guarantees `msg` is null or writable for `msg_len` bytes.
    let mut message = unsafe { Message::new(msg, msg_len) };
    // SAFETY: the caller guarantees `props` is null or readable for `nprops` values.
    let result = unsafe { read_props(props, nprops) }.and_then(validate::<T>);
    match result {
        Ok(props) if !law.is_null() && law.is_aligned() => {
            let value = make(props);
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

/// Critical central-difference step (s) of a cohesive point of damage
/// `damage` between lumped areal masses `m1`, `m2` (t/mm^2: a node's
/// lumped mass over the facet area it carries):
/// `2 sqrt(m1 m2 / ((m1 + m2) k))` with `k = max(K1, (1 - D) K2)` (see
/// `CohesiveLaw::stable_step`, docs/theory.md#eq-9-stable-time-step). NaN
/// if `law` is null or invalid, a mass is not finite and positive or
/// `damage` is outside [0, 1].
///
/// # Safety
/// `law` must be null or valid for reading one `HfdemLawF64`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_stable_step_f64(
    law: *const HfdemLawF64,
    damage: f64,
    m1: f64,
    m2: f64,
) -> f64 {
    // SAFETY: the caller guarantees `law` is null or readable.
    match unsafe { load_law(law, |l| (l.props, l.tag)) } {
        Ok(law) => law.stable_step(damage, m1, m2).unwrap_or(f64::NAN),
        Err(_) => f64::NAN,
    }
}

/// Single-precision twin of [`hfdem_stable_step_f64`].
///
/// # Safety
/// `law` must be null or valid for reading one `HfdemLawF32`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_stable_step_f32(
    law: *const HfdemLawF32,
    damage: f32,
    m1: f32,
    m2: f32,
) -> f32 {
    // SAFETY: the caller guarantees `law` is null or readable.
    match unsafe { load_law(law, |l| (l.props, l.tag)) } {
        Ok(law) => law.stable_step(damage, m1, m2).unwrap_or(f32::NAN),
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
