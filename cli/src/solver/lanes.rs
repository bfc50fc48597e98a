//! Four elements at a time: [`Lanes`], a plain `[T; 4]` with lane-wise
//! arithmetic, and [`Arith`], the arithmetic the element formulas need,
//! implemented by the scalars and by [`Lanes`].
//!
//! The element formulas of [`crate::solver::solid`] are written once over
//! [`Arith`]; with [`Lanes`] they compute four tets side by side. Every
//! lane does exactly the operations of the scalar formula, in the same
//! order (no fused multiply-add), so a lane's result is bitwise the
//! scalar one whatever vector instructions the compiler picks: SSE2 in
//! the x86-64 baseline, AVX2 in the functions compiled for it and chosen
//! at run time ([`Isa`]).

#[cfg(target_arch = "x86_64")]
pub mod avx2;

use core::any::Any;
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

/// Instruction set the element loops run with, as asked for (by
/// [`Isa::detect`] or a benchmark). The default build targets the x86-64
/// baseline (SSE2); AVX2 is used where the CPU has it. Both give bitwise
/// the same results (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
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
        if Avx2::detect().is_some() {
            Isa::Avx2
        } else {
            Isa::Baseline
        }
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
            Isa::Avx2 => Avx2::detect().is_some(),
        }
    }
}

/// Proof that this CPU runs AVX2: a zero-sized token that only
/// [`Avx2::detect`] makes, and only where the CPU has AVX2. Code that
/// holds one may call the AVX2 functions of [`avx2`].
#[derive(Debug, Clone, Copy)]
pub struct Avx2(());

impl Avx2 {
    /// The token, if this CPU has AVX2.
    pub fn detect() -> Option<Self> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return Some(Avx2(()));
        }
        None
    }
}

/// The x86-64 baseline (or whatever the build targets): no proof needed.
#[derive(Debug, Clone, Copy, Default)]
pub struct Baseline;

/// The instruction set of a block loop, as a type: [`Baseline`] or
/// [`Avx2`]. The loops are generic over it, and branch on
/// [`Simd::avx2`], which is a constant of the type.
pub trait Simd: Copy {
    /// The AVX2 token, if this instruction set has one.
    fn avx2(self) -> Option<Avx2>;
}

impl Simd for Baseline {
    #[inline(always)]
    fn avx2(self) -> Option<Avx2> {
        None
    }
}

impl Simd for Avx2 {
    #[inline(always)]
    fn avx2(self) -> Option<Avx2> {
        Some(self)
    }
}

/// A buffer on the stack aligned to a cache line, so that its vector
/// loads and stores never straddle two lines.
#[repr(C, align(64))]
pub(crate) struct LineAligned<X>(pub(crate) X);

/// The block's forces (`f[a][i]`, lane `l`) written to its nodes (node
/// `4 l + a`): 4 x 4 transposes in AVX2, lane by lane otherwise.
#[allow(unsafe_code)] // The AVX2 data movement of `avx2`.
#[inline(always)]
pub(crate) fn store_corners<T: Real, S: Simd>(
    simd: S,
    f: &[[Lanes<T>; 3]; 4],
    out: &mut [[T; 3]; 4 * LANES],
) {
    // Stored lane by lane first: whole vectors, which is what makes the
    // compiler vectorise the arithmetic across lanes (it vectorises from
    // the stores back), then transposed to nodes.
    let mut lanes = LineAligned([[Lanes([T::ZERO; LANES]); 3]; 4]);
    for (x, fa) in lanes.0.iter_mut().zip(f) {
        for (y, v) in x.iter_mut().zip(fa) {
            *y = *v;
        }
    }
    let lanes = &core::hint::black_box(&lanes).0;
    #[cfg(target_arch = "x86_64")]
    if simd.avx2().is_some() {
        let (f, out): (&dyn Any, &mut dyn Any) = (lanes, out);
        if let (Some(f), Some(out)) = (f.downcast_ref(), out.downcast_mut()) {
            // SAFETY: an `Avx2` token exists only where the CPU has
            // AVX2 ([`Avx2::detect`]).
            unsafe { avx2::store_corners(f, out) };
            return;
        }
        if let (Some(f), Some(out)) = (f.downcast_ref(), out.downcast_mut()) {
            // SAFETY: as above.
            unsafe { avx2::store_corners_f32(f, out) };
            return;
        }
    }
    for l in 0..LANES {
        for (a, fa) in lanes.iter().enumerate() {
            out[4 * l + a] = [fa[0].0[l], fa[1].0[l], fa[2].0[l]];
        }
    }
}

/// A tet's four inverse masses over its twelve components, as the three
/// vectors of components `4 k .. 4 k + 4` (component `c` is node `c / 3`'s).
#[allow(unsafe_code)] // The AVX2 data movement of `avx2`.
#[inline(always)]
pub(crate) fn spread_nodes<S: Simd>(simd: S, im: &[f64]) -> [Lanes<f64>; 3] {
    #[cfg(target_arch = "x86_64")]
    if let (Some(_), Some(m)) = (simd.avx2(), im.first_chunk()) {
        // SAFETY: as in `store_corners`.
        return unsafe { avx2::spread_nodes(m) };
    }
    core::array::from_fn(|k| Lanes(core::array::from_fn(|l| im[(4 * k + l) / 3])))
}

/// The block's own corner displacements per corner and component (lane
/// `l` of `[a][i]`: node `4 l + a`).
#[allow(unsafe_code)] // The AVX2 data movement of `avx2`.
#[inline(always)]
pub(crate) fn load_corners<S: Simd>(simd: S, own: &[[f64; 3]; 4 * LANES]) -> [[Lanes<f64>; 3]; 4] {
    #[cfg(target_arch = "x86_64")]
    if simd.avx2().is_some() {
        // SAFETY: as in `store_corners`.
        return unsafe { avx2::load_corners(own) };
    }
    core::array::from_fn(|a| core::array::from_fn(|i| Lanes(core::array::from_fn(|l| own[4 * l + a][i]))))
}

/// The jumps `u_p - u_own` from the block's corner displacements `own`
/// to their partners (component offsets `at` in `flat`, one per lane),
/// computed in f64 and then rounded to `T` (as the element path does: in
/// f32, rounding u first would lose the jump to cancellation).
///
/// # Safety
/// `at[l] + 3 <= flat.len()` for every lane.
#[allow(unsafe_code)] // The AVX2 data movement of `avx2`.
#[inline(always)]
pub(crate) unsafe fn jump<T: Real, S: Simd>(
    simd: S,
    flat: &[f64],
    at: [u32; LANES],
    own: &[Lanes<f64>; 3],
) -> [Lanes<T>; 3] {
    #[cfg(target_arch = "x86_64")]
    if simd.avx2().is_some() {
        // SAFETY: the CPU has AVX2 (as in `store_corners`); the offsets
        // are in bounds (the caller's promise).
        let d = unsafe { avx2::jump(flat, at, own) };
        if let Some(d) = (&d as &dyn Any).downcast_ref::<[Lanes<T>; 3]>() {
            return *d;
        }
        return d.map(|x| Lanes(x.0.map(T::from_f64)));
    }
    // SAFETY: the caller's promise.
    let up = at.map(|a| unsafe { flat.get_unchecked(a as usize..a as usize + 3) });
    core::array::from_fn(|i| Lanes(core::array::from_fn(|l| T::from_f64(up[l][i] - own[i].0[l]))))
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
