//! Zero-thickness six-node cohesive elements (COH3D6-like) tying two tet
//! faces: the discrete half of HFDEM.
//!
//! The local frame comes from the *current* mid-surface of the two faces
//! (normal from A to B, first tangent along the first edge), so a rigid
//! rotation opens nothing. The opening at a point is the jump `u_B - u_A`
//! expressed in that frame; the point law is the kernel's
//! [`hfdem_kernel::CohesiveLaw`], called through its batch entry point.
//!
//! Element data, states and arithmetic are in the loop's scalar type `T`
//! ([`Real`]: f64, or f32 with `precision = "f32"`); the displacements
//! are always f64 and each jump `u_B - u_A` and mid-surface position is
//! formed in f64 before it is rounded to `T`.

use hfdem_kernel::{
    BlockInput, BlockOutput, CohesiveLaw, CohesiveState, ExtrinsicLaw, Opening, PointStatus, Real, Traction,
    integrate_block, integrate_block_scaled,
};

pub mod penalty;
pub mod rule;

pub use hfdem_kernel::element::Frame;
pub use rule::Rule;

use crate::mesh::dot;
use penalty::Penalty;

/// Integration points per facet (both rules).
pub const POINTS: usize = 3;

/// Elements per batch call of the kernel.
pub const BLOCK: usize = 16;

/// The point law of a model's cohesive elements.
#[derive(Debug, Clone, Copy)]
pub enum PointLaw<'a, T> {
    /// The paper's intrinsic law (Eqs. 1-6), elements inserted before the
    /// run, through the kernel's batch entry point and the elastic fast
    /// path.
    Intrinsic(&'a CohesiveLaw<T>),
    /// The extrinsic law (docs/theory.md#extrinsic-law) of facets inserted
    /// during the run ([`crate::solver::extrinsic`]): no elastic branch, so
    /// every element takes the kernel path, point by point.
    Extrinsic(&'a ExtrinsicLaw<T>),
    /// The intrinsic law on facets inserted during the run, each point's
    /// opening shifted by its element's [`Cohesive::offset`]
    /// (docs/theory.md#shifted-insertion), point by point through the
    /// batch entry point, never on the elastic fast path.
    Shifted(&'a CohesiveLaw<T>),
}

/// The cohesive elements of a model, structure of arrays, in the loop's
/// scalar type `T`.
#[derive(Debug, Clone)]
pub struct Cohesive<T = f64> {
    /// `[a0, a1, a2, b0, b1, b2]`: `b_k` coincides with `a_k` initially.
    pub nodes: Vec<[u32; 6]>,
    /// Reference positions of the three node pairs (mm).
    pub x0: Vec<[[T; 3]; 3]>,
    /// Weight of each integration point: reference area / 3 (mm^2).
    pub weight: Vec<T>,
    /// Normal strength of each integration point (its facet's, MPa).
    pub strength: Vec<T>,
    /// Kernel state of each integration point.
    pub state: Vec<CohesiveState<T>>,
    /// Per element: every point undamaged with its largest opening below
    /// the fast-path limit (kept up to date by [`forces`]).
    pub elastic: Vec<bool>,
    /// Per element: the square of its smallest possible onset opening,
    /// `min(delta_1^0, delta_s^0)^2` of its strength (mm^2).
    pub limit2: Vec<T>,
    /// Index of each element in the mesh's cohesive list.
    pub source: Vec<u32>,
    /// Extrinsic elements only (else empty): the traction (MPa, global
    /// frame) an element carries from its insertion until it first opens,
    /// the bulk traction on the facet scaled to the facet's strength
    /// ([`crate::solver::extrinsic`]).
    pub initial: Vec<[T; 3]>,
    /// Shifted extrinsic elements only (else empty): the local opening
    /// `(normal, shear1, shear2)` (mm) added to every point's opening, the
    /// insertion traction over the penalty `(t_n/K1, t_1/K2, t_2/K3)`
    /// ([`PointLaw::Shifted`]); zero for an element that cannot open yet.
    pub offset: Vec<[T; 3]>,
    /// Per element, the factor on both penalties (the size-scaled penalty
    /// `K1 = alpha E / h`, docs/theory.md#size-scaled-penalty); empty:
    /// every element has the law's penalties. [`Self::limit2`] is at the
    /// scaled penalty.
    pub scale: Vec<T>,
    /// Rule.
    pub integration: Rule,
}

/// Energies of a set of cohesive elements (N mm), summed in f64.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CohesiveEnergy {
    /// Recoverable elastic energy, penalty contact included.
    pub elastic: f64,
    /// Dissipated energy.
    pub dissipated: f64,
    /// Points with damage (D > 0) whose normal opening is closed: in
    /// penalty contact, where the explicit step integrates the switch from
    /// the secant (1 - D) K1 to the full K1
    /// (docs/theory.md#why-the-rate-study-stops-at-the-post-peak-drop).
    /// Counted with the energies only.
    pub damaged_closed: usize,
}

/// Counters from one force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CohesiveCounts {
    /// Points the kernel did not integrate (non-finite opening).
    pub rejected: usize,
}

impl<T: Real> Cohesive<T> {
    /// Every element, as one work unit for [`forces`] or
    /// [`forces_reference`].
    pub fn chunk(&mut self) -> CohesiveChunk<'_, T> {
        CohesiveChunk {
            nodes: &self.nodes,
            x0: &self.x0,
            weight: &self.weight,
            strength: &self.strength,
            state: &mut self.state,
            elastic: &mut self.elastic,
            limit2: &self.limit2,
            initial: &self.initial,
            offset: &self.offset,
            scale: &self.scale,
            integration: self.integration,
        }
    }

    /// Number of elements.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Element `e` has failed: every integration point has D = 1.
    pub fn failed(&self, e: usize) -> bool {
        self.state[POINTS * e..POINTS * (e + 1)]
            .iter()
            .all(|s| s.is_failed())
    }

    /// Element `e` is damaged: some integration point has D > 0.
    pub fn damaged(&self, e: usize) -> bool {
        self.state[POINTS * e..POINTS * (e + 1)]
            .iter()
            .any(|s| s.damage > T::ZERO)
    }

    /// Largest damage of element `e`.
    pub fn damage(&self, e: usize) -> f64 {
        self.state[POINTS * e..POINTS * (e + 1)]
            .iter()
            .map(|s| s.damage.to_f64())
            .fold(0.0, f64::max)
    }
}

/// Internal (resisting) forces of the elements of `chunk` at
/// displacements `u` (f64; jumps and mid-surface positions are formed in
/// f64 and rounded to `T`), added to the node forces `force` in element
/// order, updating their states; with `energy`, also their energies
/// (each point's in `T`, summed in f64).
///
/// Eq. (1) with the kernel's Eqs. (2)-(6) at each integration point: the
/// internal (resisting) force of a point traction `t` is `+w t` on B and
/// `-w t` on A, `w` = area/3 (the traction pulls B back towards A).
///
/// Elastic fast path: an element whose points are all undamaged and whose
/// point jumps are all shorter than the smallest possible onset opening
/// (`min(delta_1^0, delta_s^0)` of its strength) is linear: its traction
/// is `K2 d + (K1 - K2)(d.n) n` (just `K d` when K1 = K2, no frame at all),
/// exactly what the kernel returns there. The kernel is called, through
/// its batch entry point, only for the other elements. On the fast path
/// the kernel's `max_opening` is left at its last value: it is below the
/// smallest onset, so no damage can follow from it either way.
pub fn forces<T: Real>(
    law: PointLaw<'_, T>,
    chunk: CohesiveChunk<'_, T>,
    u: &[[f64; 3]],
    force: impl Scatter<T>,
    energy: bool,
) -> (CohesiveEnergy, CohesiveCounts) {
    forces_by::<T, BLOCK>(law, chunk, u, force, energy)
}

/// [`forces`] with kernel batches of `B` elements (its scratch arrays are
/// zeroed once per call: `B = 1` for a call on one element).
pub fn forces_by<T: Real, const B: usize>(
    law: PointLaw<'_, T>,
    chunk: CohesiveChunk<'_, T>,
    u: &[[f64; 3]],
    mut force: impl Scatter<T>,
    energy: bool,
) -> (CohesiveEnergy, CohesiveCounts) {
    let penalty = Penalty::of(&match law {
        PointLaw::Intrinsic(l) => l.params(),
        PointLaw::Extrinsic(l) => l.params(),
        PointLaw::Shifted(l) => l.params(),
    });
    let isotropic = penalty.is_isotropic();
    let rule = chunk.integration;
    let gauss = rule::gauss::<T>();
    let mut out = CohesiveEnergy::default();
    let mut counts = CohesiveCounts::default();
    let n = chunk.nodes.len();
    let mut start = 0;
    // Scratch for the elements that need the kernel.
    const { assert!(B > 0, "batches of at least one element") };
    let mut slow = [0usize; B];
    let mut frames = [Frame::default(); B];
    let mut strength = [[T::ZERO; POINTS]; B];
    let mut scale = [[T::ONE; POINTS]; B];
    let mut opening = [[Opening::default(); POINTS]; B];
    let mut old = [[CohesiveState::default(); POINTS]; B];
    let mut new = [[CohesiveState::default(); POINTS]; B];
    let mut traction = [[Traction::default(); POINTS]; B];
    let (strength, opening) = (strength.as_flattened_mut(), opening.as_flattened_mut());
    let scale = scale.as_flattened_mut();
    let scaled = !chunk.scale.is_empty();
    let (old, new, traction) = (
        old.as_flattened_mut(),
        new.as_flattened_mut(),
        traction.as_flattened_mut(),
    );
    while start < n {
        let end = (start + B).min(n);
        let mut n_slow = 0;
        for e in start..end {
            let nodes = &chunk.nodes[e];
            let ua = [0, 1, 2].map(|j| u[nodes[j] as usize]);
            let ub = [3, 4, 5].map(|j| u[nodes[j] as usize]);
            let jump = [0, 1, 2].map(|j| [0, 1, 2].map(|i| T::from_f64(ub[j][i] - ua[j][i])));
            // Reference position plus mean displacement of pair j, in f64.
            let mid =
                |j: usize, i: usize| T::from_f64(chunk.x0[e][j][i].to_f64() + 0.5 * (ua[j][i] + ub[j][i]));
            let d = rule.points(&gauss, jump);
            // Branch-free test of the three point jumps against the limit.
            let d2 = [dot(d[0], d[0]), dot(d[1], d[1]), dot(d[2], d[2])];
            let linear = chunk.elastic[e] && d2[0].max(d2[1]).max(d2[2]) < chunk.limit2[e];
            let w = chunk.weight[e];
            let c = chunk.scale.get(e).copied().unwrap_or(T::ONE);
            if linear {
                let penalty = penalty.scaled(c);
                let normal = if isotropic {
                    [T::ZERO; 3]
                } else {
                    Frame::of_triangle(&[0, 1, 2].map(|j| [0, 1, 2].map(|i| mid(j, i)))).n
                };
                let t = if isotropic {
                    d.map(|dg| penalty::isotropic(penalty.normal, dg))
                } else {
                    d.map(|dg| penalty.traction(dg, normal))
                };
                force.add(e, nodes, &rule.spread(&gauss, w, &t));
                if energy {
                    for g in 0..POINTS {
                        out.elastic += (w * penalty.energy(d2[g], dot(d[g], normal))).to_f64();
                        out.dissipated += (w * chunk.state[POINTS * e + g].dissipated).to_f64();
                    }
                }
                continue;
            }
            let frame = Frame::of_triangle(&[0, 1, 2].map(|j| [0, 1, 2].map(|i| mid(j, i))));
            let shift = match law {
                PointLaw::Shifted(_) => chunk.offset.get(e).copied(),
                _ => None,
            };
            for (g, dg) in d.iter().enumerate() {
                let q = POINTS * n_slow + g;
                opening[q] = frame.local(*dg);
                if let Some([n, s1, s2]) = shift {
                    let o = &mut opening[q];
                    o.normal += n;
                    o.shear1 += s1;
                    o.shear2 += s2;
                }
                strength[q] = chunk.strength[POINTS * e + g];
                scale[q] = c;
                old[q] = chunk.state[POINTS * e + g];
            }
            frames[n_slow] = frame;
            slow[n_slow] = e;
            n_slow += 1;
        }
        if n_slow > 0 {
            let q = POINTS * n_slow;
            let input = BlockInput {
                strength: &strength[..q],
                opening: &opening[..q],
                old: &old[..q],
            };
            let output = BlockOutput {
                new: &mut new[..q],
                traction: &mut traction[..q],
            };
            match law {
                PointLaw::Intrinsic(law) | PointLaw::Shifted(law) => {
                    let report = if scaled {
                        integrate_block_scaled(law, &scale[..q], input, output)
                    } else {
                        integrate_block(law, input, output)
                    };
                    if let Ok(r) = report {
                        counts.rejected += r.non_finite + r.invalid_strength;
                    }
                }
                PointLaw::Extrinsic(law) => {
                    for p in 0..q {
                        let o = &input.opening[p];
                        let up = law.update(input.strength[p], &input.old[p], o);
                        output.new[p] = up.state;
                        output.traction[p] = up.traction;
                        counts.rejected += usize::from(up.status != PointStatus::Ok);
                        // Not yet opened (and not closed): the traction of
                        // its insertion, so that the facet takes over the
                        // bulk's load without a gap.
                        let k = p / POINTS;
                        if up.status == PointStatus::Ok
                            && !(up.state.max_opening > T::ZERO)
                            && !(o.normal < T::ZERO)
                            && let Some(t0) = chunk.initial.get(slow[k])
                        {
                            let f = &frames[k];
                            output.traction[p] = Traction {
                                normal: dot(*t0, f.n),
                                shear1: dot(*t0, f.t1),
                                shear2: dot(*t0, f.t2),
                            };
                        }
                    }
                }
            }
            for (k, e) in slow[..n_slow].iter().enumerate() {
                let e = *e;
                let w = chunk.weight[e];
                let frame = &frames[k];
                let t = [0, 1, 2].map(|g| frame.global(&traction[POINTS * k + g]));
                force.add(e, &chunk.nodes[e], &rule.spread(&gauss, w, &t));
                let mut elastic = true;
                for g in 0..POINTS {
                    let st = new[POINTS * k + g];
                    chunk.state[POINTS * e + g] = st;
                    elastic &= (st.damage <= T::ZERO) & (st.max_opening * st.max_opening < chunk.limit2[e]);
                    if energy {
                        let o = &opening[POINTS * k + g];
                        let stored = match law {
                            // Linear in the penalties: times the scale.
                            PointLaw::Intrinsic(law) | PointLaw::Shifted(law) => {
                                scale[POINTS * k + g] * law.recoverable_energy(st.damage, o)
                            }
                            PointLaw::Extrinsic(law) => {
                                law.recoverable_energy(chunk.strength[POINTS * e + g], &st, o)
                            }
                        };
                        out.elastic += (w * stored).to_f64();
                        out.dissipated += (w * st.dissipated).to_f64();
                        out.damaged_closed += usize::from(st.damage > T::ZERO && o.normal < T::ZERO);
                    }
                }
                // An extrinsic element has no elastic branch to take.
                chunk.elastic[e] = elastic && matches!(law, PointLaw::Intrinsic(_));
            }
        }
        start = end;
    }
    (out, counts)
}

/// The reference path of [`forces`] for the intrinsic law: every element
/// of `chunk` through the kernel's six-node facet element
/// ([`hfdem_kernel::element::facet`]) one by one, no fast path, no
/// batching: its reference positions and displacements (rounded to `T`)
/// in, node forces, new states and energies out. [`forces`] and the fused
/// face loop are tested against it (`tests/tests/solver_facet_element.rs`).
/// The point weight is the element's own, area/3 from its reference
/// positions, and each element's strength its first point's.
pub fn forces_reference<T: Real + hfdem_kernel::nalgebra::Scalar>(
    law: &CohesiveLaw<T>,
    chunk: CohesiveChunk<'_, T>,
    u: &[[f64; 3]],
    mut force: impl Scatter<T>,
    energy: bool,
) -> (CohesiveEnergy, CohesiveCounts) {
    use hfdem_kernel::element::{FacetNodes, facet};
    use hfdem_kernel::nalgebra::{Point3, Vector3};
    let mut out = CohesiveEnergy::default();
    let mut counts = CohesiveCounts::default();
    for (e, nodes) in chunk.nodes.iter().enumerate() {
        let facet_nodes = FacetNodes {
            reference: chunk.x0[e].map(|p| Point3::new(p[0], p[1], p[2])),
            displacement: nodes.map(|k| {
                let v = u[k as usize];
                Vector3::new(T::from_f64(v[0]), T::from_f64(v[1]), T::from_f64(v[2]))
            }),
        };
        let old = [0, 1, 2].map(|g| chunk.state[POINTS * e + g]);
        let c = chunk.scale.get(e).copied().unwrap_or(T::ONE);
        let r = facet(
            law,
            chunk.integration,
            &facet_nodes,
            &old,
            chunk.strength[POINTS * e],
            c,
        );
        force.add(e, nodes, &r.force.map(|v| [v[0], v[1], v[2]]));
        let mut elastic = true;
        for (g, st) in r.state.iter().enumerate() {
            chunk.state[POINTS * e + g] = *st;
            elastic &= (st.damage <= T::ZERO) & (st.max_opening * st.max_opening < chunk.limit2[e]);
            counts.rejected += usize::from(r.status[g] != PointStatus::Ok);
        }
        chunk.elastic[e] = elastic;
        if energy {
            out.elastic += r.recoverable.to_f64();
            out.dissipated += r.dissipated.to_f64();
            // A closed point's normal traction is K1 d1 < 0, an open one's >= 0.
            out.damaged_closed += (0..POINTS)
                .filter(|&g| r.state[g].damage > T::ZERO && r.traction[g].normal < T::ZERO)
                .count();
        }
    }
    (out, counts)
}

/// Node forces being assembled: a slice of the model's force array that
/// starts at node `offset` (the nodes a parallel part owns, or all).
#[derive(Debug)]
pub struct NodeForces<'a, T = f64> {
    /// Forces of nodes `offset..offset + f.len()` (N).
    pub f: &'a mut [[T; 3]],
    /// First node of `f`.
    pub offset: u32,
}

/// Where an element puts its node forces: added into the node array
/// ([`NodeForces`]) or kept per element for a later gather
/// ([`SlotForces`]).
pub trait Scatter<T> {
    /// Adds `values[k]` to node `nodes[k]` of element `e` (the index in
    /// its chunk), in order.
    fn add<const N: usize>(&mut self, e: usize, nodes: &[u32; N], values: &[[T; 3]; N]);
}

impl<T: Real> Scatter<T> for NodeForces<'_, T> {
    #[inline(always)]
    fn add<const N: usize>(&mut self, _: usize, nodes: &[u32; N], values: &[[T; 3]; N]) {
        for (v, x) in nodes.iter().zip(values) {
            let f = &mut self.f[(v - self.offset) as usize];
            f[0] += x[0];
            f[1] += x[1];
            f[2] += x[2];
        }
    }
}

/// Element node forces kept in per-element slots, `N` per element of an
/// `N`-node chunk (the elements that cross parallel parts: each part's
/// nodes gather them afterwards, in slot order).
#[derive(Debug)]
pub struct SlotForces<'a, T = f64> {
    /// The slots of element `e` are `N e .. N (e + 1)`.
    pub f: &'a mut [[T; 3]],
}

impl<T: Real> Scatter<T> for SlotForces<'_, T> {
    #[inline(always)]
    fn add<const N: usize>(&mut self, e: usize, _: &[u32; N], values: &[[T; 3]; N]) {
        if let Some(slots) = self.f.get_mut(N * e..N * (e + 1)) {
            slots.copy_from_slice(values);
        }
    }
}

/// A contiguous range of cohesive elements, borrowed for one force
/// evaluation (the unit of parallel work).
#[derive(Debug)]
pub struct CohesiveChunk<'a, T = f64> {
    /// Node ids.
    pub nodes: &'a [[u32; 6]],
    /// Reference positions.
    pub x0: &'a [[[T; 3]; 3]],
    /// Point weights.
    pub weight: &'a [T],
    /// Point strengths (3 per element).
    pub strength: &'a [T],
    /// Point states (3 per element).
    pub state: &'a mut [CohesiveState<T>],
    /// Elastic flags (see [`Cohesive::elastic`]).
    pub elastic: &'a mut [bool],
    /// Fast-path limits (see [`Cohesive::limit2`]).
    pub limit2: &'a [T],
    /// Initial tractions of extrinsic elements (see [`Cohesive::initial`];
    /// empty for intrinsic ones).
    pub initial: &'a [[T; 3]],
    /// Opening offsets of shifted extrinsic elements (see
    /// [`Cohesive::offset`]; else empty).
    pub offset: &'a [[T; 3]],
    /// Penalty scales (see [`Cohesive::scale`]; empty: the law's).
    pub scale: &'a [T],
    /// Rule.
    pub integration: Rule,
}

#[cfg(test)]
mod tests {
    use super::*;
    use hfdem_kernel::{LawParams, Softening};

    fn one(integration: Rule) -> Cohesive {
        Cohesive {
            nodes: vec![[0, 1, 2, 3, 4, 5]],
            x0: vec![[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]],
            weight: vec![0.5 / 3.0],
            strength: vec![440.0; 3],
            state: vec![CohesiveState::default(); 3],
            elastic: vec![true],
            limit2: vec![(440.0f64 / 4.6e7).powi(2)],
            source: vec![0],
            initial: Vec::new(),
            offset: Vec::new(),
            scale: Vec::new(),
            integration,
        }
    }

    fn eval(c: &mut Cohesive, u: &[[f64; 3]]) -> [[f64; 3]; 6] {
        let law = CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap();
        eval_with(&law, c, u).0
    }

    /// The element's node forces and energies at `u` under `law`.
    fn eval_with(
        law: &CohesiveLaw<f64>,
        c: &mut Cohesive,
        u: &[[f64; 3]],
    ) -> ([[f64; 3]; 6], CohesiveEnergy) {
        let mut f = [[0.0; 3]; 6];
        let chunk = CohesiveChunk {
            nodes: &c.nodes,
            x0: &c.x0,
            weight: &c.weight,
            strength: &c.strength,
            state: &mut c.state,
            elastic: &mut c.elastic,
            limit2: &c.limit2,
            initial: &[],
            offset: &[],
            scale: &[],
            integration: c.integration,
        };
        let (e, _) = forces(
            PointLaw::Intrinsic(law),
            chunk,
            u,
            NodeForces { f: &mut f, offset: 0 },
            true,
        );
        (f, e)
    }

    #[test]
    fn rigid_rotation_opens_nothing_works() {
        for rule in [Rule::Nodal, Rule::Gauss] {
            let mut c = one(rule);
            // Rotate both faces by 30 degrees about x: u = R x - x.
            let (s, co) = (0.5f64, 0.75f64.sqrt());
            let rot = |p: [f64; 3]| [p[0], co * p[1] - s * p[2], s * p[1] + co * p[2]];
            let x = c.x0[0];
            let u: Vec<[f64; 3]> = (0..6)
                .map(|k| {
                    let p = x[k % 3];
                    let r = rot(p);
                    [r[0] - p[0], r[1] - p[1], r[2] - p[2]]
                })
                .collect();
            let f = eval(&mut c, &u);
            assert!(f.iter().flatten().all(|v| v.abs() < 1e-9), "{rule:?}: {f:?}");
        }
    }

    #[test]
    fn uniform_opening_gives_uniform_traction_works() {
        for rule in [Rule::Nodal, Rule::Gauss] {
            let mut c = one(rule);
            let d = 1e-6;
            let mut u = vec![[0.0; 3]; 6];
            for node in u.iter_mut().skip(3) {
                node[2] = d;
            }
            let f = eval(&mut c, &u);
            // Total internal (resisting) force on B: +K1 d A, shared equally.
            let total: f64 = f[3..].iter().map(|v| v[2]).sum();
            assert!((total - 4.6e7 * d * 0.5).abs() < 1e-9, "{total}");
            assert!((f[3][2] - f[4][2]).abs() < 1e-12 && (f[0][2] + f[3][2]).abs() < 1e-12);
        }
    }

    #[test]
    fn elastic_fast_path_is_the_kernel_below_onset_works() {
        // The same element below onset, once on the fast path and once
        // forced through the kernel (its elastic flag cleared), in both
        // rules, with K1 = K2 (no frame) and K1 != K2.
        for shear in [4.6e7, 2.0e7] {
            let mut p = LawParams::PAPER;
            p.shear_stiffness = shear;
            let law = CohesiveLaw::new(p, Softening::Linear).unwrap();
            for rule in [Rule::Nodal, Rule::Gauss] {
                let mut u = vec![[0.0; 3]; 6];
                for (k, node) in u.iter_mut().enumerate().skip(3) {
                    *node = [1e-6 * k as f64, -2e-6, 3e-6 + 1e-7 * k as f64];
                }
                let run = |elastic: bool| {
                    let mut c = one(rule);
                    c.elastic[0] = elastic;
                    let (f, e) = eval_with(&law, &mut c, &u);
                    (f, e, c.state[0].damage)
                };
                let (fast, e_fast, _) = run(true);
                let (kernel, e_kernel, damage) = run(false);
                assert_eq!(damage, 0.0, "the test must stay below onset");
                let scale = kernel.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
                assert!(scale > 0.0);
                for (a, b) in fast.iter().flatten().zip(kernel.iter().flatten()) {
                    assert!((a - b).abs() <= 1e-12 * scale, "{rule:?} K2 {shear}: {a} {b}");
                }
                assert!((e_fast.elastic - e_kernel.elastic).abs() <= 1e-12 * e_kernel.elastic);
            }
        }
    }

    #[test]
    fn damaged_points_in_contact_are_counted_works() {
        // Closed undamaged, opened past onset (damaged, open), closed
        // again (damaged, in contact): 0, 0, then every point.
        let law = CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap();
        for rule in [Rule::Nodal, Rule::Gauss] {
            let mut c = one(rule);
            let mut counts = Vec::new();
            for dz in [-1e-6, 3e-5, -1e-6] {
                let mut u = vec![[0.0; 3]; 6];
                for node in u.iter_mut().skip(3) {
                    node[2] = dz;
                }
                let (_, e) = eval_with(&law, &mut c, &u);
                counts.push(e.damaged_closed);
            }
            assert!(c.state[0].damage > 0.0 && c.state[0].damage < 1.0, "{rule:?}");
            assert_eq!(counts, [0, 0, POINTS], "{rule:?}");
        }
    }
}
