//! Eq. (8) facet strengths through the C ABI: the strengths hfdem's CLI
//! assigns, for a host that numbers its facets as hfdem does.

use core::ffi::c_char;
use core::fmt::Write;

use super::message::Message;
use super::{HFDEM_FAILED, HFDEM_NWEIBULL, HFDEM_OK};
use crate::strength::{StrengthError, Weibull, WeibullParams};

/// Facets per chunk of the checking pass (a stack buffer of doubles).
const CHECK_CHUNK: usize = 64;

/// The validated distribution of a flat parameter array, or the message
/// to return.
///
/// # Safety
/// `params` must be null or readable for `nparams` doubles.
unsafe fn read_weibull(params: *const f64, nparams: i32) -> Result<Weibull<f64>, &'static str> {
    if params.is_null() || !params.is_aligned() {
        return Err("the Weibull parameter array is null or misaligned");
    }
    if nparams != HFDEM_NWEIBULL {
        return Err("nparams must be HFDEM_NWEIBULL (4: m0, sigma_0, A0, m_a)");
    }
    // SAFETY: non-null, aligned, and the caller guarantees 4 readable doubles.
    let p = unsafe { core::slice::from_raw_parts(params, 4) };
    Weibull::new(WeibullParams {
        modulus: p[0],
        scale: p[1],
        ref_area: p[2],
        area_modulus: p[3],
    })
    .map_err(|e| match e {
        StrengthError::Modulus => "params[0], m0: must be finite and positive",
        StrengthError::Scale => "params[1], sigma_0 (MPa): must be finite and positive",
        StrengthError::RefArea => "params[2], A0 (mm^2): must be finite and positive",
        _ => "params[3], m_a: must be finite and non-zero",
    })
}

/// Eq. (8) strengths (MPa) of `n` facets numbered `first`, `first + 1`,
/// ...: `strength[i]` is facet `first + i`'s, drawn by inverse transform
/// from `u64` number `first + i` of the ChaCha12 stream of `seed`, for
/// its area `area[i]` (mm^2), with `params` = (m0, sigma_0 in MPa, A0 in
/// mm^2, m_a) ([`HFDEM_NWEIBULL`] values; Table 1: 11, 440, 0.013, -11).
/// Bit for bit what `hfdem run` assigns to its cohesive element
/// `first + i` with scene seed `seed` (and what the Rust
/// `Weibull::facet_strengths` gives): a host that numbers its facets
/// and computes their reference areas as hfdem does gets hfdem's
/// strengths, in any chunks and on any thread.
///
/// Returns [`HFDEM_OK`], or [`HFDEM_FAILED`] with `strength` untouched
/// if a pointer is null or misaligned, `nparams` is wrong, a parameter
/// is rejected (the message names it) or an area is not finite and
/// positive or gives no representable strength (the message names the
/// first such index `i`). `n = 0` is [`HFDEM_OK`] and reads no array.
/// When `msg` is not null and `msg_len > 0`, a NUL-terminated message
/// (empty on success) is written into `msg[0..msg_len]`, truncated to
/// fit.
///
/// # Safety
/// `params` must be null or readable for `nparams` doubles; `area` must
/// be null or readable for `n` doubles and `strength` null or writable
/// for `n` doubles, the two not overlapping; `msg` must be null or valid
/// for writing `msg_len` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn hfdem_facet_strengths(
    params: *const f64,
    nparams: i32,
    seed: u64,
    first: u64,
    area: *const f64,
    n: usize,
    strength: *mut f64,
    msg: *mut c_char,
    msg_len: usize,
) -> i32 {
    // SAFETY: the caller guarantees `msg` is null or writable for `msg_len` bytes.
    let mut message = unsafe { Message::new(msg, msg_len) };
    // SAFETY: the caller guarantees `params` is null or readable for `nparams` doubles.
    let weibull = match unsafe { read_weibull(params, nparams) } {
        Ok(w) => w,
        Err(text) => {
            let _ = message.write_str(text);
            return message.finish(HFDEM_FAILED);
        }
    };
    if n == 0 {
        return message.finish(HFDEM_OK);
    }
    let arrays_ok = !area.is_null() && !strength.is_null() && area.is_aligned() && strength.is_aligned();
    if !arrays_ok || n > isize::MAX as usize / size_of::<f64>() {
        let _ = message.write_str("the area or strength array is null, misaligned or too long");
        return message.finish(HFDEM_FAILED);
    }
    if first.checked_add(n as u64).is_none() {
        let _ = message.write_str("first + n overflows the facet numbering (u64)");
        return message.finish(HFDEM_FAILED);
    }
    // SAFETY: non-null, aligned, within isize::MAX bytes, and the caller
    // guarantees `n` readable doubles.
    let areas = unsafe { core::slice::from_raw_parts(area, n) };
    // A first pass through a stack buffer finds any facet that fails, so
    // that nothing is written on failure; the second writes.
    let mut buffer = [0.0; CHECK_CHUNK];
    for (c, chunk) in areas.chunks(CHECK_CHUNK).enumerate() {
        let start = c * CHECK_CHUNK;
        let at = first + start as u64;
        if weibull.facet_strengths(seed, at, chunk, &mut buffer).is_err() {
            // The failing index: facet by facet (on the error path only).
            let mut one = [0.0];
            let i = (0..chunk.len())
                .find(|&k| {
                    let facet = chunk.get(k..=k).unwrap_or(&[]);
                    weibull
                        .facet_strengths(seed, at + k as u64, facet, &mut one)
                        .is_err()
                })
                .map_or(start, |k| start + k);
            let _ = write!(
                message,
                "area[{i}] = {} mm^2: must be finite and positive, with a representable strength",
                areas.get(i).copied().unwrap_or(f64::NAN)
            );
            return message.finish(HFDEM_FAILED);
        }
    }
    // SAFETY: as for `areas`, writable, and (the caller guarantees) not
    // overlapping `area`.
    let out = unsafe { core::slice::from_raw_parts_mut(strength, n) };
    match weibull.facet_strengths(seed, first, areas, out) {
        Ok(()) => message.finish(HFDEM_OK),
        // Not reached: the first pass drew the same numbers.
        Err(_) => message.finish(HFDEM_FAILED),
    }
}
