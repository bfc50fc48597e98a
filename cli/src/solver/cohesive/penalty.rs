//! The undamaged cohesive penalty, written once in global components:
//! Eq. (1) below onset (D = 0), `t = K2 d + (K1 - K2)(d.n) n`, its
//! energy `(K2 |d|^2 + (K1 - K2)(d.n)^2) / 2` per unit area, and its
//! stiffness `K1 n n^T + K2 (t1 t1^T + t2 t2^T)`.
//!
//! The kernel's point law ([`hfdem_kernel::CohesiveLaw::update`]) is the
//! reference: below onset it returns `(K1 d1, K2 d2, K2 d3)` in the
//! facet's local frame. The elastic fast paths (the element path's in
//! [`super::forces`], the face assembly's block loop in lanes) and the
//! stability estimate use the forms here; with K1 = K2 = K (the paper's
//! values, and what the face assembly requires) the traction is `K d`
//! with no frame at all ([`isotropic`]), over [`Arith`] so that scalars
//! and [`crate::solver::lanes::Lanes`] share it. The unit tests check
//! these forms against the kernel.

use hfdem_kernel::{LawParams, Real};

use super::Frame;
use crate::mesh::dot;
use crate::solver::lanes::Arith;

/// The penalty stiffnesses of a law (N/mm^3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penalty<T> {
    /// K1, normal.
    pub normal: T,
    /// K2 = K3, shear.
    pub shear: T,
}

impl<T: Real> Penalty<T> {
    /// The penalty of a law's parameters.
    pub fn of(p: &LawParams<T>) -> Self {
        Penalty {
            normal: p.normal_stiffness,
            shear: p.shear_stiffness,
        }
    }

    /// Both stiffnesses times `c` (an element's size-scaled penalty).
    pub fn scaled(&self, c: T) -> Self {
        Penalty {
            normal: c * self.normal,
            shear: c * self.shear,
        }
    }

    /// K1 = K2: the traction is [`isotropic`], the frame not needed.
    pub fn is_isotropic(&self) -> bool {
        self.normal == self.shear
    }

    /// Traction per unit area (MPa) at jump `d` (mm) across a facet of
    /// unit normal `n`: `K2 d + (K1 - K2)(d.n) n`.
    #[inline(always)]
    pub fn traction(&self, d: [T; 3], n: [T; 3]) -> [T; 3] {
        let dn = dot(d, n);
        let (k1, k2) = (self.normal, self.shear);
        [0, 1, 2].map(|i| k2 * d[i] + (k1 - k2) * dn * n[i])
    }

    /// Energy per unit area (N/mm) at a jump of squared length `d2` and
    /// normal part `dn`: `(K2 d2 + (K1 - K2) dn^2) / 2`.
    #[inline(always)]
    pub fn energy(&self, d2: T, dn: T) -> T {
        T::HALF * (self.shear * d2 + (self.normal - self.shear) * dn * dn)
    }

    /// The stiffness matrix (N/mm^3) in global components of a facet with
    /// local frame `frame`: `K1 n n^T + K2 (t1 t1^T + t2 t2^T)`.
    pub fn matrix(&self, frame: &Frame<T>) -> [[T; 3]; 3] {
        let (n, t1, t2) = (frame.n, frame.t1, frame.t2);
        [0, 1, 2].map(|i| {
            [0, 1, 2].map(|j| self.normal * n[i] * n[j] + self.shear * (t1[i] * t1[j] + t2[i] * t2[j]))
        })
    }

    /// Traction per unit area at jump `d` through the local frame:
    /// `(K1 d.n) n + (K2 d.t1) t1 + (K2 d.t2) t2`, the kernel's
    /// arithmetic below onset (the stability estimate's form).
    #[inline(always)]
    pub fn traction_in(&self, frame: &Frame<T>, d: [T; 3]) -> [T; 3] {
        let o = frame.local(d);
        frame.global(&hfdem_kernel::Traction {
            normal: self.normal * o.normal,
            shear1: self.shear * o.shear1,
            shear2: self.shear * o.shear2,
        })
    }
}

/// The isotropic penalty (K1 = K2 = K): `k d` for a stiffness `k` (`K`
/// for a traction, `w K` for a point's force), in scalars or lanes.
#[inline(always)]
pub fn isotropic<A: Arith>(k: A, d: [A; 3]) -> [A; 3] {
    [k * d[0], k * d[1], k * d[2]]
}

/// Its energy, `k |d|^2 / 2` given `half_k = k / 2` and `d2 = |d|^2`.
#[inline(always)]
pub fn isotropic_energy<A: Arith>(half_k: A, d2: A) -> A {
    half_k * d2
}

#[cfg(test)]
mod tests {
    use super::*;
    use hfdem_kernel::{CohesiveLaw, CohesiveState, Opening, Softening};

    /// A facet tilted out of every coordinate plane.
    fn frame() -> Frame<f64> {
        Frame::of_triangle(&[[0.0, 0.0, 0.0], [1.0, 0.2, 0.1], [0.3, 1.0, 0.4]])
    }

    #[test]
    fn penalty_matches_the_kernel_below_onset_works() {
        let mut p = LawParams::PAPER;
        p.shear_stiffness = 3.0e7;
        let law = CohesiveLaw::new(p, Softening::Linear).unwrap();
        let pen = Penalty::of(&p);
        let f = frame();
        for d in [[1e-7, -2e-7, 3e-7], [-2e-7, 1e-7, 1e-7], [0.0, 0.0, 4e-7]] {
            let o = f.local(d);
            let kernel = law.update(440.0, &CohesiveState::default(), &o);
            assert_eq!(kernel.state.damage, 0.0);
            let reference = f.global(&kernel.traction);
            for (a, b) in [pen.traction(d, f.n), pen.traction_in(&f, d)]
                .iter()
                .zip([reference; 2])
            {
                for i in 0..3 {
                    assert!((a[i] - b[i]).abs() <= 1e-9 * 440.0, "{a:?} {b:?}");
                }
            }
            // The matrix times d is the traction.
            let m = pen.matrix(&f);
            for i in 0..3 {
                let md = m[i][0] * d[0] + m[i][1] * d[1] + m[i][2] * d[2];
                assert!((md - reference[i]).abs() <= 1e-9 * 440.0);
            }
            let open = Opening { ..o };
            let energy = pen.energy(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], o.normal);
            let kernel_energy = law.recoverable_energy(0.0, &open);
            assert!((energy - kernel_energy).abs() <= 1e-12 * kernel_energy.abs().max(1e-12));
        }
    }

    #[test]
    fn isotropic_penalty_is_the_general_one_with_equal_stiffness_works() {
        let pen = Penalty::of(&LawParams::<f64>::PAPER);
        assert!(pen.is_isotropic());
        let f = frame();
        let d = [1e-7, -2e-7, 3e-7];
        assert_eq!(isotropic(pen.normal, d), pen.traction(d, f.n));
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        assert_eq!(isotropic_energy(0.5 * pen.normal, d2), pen.energy(d2, 0.0));
    }
}
