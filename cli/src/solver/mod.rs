//! The explicit solver, in three layers (drawn in `ARCHITECTURE.md`).
//!
//! - Bottom, the data layout and the time integration: [`layout`] (the
//!   parallel parts, the energy account), [`constraints`] (boundary
//!   conditions of the nodes), [`central_difference`] (the node update
//!   with its prescribed components, written once), [`lanes`] (four
//!   elements side by side, and the AVX2 data movement) and [`team`] (the
//!   threads of the parallel passes).
//! - Middle, the force contributors, each with one scalar reference
//!   implementation of its physics and the fast paths tested against it:
//!   [`solid`] (bulk tets; the same formula over scalars and lanes),
//!   [`cohesive`] (cohesive facets through the kernel's point law, with
//!   the undamaged penalty in [`cohesive::penalty`] and the facet rules
//!   in [`cohesive::rule`]) and [`faces`] (the fused owner-computes
//!   assembly of a fully split mesh, tets and facets four at a time);
//!   any other force joins as a [`contributor::Contributor`]: the rigid
//!   [`platen`] and the fragment-fragment [`contact`].
//! - Top, the model: [`model`] (what it holds, and its conversion to
//!   f32), [`build`] (its construction from a cohesive mesh, in named
//!   steps), [`assembly`] (which contributor computes which forces, and
//!   the step `forces -> node update`) and [`stability`] (the critical
//!   time step).
//!
//! A layer imports only from the layers below it; the explicit loop
//! that drives the model (and its outputs) is in [`crate::run`].
//!
//! The model is cut into a fixed number of *parts* (set by the mesh size,
//! never by the thread count): contiguous ranges of tets that own a
//! contiguous range of nodes. A part's tets and cohesive elements that
//! touch only its own nodes are assembled in parallel with the other
//! parts, each into its own slice of the force array. An element that
//! crosses parts belongs to the lowest part it touches, which computes
//! its node forces into the element's own *slots*; a second parallel pass
//! then has every part gather the slots of its nodes, in slot order.
//! Every node's force is therefore summed in the same order on any number
//! of threads, and the result is bitwise the same, with no serial phase.
//! Sums over the model (reactions, energies) are taken per part and then
//! in part order.
//!
//! The model is generic over the scalar type `T` of its elements
//! ([`Model<f32>`] for `precision = "f32"`, see
//! [`crate::scene::Precision`]): tet geometry, cohesive data and states,
//! the point law and the node forces are in `T`; the node displacements
//! and velocities, the masses, and every sum over the model are f64. The
//! model is built, and its time step estimated, in f64; [`Model::cast`]
//! then rounds it to `T`.

pub mod assembly;
pub mod build;
pub mod central_difference;
pub mod checkpoint;
pub mod cohesive;
pub mod constraints;
pub mod contact;
pub mod contributor;
pub mod extrinsic;
pub mod faces;
pub mod lanes;
pub mod layout;
pub mod model;
pub mod platen;
pub mod solid;
pub mod stability;
pub mod team;

pub use build::ModelSpec;
pub use constraints::bc;
pub use layout::{CHUNK, Energy, PARALLEL_PARTS, PART_TETS, Part};
pub use model::Model;
