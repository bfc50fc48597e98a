//! The arrays of a block: checked strided arrays, and the block with its
//! precision erased into them.

use super::c_types::{HfdemBlockF32, HfdemBlockF64};
use super::{HFDEM_ERROR_MISALIGNED, HFDEM_ERROR_NULL_ARRAY, HFDEM_ERROR_STRIDE_OVERFLOW};

/// A checked strided array: every element that will be touched lies
/// within `extent` elements of `data`.
#[derive(Clone, Copy)]
pub(super) struct Strided<P> {
    pub(super) data: P,
    point: usize,
    comp: usize,
}

/// The block with its precision erased into generic strided arrays.
#[derive(Clone, Copy)]
pub(super) struct View<T> {
    pub(super) n: usize,
    pub(super) strength: Strided<*const T>,
    pub(super) opening: Strided<*const T>,
    pub(super) old: Strided<*const T>,
    pub(super) new: Strided<*mut T>,
    pub(super) traction: Strided<*mut T>,
    pub(super) failed: Strided<*mut i32>,
    pub(super) dissipated: Strided<*mut T>,
    pub(super) dt_factor: Strided<*mut T>,
}

macro_rules! view_from {
    ($name:ident, $block:ty, $t:ty) => {
        impl View<$t> {
            pub(super) fn $name(b: &$block) -> Self {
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
    /// True if the block is the contiguous array-of-structs layout that
    /// the Rust `integrate_block` takes as slices: one strength per point
    /// (stride 1), openings, states and tractions `a[3 p + c]`, no
    /// optional output, and the arrays written (new state, traction)
    /// overlapping no other array. Only for a checked view with `n > 0`.
    pub(super) fn contiguous(&self) -> bool {
        let aos = |point: usize, comp: usize| point == 3 && comp == 1;
        let layout = self.strength.point == 1
            && aos(self.opening.point, self.opening.comp)
            && aos(self.old.point, self.old.comp)
            && aos(self.new.point, self.new.comp)
            && aos(self.traction.point, self.traction.comp)
            && self.failed.data.is_null()
            && self.dissipated.data.is_null()
            && self.dt_factor.data.is_null();
        if !layout {
            return false;
        }
        // Byte ranges; `check` bounded each within the address space.
        let size = core::mem::size_of::<T>();
        let span = |p: usize, len: usize| (p, p + len * size);
        let n = self.n;
        let reads = [
            span(self.strength.data as usize, n),
            span(self.opening.data as usize, 3 * n),
            span(self.old.data as usize, 3 * n),
        ];
        let new = span(self.new.data as usize, 3 * n);
        let traction = span(self.traction.data as usize, 3 * n);
        let apart = |a: (usize, usize), b: (usize, usize)| a.1 <= b.0 || b.1 <= a.0;
        reads.iter().all(|r| apart(*r, new) && apart(*r, traction)) && apart(new, traction)
    }

    /// Validates every array before any is touched.
    pub(super) fn check(&self) -> Result<(), i32> {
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
    pub(super) unsafe fn get(&self, p: usize, c: usize) -> T {
        // SAFETY: within the checked extent of a readable, aligned array.
        unsafe { self.data.add(self.offset(p, c)).read() }
    }
}

impl<T> Strided<*mut T> {
    /// # Safety
    /// The array was checked for `p`, `c` and the caller's contract holds.
    #[inline(always)]
    pub(super) unsafe fn set(&self, p: usize, c: usize, value: T) {
        // SAFETY: within the checked extent of a writable, aligned array.
        unsafe { self.data.add(self.offset(p, c)).write(value) }
    }
}
