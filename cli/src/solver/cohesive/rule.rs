//! The two facet rules, nodal (Newton-Cotes) and 3-point Gauss: the
//! kernel's ([`hfdem_kernel::element`]), so that hfdem's loop and a host
//! code calling the kernel's facet element share one definition
//! (docs/theory.md#facet-integration-nodal-versus-gauss).

pub use hfdem_kernel::element::{GAUSS, Rule, gauss};
