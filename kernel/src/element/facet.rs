//! The update of one six-node cohesive facet: kinematics (jumps, frame of
//! the current mid-surface), the point law at the three points of the
//! rule, and the node forces, energies and stable-step stiffness back.

use nalgebra::{Matrix3, Point3, Scalar, Vector3};

use super::frame::{Frame, cross, dot};
use super::rule::{Rule, gauss};
use crate::law::{CohesiveLaw, CohesiveState, PointStatus, Traction};
use crate::real::Real;

/// The nodes of a facet: the reference positions of its three node pairs
/// (sides A and B coincide there) and the displacements of its six nodes
/// `a0, a1, a2, b0, b1, b2`, `b_k` paired with `a_k`; the pairs run
/// counter-clockwise seen from B, so the normal points from A to B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FacetNodes<T: Scalar> {
    /// Reference positions of node pairs 0, 1, 2 (mm).
    pub reference: [Point3<T>; 3],
    /// Displacements of `a0, a1, a2, b0, b1, b2` (mm).
    pub displacement: [Vector3<T>; 6],
}

/// What [`facet`] hands back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FacetResponse<T: Scalar> {
    /// Internal (resisting) forces on `a0, a1, a2, b0, b1, b2` (N): the
    /// tractions pull B back towards A; the six sum to zero.
    pub force: [Vector3<T>; 6],
    /// Local traction at each point (MPa): normal, shear 1, shear 2.
    pub traction: [Traction<T>; 3],
    /// New state of each point.
    pub state: [CohesiveState<T>; 3],
    /// Status of each point (a rejected point keeps its state, zero traction).
    pub status: [PointStatus; 3],
    /// Energy dissipated by the facet so far (N mm): sum of w G over points.
    pub dissipated: T,
    /// Recoverable (elastic) energy stored in the facet (N mm).
    pub recoverable: T,
    /// Stiffness (N/mm) of the spring between a node and its partner that
    /// bounds the facet in its next step: `w c max_g k_max(D_g)` with the
    /// point weight `w` = area/3, the penalty scale `c` and
    /// `k_max = max(K1, (1 - D) K2)` ([`CohesiveLaw::stiffness_bound`]).
    /// In both rules each of the six node rows of the facet's stiffness
    /// has an absolute sum of at most twice this (the Gershgorin bound).
    pub pair_stiffness: T,
    /// Rows: the unit normal (A to B) and the two tangents of the current
    /// mid-surface, the frame the tractions are in.
    pub frame: Matrix3<T>,
    /// Reference area (mm^2).
    pub area: T,
}

impl<T: Real + Scalar> FacetResponse<T> {
    /// Critical central-difference step (s) of a node pair of lumped
    /// masses `mass_a`, `mass_b` (t) across this facet:
    /// `2 sqrt(m_a m_b / ((m_a + m_b) k))` with k = [`Self::pair_stiffness`];
    /// `None` unless both masses are finite and positive. The facet alone:
    /// a host takes the smaller of it and its solid elements' steps
    /// (docs/theory.md#eq-9-stable-time-step).
    pub fn stable_step(&self, mass_a: T, mass_b: T) -> Option<T> {
        let ok = mass_a.is_finite() && mass_b.is_finite() && mass_a > T::ZERO && mass_b > T::ZERO;
        let k = self.pair_stiffness;
        if !(ok && k.is_finite() && k > T::ZERO) {
            return None;
        }
        let reduced = mass_a / (T::ONE + mass_a / mass_b);
        Some((T::ONE + T::ONE) * (reduced / k).sqrt())
    }
}

fn array<T: Scalar + Copy>(v: &Vector3<T>) -> [T; 3] {
    [v[0], v[1], v[2]]
}

/// Eqs. (1)-(6) on a six-node facet: the jump `u_B - u_A` of each node
/// pair, the frame of the current mid-surface (reference position plus
/// the mean displacement of each pair: a rigid rotation opens nothing),
/// the jumps at the rule's three points written in that frame as local
/// openings, the point law ([`CohesiveLaw::update_scaled`], penalties
/// times `scale`; 1 for the law's own) with the facet's normal strength
/// `strength` (MPa), and the point tractions spread back to the nodes
/// with the weight `w` = reference area / 3 per point.
///
/// Bit for bit what hfdem's own loop computes for a facet off its
/// elastic fast path. Never panics; a degenerate facet (zero area) gives
/// non-finite openings, which the law rejects point by point
/// ([`PointStatus::NonFinite`]: state kept, zero traction and no force
/// from that point).
pub fn facet<T: Real + Scalar>(
    law: &CohesiveLaw<T>,
    rule: Rule,
    nodes: &FacetNodes<T>,
    state: &[CohesiveState<T>; 3],
    strength: T,
    scale: T,
) -> FacetResponse<T> {
    let x0 = nodes.reference.map(|p| [p[0], p[1], p[2]]);
    let u = nodes.displacement.map(|v| array(&v));
    let jump = [0, 1, 2].map(|j| [0, 1, 2].map(|i| u[3 + j][i] - u[j][i]));
    let half = T::HALF;
    let mid = [0, 1, 2].map(|j| [0, 1, 2].map(|i| x0[j][i] + half * (u[j][i] + u[3 + j][i])));
    let frame = Frame::of_triangle(&mid);
    let e1 = [0, 1, 2].map(|i| x0[1][i] - x0[0][i]);
    let e2 = [0, 1, 2].map(|i| x0[2][i] - x0[0][i]);
    let normal = cross(e1, e2);
    let area = half * dot(normal, normal).sqrt();
    let w = area / T::from_f64(3.0);
    let g = gauss::<T>();
    let d = rule.points(&g, jump);
    let mut traction = [Traction::default(); 3];
    let mut new = *state;
    let mut status = [PointStatus::Ok; 3];
    let (mut dissipated, mut recoverable, mut k_max) = (T::ZERO, T::ZERO, T::ZERO);
    for p in 0..3 {
        let opening = frame.local(d[p]);
        let up = if scale == T::ONE {
            law.update(strength, &state[p], &opening)
        } else {
            law.update_scaled(strength, scale, &state[p], &opening)
        };
        traction[p] = up.traction;
        new[p] = up.state;
        status[p] = up.status;
        dissipated += w * up.state.dissipated;
        recoverable += w * (scale * law.recoverable_energy(up.state.damage, &opening));
        k_max = k_max.max(law.stiffness_bound(up.state.damage));
    }
    // A rejected point carries no traction, also in a non-finite frame.
    let t = [0, 1, 2].map(|p| match status[p] {
        PointStatus::Ok => frame.global(&traction[p]),
        _ => [T::ZERO; 3],
    });
    let f = rule.spread(&g, w, &t);
    FacetResponse {
        force: f.map(|v| Vector3::new(v[0], v[1], v[2])),
        traction,
        state: new,
        status,
        dissipated,
        recoverable,
        pair_stiffness: w * scale * k_max,
        frame: Matrix3::new(
            frame.n[0],
            frame.n[1],
            frame.n[2],
            frame.t1[0],
            frame.t1[1],
            frame.t1[2],
            frame.t2[0],
            frame.t2[1],
            frame.t2[2],
        ),
        area,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::{LawParams, Softening};

    fn len(v: &Vector3<f64>) -> f64 {
        v.dot(v).sqrt()
    }

    fn law() -> CohesiveLaw<f64> {
        CohesiveLaw::new(LawParams::PAPER, Softening::Linear).unwrap()
    }

    /// A right triangle of legs 1 (area 1/2) in the plane z = 0, with B's
    /// nodes displaced by `ub` and A's by `ua`.
    fn nodes(ua: [f64; 3], ub: [f64; 3]) -> FacetNodes<f64> {
        FacetNodes {
            reference: [
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            displacement: [ua, ua, ua, ub, ub, ub].map(|v| Vector3::new(v[0], v[1], v[2])),
        }
    }

    #[test]
    fn uniform_opening_gives_k1_d_area_works() {
        let d = 1e-6;
        for rule in [Rule::Nodal, Rule::Gauss] {
            let r = facet(
                &law(),
                rule,
                &nodes([0.0; 3], [0.0, 0.0, d]),
                &[CohesiveState::default(); 3],
                440.0,
                1.0,
            );
            assert!((r.area - 0.5).abs() < 1e-15);
            let on_b: f64 = r.force[3..].iter().map(|f| f[2]).sum();
            assert!((on_b - 4.6e7 * d * 0.5).abs() < 1e-9, "{rule:?}: {on_b}");
            let total = r.force.iter().fold(Vector3::zeros(), |a, f| a + f);
            assert!(len(&total) < 1e-12, "{rule:?}: forces sum to {total}");
            assert!(r.traction.iter().all(|t| (t.normal - 4.6e7 * d).abs() < 1e-6));
            assert_eq!(r.frame.row(0).transpose(), Vector3::new(0.0, 0.0, 1.0));
            let stored = 0.5 * 4.6e7 * d * d * 0.5;
            assert!((r.recoverable - stored).abs() < 1e-12 * stored, "{rule:?}");
            let k = 4.6e7 * 0.5 / 3.0;
            assert!((r.pair_stiffness - k).abs() <= 1e-15 * k);
        }
    }

    #[test]
    fn rigid_translation_and_rotation_open_nothing_works() {
        // A translation of both sides: no jump, no force.
        let r = facet(
            &law(),
            Rule::Gauss,
            &nodes([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]),
            &[CohesiveState::default(); 3],
            440.0,
            1.0,
        );
        assert!(r.force.iter().all(|f| len(f) == 0.0));
        // A rotation of both sides by 30 degrees about x.
        let (s, c) = (0.5f64, 0.75f64.sqrt());
        let mut n = nodes([0.0; 3], [0.0; 3]);
        for k in 0..6 {
            let p = n.reference[k % 3];
            let q = Vector3::new(p[0], c * p[1] - s * p[2], s * p[1] + c * p[2]);
            n.displacement[k] = q - p.coords;
        }
        let r = facet(
            &law(),
            Rule::Nodal,
            &n,
            &[CohesiveState::default(); 3],
            440.0,
            1.0,
        );
        assert!(r.force.iter().all(|f| len(f) < 1e-9), "{:?}", r.force);
    }

    #[test]
    fn failure_and_stable_step_work() {
        // Mode I past the final opening 2 G1c / s: failed, no traction,
        // the Eq. (5) toughness dissipated on the area, K1 still bounds.
        let law = law();
        let dc = 2.0 * 0.04 / 440.0;
        let mut state = [CohesiveState::default(); 3];
        for i in 1..=200 {
            let d = 1.1 * dc * f64::from(i) / 200.0;
            state = facet(
                &law,
                Rule::Nodal,
                &nodes([0.0; 3], [0.0, 0.0, d]),
                &state,
                440.0,
                1.0,
            )
            .state;
        }
        let r = facet(
            &law,
            Rule::Nodal,
            &nodes([0.0; 3], [0.0, 0.0, 1.1 * dc]),
            &state,
            440.0,
            1.0,
        );
        assert!(r.state.iter().all(|s| s.damage == 1.0));
        assert!(r.force.iter().all(|f| len(f) == 0.0));
        assert!((r.dissipated - 0.04 * 0.5).abs() < 1e-12, "{}", r.dissipated);
        let m = 1e-9;
        let dt = r.stable_step(m, m).unwrap();
        assert!((dt - 2.0 * (0.5 * m / r.pair_stiffness).sqrt()).abs() < 1e-20);
        assert_eq!(r.stable_step(0.0, m), None);
        // A degenerate facet: rejected points, no force, no panic.
        let mut flat = nodes([0.0; 3], [0.0, 0.0, 1e-6]);
        flat.reference[2] = Point3::new(2.0, 0.0, 0.0);
        let r = facet(
            &law,
            Rule::Gauss,
            &flat,
            &[CohesiveState::default(); 3],
            440.0,
            1.0,
        );
        assert!(r.status.iter().all(|s| *s != PointStatus::Ok));
        assert!(r.force.iter().all(|f| f.iter().all(|v| v.is_finite())));
    }

    #[test]
    fn f32_agrees_with_f64_works() {
        let law32 = CohesiveLaw::new(LawParams::PAPER.cast::<f32>(), Softening::Linear).unwrap();
        let n64 = nodes([1e-7, -2e-7, 0.0], [3e-7, 1e-7, 1.5e-5]);
        let n32 = FacetNodes {
            reference: n64.reference.map(|p| p.cast::<f32>()),
            displacement: n64.displacement.map(|v| v.cast::<f32>()),
        };
        let a = facet(
            &law(),
            Rule::Gauss,
            &n64,
            &[CohesiveState::default(); 3],
            440.0,
            1.0,
        );
        let b = facet(
            &law32,
            Rule::Gauss,
            &n32,
            &[CohesiveState::default(); 3],
            440.0,
            1.0,
        );
        assert!(a.state[0].damage > 0.0, "the test must damage");
        for (x, y) in a.force.iter().zip(&b.force) {
            assert!(len(&(x - y.cast::<f64>())) <= 1e-5 * len(x).max(1e-3), "{x} {y}");
        }
    }
}
