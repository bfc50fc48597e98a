//! The error message of `hfdem_law_init_*`, written into a caller buffer.

use core::ffi::c_char;
use core::fmt::Write;

/// A NUL-terminated, truncating writer into a caller buffer.
pub(super) struct Message {
    buf: *mut c_char,
    cap: usize,
    len: usize,
}

impl Message {
    /// # Safety
    /// `buf` must be null or writable for `len` bytes.
    pub(super) unsafe fn new(buf: *mut c_char, len: usize) -> Self {
        let cap = if buf.is_null() { 0 } else { len };
        Message { buf, cap, len: 0 }
    }

    /// Writes the terminating NUL and returns `status`.
    pub(super) fn finish(self, status: i32) -> i32 {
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
