//! The C ABI of the hfdem cohesive law, built as `libhfdem_capi.a` (staticlib)
//! and `libhfdem_capi.so` (cdylib). Every symbol is defined in
//! `hfdem_kernel::ffi` (feature `capi`) and declared in
//! `kernel/include/hfdem.h`; this crate only re-exports them so that the
//! kernel itself stays a plain `no_std` rlib.

pub use hfdem_kernel::ffi::*;
