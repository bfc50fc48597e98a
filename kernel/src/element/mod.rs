//! The six-node cohesive facet element (COH3D6-like: two triangles A and
//! B, three node pairs), as a pure function around the point law, so that
//! a host code needs no kinematics of its own (docs/theory.md#cohesive-law-eqs-1-6,
//! #facet-integration-nodal-versus-gauss).
//!
//! Its parts: the local frame of the current mid-surface and the
//! jump-to-opening map (`frame`), the two integration rules, nodal
//! (Newton-Cotes) and 3-point Gauss (`rule`), and the element update
//! itself (`facet`): node positions and point states in; node forces,
//! point tractions, new states, energies and the stiffness bound of the
//! stable step out. The API speaks `nalgebra` (`Point3`, `Vector3`,
//! `Matrix3`, no_std); the arithmetic underneath is on plain arrays, the
//! form hfdem's own loop keeps its elements in.

mod facet;
mod frame;
mod rule;

pub use facet::{FacetNodes, FacetResponse, facet};
pub use frame::{Frame, cross, dot};
pub use rule::{GAUSS, Rule, gauss};
