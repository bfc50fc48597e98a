//! Four elements at a time: [`Lanes`], a plain `[T; 4]` with lane-wise
//! arithmetic, and [`Arith`], the arithmetic the element formulas need,
//! implemented by the scalars and by [`Lanes`].
//!
//! The element formulas of [`crate::solid`] are written once over
//! [`Arith`]; with [`Lanes`] they compute four tets side by side. Every
//! lane does exactly the operations of the scalar formula, in the same
//! order (no fused multiply-add), so a lane's result is bitwise the
//! scalar one whatever vector instructions the compiler picks: SSE2 in
//! the x86-64 baseline, AVX2 in the functions compiled for it and chosen
//! at run time ([`Isa`]).

#[cfg(target_arch = "x86_64")]
pub mod avx2;

use core::ops::{Add, Mul, Sub};

use hfdem_kernel::Real;

/// Lanes per vector.
pub const LANES: usize = 4;

/// The arithmetic of the element formulas: `+ - *` and two constants.
pub trait Arith: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// 0.
    const ZERO: Self;
    /// 0.5.
    const HALF: Self;
}

impl<T: Real> Arith for T {
    const ZERO: Self = <T as Real>::ZERO;
    const HALF: Self = <T as Real>::HALF;
}

/// Four values of `T`, one per element, operated on lane by lane.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct Lanes<T>(pub [T; LANES]);

impl<T: Real> Lanes<T> {
    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(x: T) -> Self {
        Lanes([x; LANES])
    }

    /// Lane-wise larger value (NaN-free inputs).
    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        let (a, b) = (self.0, other.0);
        Lanes([a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2]), a[3].max(b[3])])
    }

    /// Lane-wise 1 where `self < other`, 0 elsewhere (false for NaN): a
    /// mask to multiply by, compiled branch-free (compare and AND).
    #[inline(always)]
    pub fn lt_one(self, other: Self) -> Self {
        let (a, b) = (self.0, other.0);
        let (one, zero) = (<T as Real>::ONE, <T as Real>::ZERO);
        Lanes([
            if a[0] < b[0] { one } else { zero },
            if a[1] < b[1] { one } else { zero },
            if a[2] < b[2] { one } else { zero },
            if a[3] < b[3] { one } else { zero },
        ])
    }

    /// Sum of the lanes `..n`, in lane order, in f64.
    #[inline(always)]
    pub fn sum_f64(self, n: usize) -> f64 {
        self.0.iter().take(n).fold(0.0, |s, v| s + v.to_f64())
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<T: Real> $trait for Lanes<T> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                let (a, b) = (self.0, o.0);
                Lanes([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);

impl<T: Real> Arith for Lanes<T> {
    const ZERO: Self = Lanes([<T as Real>::ZERO; LANES]);
    const HALF: Self = Lanes([<T as Real>::HALF; LANES]);
}

/// Instruction set the element loops run with. The default build targets
/// the x86-64 baseline (SSE2); [`Isa::detect`] picks AVX2 where the CPU
/// has it. Both give bitwise the same results (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Isa {
    /// Whatever the build targets (SSE2 on x86-64).
    Baseline,
    /// 256-bit AVX2 vectors (x86-64 CPUs since 2013).
    Avx2,
}

impl Isa {
    /// The best this CPU runs.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return Isa::Avx2;
        }
        Isa::Baseline
    }

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
        }
    }

    /// True if this CPU can run it.
    pub fn available(self) -> bool {
        match self {
            Isa::Baseline => true,
            Isa::Avx2 => Isa::detect() == Isa::Avx2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_match_scalars() {
        let a = Lanes([1.0, -2.0, 3.5, 0.25]);
        let b = Lanes([0.5, 4.0, -1.0, 0.25]);
        let s = a * b - a + b;
        for l in 0..LANES {
            assert_eq!(s.0[l], a.0[l] * b.0[l] - a.0[l] + b.0[l]);
        }
        assert_eq!(a.max(b).0, [1.0, 4.0, 3.5, 0.25]);
        assert_eq!(a.lt_one(b).0, [0.0, 1.0, 0.0, 0.0]);
        assert_eq!(a.sum_f64(2), -1.0);
        assert!(Isa::Baseline.available());
    }
}
