//! The central-difference (velocity Verlet) node update, written once:
//! `v += dt (-f/m)`, `u += dt v`, prescribed components set after it
//! ([`super::constraints::constrain`]); for a whole model
//! ([`super::Model::advance`]) and fused into the face assembly's passes,
//! one tet's four nodes at a time ([`NodeUpdate`]).

use hfdem_kernel::Real;

use rayon::prelude::*;

use super::constraints::{Component, Constraints, component, constrain, constrain_scaled};
use super::lanes::{Arith, Baseline, LANES, Lanes, Simd, spread_nodes};
use super::layout::CHUNK;

/// The central difference of one component, or of four side by side in
/// [`Lanes`]: the velocity of the next half step `v - dt f / m` (`f` the
/// internal, resisting force, `inv_mass` = 1/m) and the displacement
/// `u + dt v` it carries to. Both updates below call it, so that the
/// fused and the plain step are bitwise the same.
#[inline(always)]
pub fn step<A: Arith>(dt: A, u: A, v: A, f: A, inv_mass: A) -> (A, A) {
    let v = v - dt * f * inv_mass;
    (v, u + dt * v)
}

/// A chunk of the node arrays for [`advance`]: (u, v), (1/m, f).
type NodeChunk<'a, T> = (
    (&'a mut [[f64; 3]], &'a mut [[f64; 3]]),
    (&'a [f64], &'a [[T; 3]]),
);

/// A whole model's node arrays for [`advance`].
#[derive(Debug)]
pub struct Nodes<'a, T> {
    /// Displacements (updated in place).
    pub u: &'a mut [[f64; 3]],
    /// Velocities (updated).
    pub v: &'a mut [[f64; 3]],
    /// Inverse masses.
    pub inv_mass: &'a [f64],
    /// Internal forces.
    pub force: &'a [[T; 3]],
}

/// The update of every node ([`step`] per component), then the
/// prescribed components set ([`constrain`]) from the displacements
/// they had before it, saved first. One loop over all the nodes, in
/// chunks of [`CHUNK`] (in parallel with `parallel`), that the compiler
/// vectorises, and the few constrained nodes after it.
pub fn advance<T: Real>(
    nodes: Nodes<'_, T>,
    constraints: &mut Constraints,
    dt: f64,
    v_top: f64,
    parallel: bool,
) {
    let Nodes {
        u,
        v,
        inv_mass,
        force,
    } = nodes;
    for (s, (i, _)) in constraints.saved.iter_mut().zip(&constraints.nodes) {
        *s = u[*i as usize];
    }
    let update = |((u, v), (im, f)): NodeChunk<'_, T>| {
        for (((u, v), im), f) in u.iter_mut().zip(v).zip(im).zip(f) {
            for d in 0..3 {
                (v[d], u[d]) = step(dt, u[d], v[d], f[d].to_f64(), *im);
            }
        }
    };
    if parallel {
        u.par_chunks_mut(CHUNK)
            .zip(v.par_chunks_mut(CHUNK))
            .zip(inv_mass.par_chunks(CHUNK).zip(force.par_chunks(CHUNK)))
            .for_each(update);
    } else {
        u.chunks_mut(CHUNK)
            .zip(v.chunks_mut(CHUNK))
            .zip(inv_mass.chunks(CHUNK).zip(force.chunks(CHUNK)))
            .for_each(update);
    }
    for (k, (saved, (i, flag))) in constraints.saved.iter().zip(&constraints.nodes).enumerate() {
        let i = *i as usize;
        if let (Some(v), Some(u)) = (v.get_mut(i), u.get_mut(i)) {
            constrain_scaled(*flag, dt, v_top, constraints.scale.get(k), saved, v, u);
        }
    }
}

/// A change of step from `dt_old` to `dt_new` after the forces `f(n)` of
/// the step in between: `v += (dt_old - dt_new)/2 (-f/m)` on the free
/// components, so that the next update ([`advance`] with `dt_new`) gives
/// the central difference on uneven steps,
/// `v(n+1/2) = v(n-1/2) + (dt_old + dt_new)/2 a(n)`, `u(n+1) = u(n) + dt_new v(n+1/2)`.
pub fn change_step<T: Real>(nodes: Nodes<'_, T>, bc: &[u8], dt_old: f64, dt_new: f64) {
    let half = 0.5 * (dt_old - dt_new);
    for (((v, im), f), flag) in nodes.v.iter_mut().zip(nodes.inv_mass).zip(nodes.force).zip(bc) {
        for d in 0..3 {
            if component(*flag, d) == Component::Free {
                v[d] -= half * f[d].to_f64() * im;
            }
        }
    }
}

/// The node update fused into the passes (see
/// [`crate::solver::Model::forces_then_advance`]), over one part's nodes:
/// each tet's nodes are updated as soon as their forces are complete, and
/// their prescribed components set ([`constrain`]).
#[derive(Debug)]
pub struct NodeUpdate<'a> {
    /// Time step (s).
    pub dt: f64,
    /// Prescribed z velocity of the driven nodes (mm/s).
    pub v_top: f64,
    /// The part's boundary-condition flags ([`crate::solver::bc`]).
    pub bc: &'a [u8],
    /// Per block of the part: whether any of its nodes has a flag.
    pub constrained: &'a [bool],
    /// The part's displacements before the step.
    pub u: &'a [[f64; 3]],
    /// The part's velocities (updated).
    pub v: &'a mut [[f64; 3]],
    /// The part's inverse masses.
    pub inv_mass: &'a [f64],
    /// The part's displacements after the step (written).
    pub u_next: &'a mut [[f64; 3]],
}

impl NodeUpdate<'_> {
    /// [`advance_tet`] of the part-local tet `t`, whose nodes' forces are
    /// `force[4 t .. 4 t + 4]` (the part's forces).
    pub(crate) fn tet<T: Real>(&mut self, t: usize, force: &[[T; 3]]) {
        let nodes = 4 * t..4 * t + 4;
        let (Some(u), Some(v), Some(im), Some(un), Some(f)) = (
            self.u.get(nodes.clone()).and_then(|x| x.first_chunk()),
            self.v.get_mut(nodes.clone()).and_then(|x| x.first_chunk_mut()),
            self.inv_mass.get(nodes.clone()).and_then(|x| x.first_chunk()),
            self.u_next
                .get_mut(nodes.clone())
                .and_then(|x| x.first_chunk_mut()),
            force.get(nodes.clone()).and_then(|x| x.first_chunk()),
        ) else {
            return;
        };
        advance_tet::<T, Baseline>(Baseline, self.dt, u, v, im, un, f);
        if let Some(bc) = self.bc.get(nodes) {
            for (a, flag) in bc.iter().enumerate() {
                constrain(*flag, self.dt, self.v_top, &u[a], &mut v[a], &mut un[a]);
            }
        }
    }

    /// Every node non-finite (a pass that could not run).
    pub(crate) fn poison(&mut self) {
        self.v.fill([f64::NAN; 3]);
        self.u_next.fill([f64::NAN; 3]);
    }
}

/// A full block's share of a [`NodeUpdate`] (node `4 l + a` is corner
/// `a` of lane `l`).
#[derive(Debug)]
pub(crate) struct BlockUpdate<'a> {
    /// Time step (s).
    pub(crate) dt: f64,
    /// See [`NodeUpdate::v_top`].
    pub(crate) v_top: f64,
    /// The block's flags, if any of them is set.
    pub(crate) bc: Option<&'a [u8; 4 * LANES]>,
    /// Displacements before the step.
    pub(crate) u: &'a [[f64; 3]; 4 * LANES],
    /// Velocities (updated).
    pub(crate) v: &'a mut [[f64; 3]; 4 * LANES],
    /// Inverse masses.
    pub(crate) inv_mass: &'a [f64; 4 * LANES],
    /// Displacements after the step (written).
    pub(crate) u_next: &'a mut [[f64; 3]; 4 * LANES],
}

impl BlockUpdate<'_> {
    /// [`advance_tet`] of lane `l` with the block's forces `f`.
    #[inline(always)]
    pub(crate) fn tet<T: Real, S: Simd>(&mut self, simd: S, l: usize, f: &[[T; 3]; 4 * LANES]) {
        let (u, v) = (self.u.as_chunks::<4>().0, self.v.as_chunks_mut::<4>().0);
        let (im, un) = (
            self.inv_mass.as_chunks::<4>().0,
            self.u_next.as_chunks_mut::<4>().0,
        );
        if let (Some(u), Some(v), Some(im), Some(un), Some(f)) = (
            u.get(l),
            v.get_mut(l),
            im.get(l),
            un.get_mut(l),
            f.as_chunks::<4>().0.get(l),
        ) {
            advance_tet::<T, S>(simd, self.dt, u, v, im, un, f);
        }
    }

    /// [`constrain`] of the nodes of the lanes updated by
    /// [`BlockUpdate::tet`] (`slow[l] == 0`), if the block has flags.
    #[inline(always)]
    pub(crate) fn constrain(&mut self, slow: &[u8; LANES]) {
        let Some(bc) = self.bc else {
            return;
        };
        let (u, v) = (self.u.as_chunks::<4>().0, self.v.as_chunks_mut::<4>().0);
        let un = self.u_next.as_chunks_mut::<4>().0;
        let lanes = bc.as_chunks::<4>().0.iter().zip(slow);
        for ((bc, slow), (u, (v, un))) in lanes.zip(u.iter().zip(v.iter_mut().zip(un.iter_mut()))) {
            if *slow != 0 || u32::from_ne_bytes(*bc) == 0 {
                continue;
            }
            for (a, flag) in bc.iter().enumerate() {
                constrain(*flag, self.dt, self.v_top, &u[a], &mut v[a], &mut un[a]);
            }
        }
    }
}

/// The central-difference update of one tet's four nodes with their
/// forces `f` ([`step`], prescribed components set afterwards,
/// [`constrain`]), as twelve components in three [`Lanes`], so that the
/// compiler vectorises it.
#[inline(always)]
pub(crate) fn advance_tet<T: Real, S: Simd>(
    simd: S,
    dt: f64,
    u: &[[f64; 3]; 4],
    v: &mut [[f64; 3]; 4],
    im: &[f64; 4],
    un: &mut [[f64; 3]; 4],
    f: &[[T; 3]; 4],
) {
    let dt = Lanes::splat(dt);
    // Components 4k .. 4k + 4 of the twelve (node = component / 3).
    let (u, v) = (u.as_flattened(), v.as_flattened_mut());
    let (un, f) = (un.as_flattened_mut(), f.as_flattened());
    let im: [Lanes<f64>; 3] = spread_nodes(simd, im);
    for (k, im) in im.into_iter().enumerate() {
        let lanes = |x: &[f64]| Lanes(core::array::from_fn(|l| x[4 * k + l]));
        let f = Lanes(core::array::from_fn(|l| f[4 * k + l].to_f64()));
        let (vk, uk) = step(dt, lanes(u), lanes(v), f, im);
        v[4 * k..4 * k + 4].copy_from_slice(&vk.0);
        un[4 * k..4 * k + 4].copy_from_slice(&uk.0);
    }
}
