//! Forces beyond the tets and the cohesive facets (contact, platens,
//! body forces, ...): how a new force joins the model with no edit of the
//! block loop, the node update or the explicit loop.
//!
//! A [`Contributor`] adds its internal (resisting) node forces after the
//! tets and facets have been assembled ([`crate::solver::Model::compute_forces`]),
//! reports what it stores in the energy account ([`Energy::other`]), and
//! its stiffness to the stable-step estimate
//! ([`crate::solver::stability`]). A model with a contributor takes every
//! step unfused (forces, then the node update), since the face assembly's
//! fused pass sees only its own forces.
//!
//! [`Energy::other`]: crate::solver::Energy::other

use hfdem_kernel::Real;

/// Where a contributor adds node forces: the model's force array, in its
/// scalar type.
pub trait NodeForceSink {
    /// Adds `f` (N) to node `node`'s force (nothing for a node it does
    /// not have).
    fn add(&mut self, node: usize, f: [f64; 3]);
}

/// The model's force array as a [`NodeForceSink`].
#[derive(Debug)]
pub struct ForceArray<'a, T>(pub &'a mut [[T; 3]]);

impl<T: Real> NodeForceSink for ForceArray<'_, T> {
    fn add(&mut self, node: usize, f: [f64; 3]) {
        if let Some(x) = self.0.get_mut(node) {
            for d in 0..3 {
                x[d] += T::from_f64(f[d]);
            }
        }
    }
}

/// A force contributor (see the module docs). It owns its state (a
/// contact's active pairs, say); the model clones it with the model.
pub trait Contributor: core::fmt::Debug + Send + Sync {
    /// Adds its internal (resisting) forces at displacements `u` (mm) to
    /// `force`; with `energy`, returns what it stores and dissipates
    /// (N mm), else 0.
    fn add_forces(&mut self, u: &[[f64; 3]], force: &mut dyn NodeForceSink, energy: bool) -> f64;
    /// Moves whatever it drives by one step `dt` (s), after the nodes
    /// moved ([`crate::solver::Model::advance`]); nothing by default.
    fn advance(&mut self, _dt: f64) {}
    /// Work done on the model by what it drives so far (N mm), booked on
    /// the supplied side of the balance ([`crate::solver::Energy::driven`]);
    /// 0 by default.
    fn work(&self) -> f64 {
        0.0
    }
    /// The load a driven contributor carries and how far it has moved:
    /// a platen's normal reaction (N) and travel (mm), what a compression
    /// test records; `None` (the default) for a contributor that drives
    /// nothing.
    fn load(&self) -> Option<(f64, f64)> {
        None
    }
    /// Adds `K z` of its linearisation at rest to `out` (the power
    /// iteration of the critical step).
    fn stiffness_apply(&self, z: &[[f64; 3]], out: &mut [[f64; 3]]);
    /// Adds the absolute row sums of that `K` to `rows` (the Gershgorin
    /// bound of the critical step).
    fn stiffness_rows(&self, rows: &mut [[f64; 3]]);
    /// A copy of it.
    fn boxed(&self) -> Box<dyn Contributor>;
}

/// The contributors of a model, in the order they add their forces.
#[derive(Debug, Default)]
pub struct Contributors(Vec<Box<dyn Contributor>>);

impl Clone for Contributors {
    fn clone(&self) -> Self {
        Contributors(self.0.iter().map(|c| c.boxed()).collect())
    }
}

impl Contributors {
    /// Adds one, after the others.
    pub fn push(&mut self, c: Box<dyn Contributor>) {
        self.0.push(c);
    }

    /// True if there are none (the default: the paper's scene).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Every contributor's forces added to `force`, in order; their energy.
    pub fn add_forces<T: Real>(&mut self, u: &[[f64; 3]], force: &mut [[T; 3]], energy: bool) -> f64 {
        let mut sink = ForceArray(force);
        self.0
            .iter_mut()
            .map(|c| c.add_forces(u, &mut sink, energy))
            .sum()
    }

    /// Every contributor's [`Contributor::advance`], in order.
    pub fn advance(&mut self, dt: f64) {
        for c in &mut self.0 {
            c.advance(dt);
        }
    }

    /// The sum of their [`Contributor::work`], in order.
    pub fn work(&self) -> f64 {
        self.0.iter().map(|c| c.work()).sum()
    }

    /// Every contributor's [`Contributor::load`], in order, for those that
    /// have one.
    pub fn loads(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.0.iter().filter_map(|c| c.load())
    }

    /// See [`Contributor::stiffness_apply`].
    pub fn stiffness_apply(&self, z: &[[f64; 3]], out: &mut [[f64; 3]]) {
        for c in &self.0 {
            c.stiffness_apply(z, out);
        }
    }

    /// See [`Contributor::stiffness_rows`].
    pub fn stiffness_rows(&self, rows: &mut [[f64; 3]]) {
        for c in &self.0 {
            c.stiffness_rows(rows);
        }
    }
}
