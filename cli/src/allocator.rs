//! The global allocator of the `hfdem` binary and the benches: the
//! system's, with every block of a page or more aligned to a cache line.
//!
//! The node arrays (`[f64; 3]` per node, so 8-byte aligned as a type)
//! are read and written a block of four tets at a time: sixteen nodes,
//! 384 bytes, six cache lines exactly. When an array starts on a line,
//! none of the loop's vector loads and stores straddles two lines; the
//! system allocator puts large blocks 16 bytes past a page, where half of
//! them do.

// A global allocator is unsafe by contract (`GlobalAlloc`).
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};

/// A cache line (bytes).
pub const LINE: usize = 64;

/// Blocks of this many bytes or more are aligned to [`LINE`].
pub const LARGE: usize = 4096;

/// See the module documentation.
#[derive(Debug, Clone, Copy, Default)]
pub struct LineAligned;

/// The layout asked of the system for `layout` (a pure function, so that
/// a block is freed with the layout it was allocated with).
fn widened(layout: Layout) -> Layout {
    if layout.size() >= LARGE && layout.align() < LINE {
        Layout::from_size_align(layout.size(), LINE).unwrap_or(layout)
    } else {
        layout
    }
}

// SAFETY: every call is forwarded to `System` with `widened(layout)`,
// which has the caller's size and at least its alignment, and a block is
// always returned to `System` with the layout it was allocated with
// (`realloc` moves it by hand when the widening changes).
unsafe impl GlobalAlloc for LineAligned {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: `widened` keeps the non-zero size of `layout`.
        unsafe { System.alloc(widened(layout)) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as in `alloc`.
        unsafe { System.alloc_zeroed(widened(layout)) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `widened(layout)`.
        unsafe { System.dealloc(ptr, widened(layout)) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let old = widened(layout);
        let Ok(new) = Layout::from_size_align(new_size, layout.align()).map(widened) else {
            return core::ptr::null_mut();
        };
        if new.align() == old.align() {
            // SAFETY: `ptr` is `System`'s with layout `old`; the caller
            // promises a valid non-zero `new_size`.
            return unsafe { System.realloc(ptr, old, new_size) };
        }
        // SAFETY: `new` has a non-zero size; the copy stays inside both
        // blocks; `ptr` is freed with the layout it was allocated with.
        unsafe {
            let moved = System.alloc(new);
            if !moved.is_null() {
                core::ptr::copy_nonoverlapping(ptr, moved, layout.size().min(new_size));
                System.dealloc(ptr, old);
            }
            moved
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_blocks_start_on_a_line_and_keep_their_bytes() {
        let a = LineAligned;
        let layout = Layout::array::<[f64; 3]>(1000).unwrap();
        // SAFETY: non-zero sizes; each block is freed once, by `a`, with
        // its current layout.
        unsafe {
            let p = a.alloc(layout);
            assert!(!p.is_null() && (p as usize).is_multiple_of(LINE), "{p:?}");
            for i in 0..layout.size() {
                *p.add(i) = i as u8;
            }
            // Shrunk below LARGE (moved to a plainly aligned block), then
            // grown past it again (moved back onto a line).
            let q = a.realloc(p, layout, 100);
            assert!(!q.is_null());
            let small = Layout::from_size_align(100, layout.align()).unwrap();
            let r = a.realloc(q, small, 20_000);
            assert!(!r.is_null() && (r as usize).is_multiple_of(LINE), "{r:?}");
            for i in 0..100 {
                assert_eq!(*r.add(i), i as u8, "byte {i}");
            }
            a.dealloc(r, Layout::from_size_align(20_000, layout.align()).unwrap());
        }
    }
}
