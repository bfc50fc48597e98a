//! The flat property array of the C ABI: read from caller memory, parsed
//! into the law's parameters and validated, and the law rebuilt from a
//! caller's law struct.

use crate::law::{CohesiveLaw, LawError, LawParams, MixedMode, Softening};
use crate::real::Real;

use super::{
    HFDEM_ERROR_INVALID_LAW, HFDEM_ERROR_NULL_LAW, HFDEM_ERROR_UNINITIALIZED_LAW, HFDEM_LAW_TAG, HFDEM_NPROPS,
};

/// Why properties were rejected.
#[derive(Debug, Clone, Copy)]
pub(super) enum PropsError {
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
                f.write_str(
                    "props[7] (law options) must be 0 (linear softening, power law), 1 (printed Eq. 2, power law), 2 (linear, Benzeggagh-Kenane) or 3 (printed Eq. 2, Benzeggagh-Kenane)",
                )
            }
            PropsError::Law(error) => write!(f, "{error}"),
        }
    }
}

/// Copies the eight properties out of caller memory.
///
/// # Safety
/// `props` must be null or readable for `nprops` elements.
pub(super) unsafe fn read_props<T: Copy>(props: *const T, nprops: i32) -> Result<[T; 8], PropsError> {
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
pub(super) fn parse<T: Real>(props: &[T; 8]) -> Result<(LawParams<T>, Softening), PropsError> {
    let [k1, k2, s0, t0, g1, gs, gamma, flag] = *props;
    // The law options: 0, 1, 2 or 3 = softening (bit 0) + 2 x criterion (bit 1).
    let two = T::ONE + T::ONE;
    let options = [
        (T::ZERO, Softening::Linear, MixedMode::PowerLaw),
        (T::ONE, Softening::PrintedEq2, MixedMode::PowerLaw),
        (two, Softening::Linear, MixedMode::BenzeggaghKenane),
        (two + T::ONE, Softening::PrintedEq2, MixedMode::BenzeggaghKenane),
    ];
    let Some(&(_, softening, mixed_mode)) = options.iter().find(|o| o.0 == flag) else {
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
        mixed_mode,
    };
    Ok((params, softening))
}

pub(super) fn validate<T: Real>(props: [T; 8]) -> Result<[T; 8], PropsError> {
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
pub(super) unsafe fn load_law<L: Copy, T: Real>(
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
