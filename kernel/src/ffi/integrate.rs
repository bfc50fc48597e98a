//! The integration of a block of points behind `hfdem_integrate_*`: the
//! law and the arrays checked, then every point updated.

use crate::block::{BlockInput, BlockOutput, integrate_block};
use crate::law::{CohesiveLaw, CohesiveState, Opening, PointStatus, Traction};
use crate::real::Real;

use super::c_types::HfdemReport;
use super::props::load_law;
use super::strided::View;
use super::{HFDEM_ERROR_NULL_BLOCK, HFDEM_FAILED, HFDEM_OK, HFDEM_UNRELIABLE};

// For the doc links.
#[cfg(doc)]
use super::hfdem_integrate_f64;

/// The shared body of `hfdem_integrate_*`.
///
/// # Safety
/// The caller contract of [`hfdem_integrate_f64`].
pub(super) unsafe fn integrate<L: Copy, B: Copy, T: Real>(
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

/// The contiguous fast path: the arrays as slices of the kernel's structs
/// (`Opening`, `CohesiveState`, `Traction` are `repr(C)` triples of `T`)
/// through the Rust `integrate_block`, bit for bit the strided loop.
/// Not inlined: compiled on its own, the loop takes 147.9 instructions per
/// point (callgrind, f64, 4096 points, half softening) against 176.3 when
/// inlined beside the strided loop, and the Rust call's 143.3.
///
/// # Safety
/// `view` passed [`View::check`] and [`View::contiguous`], and the
/// caller's arrays satisfy the contract of [`hfdem_integrate_f64`].
#[inline(never)]
unsafe fn run_slices<T: Real>(law: &CohesiveLaw<T>, view: &View<T>, report: &mut HfdemReport) {
    let n = view.n;
    // SAFETY (this block): each pointer is non-null, aligned for `T` (so
    // for the repr(C) triples of `T`), valid for the checked extent of `n`
    // points, and the written arrays overlap nothing else.
    let (input, output) = unsafe {
        (
            BlockInput {
                strength: core::slice::from_raw_parts(view.strength.data, n),
                opening: core::slice::from_raw_parts(view.opening.data.cast::<Opening<T>>(), n),
                old: core::slice::from_raw_parts(view.old.data.cast::<CohesiveState<T>>(), n),
            },
            BlockOutput {
                new: core::slice::from_raw_parts_mut(view.new.data.cast::<CohesiveState<T>>(), n),
                traction: core::slice::from_raw_parts_mut(view.traction.data.cast::<Traction<T>>(), n),
            },
        )
    };
    // The slices have n elements each: `Length` cannot occur.
    if let Ok(r) = integrate_block(law, input, output) {
        report.n_ok += r.ok;
        report.n_non_finite += r.non_finite;
        report.n_invalid_strength += r.invalid_strength;
        report.n_failed += r.failed;
        if let Some(first) = r.first_rejected {
            report.first_rejected = first as i64;
        }
    }
}

/// Integrates every point of a checked view.
///
/// # Safety
/// `view` passed [`View::check`] and the caller's arrays satisfy the
/// contract of [`hfdem_integrate_f64`].
unsafe fn run<T: Real>(law: &CohesiveLaw<T>, view: &View<T>, report: &mut HfdemReport) {
    if view.n > 0 && view.contiguous() {
        // SAFETY: the arrays are contiguous, checked and non-overlapping
        // where written (`View::contiguous`).
        unsafe { run_slices(law, view, report) };
        return;
    }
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
                let k_max = law.stiffness_bound(new.damage);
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
