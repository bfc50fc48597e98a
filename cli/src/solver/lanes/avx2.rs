//! The data movement of the face assembly's block loop in AVX2, for f64:
//! a block's own corner displacements into [`Lanes`] and its forces back
//! to nodes (4 x 4 transposes), and a partner node per lane gathered into
//! three [`Lanes`]. They only move values, so a loop that uses them
//! computes bitwise what the portable loop computes.
//!
//! Every function here needs AVX2 (`#[target_feature]`, so they are
//! unsafe to call from code not compiled for it): call them after
//! checking the CPU has it ([`super::Isa::available`]).

// AVX2 intrinsics: every function here is `#[target_feature]`.
#![allow(unsafe_code)]

use core::arch::x86_64::{
    __m128, __m256d, _mm_load_sd, _mm_loadh_pd, _mm_loadu_pd, _mm_loadu_ps, _mm_movehl_ps, _mm_movelh_ps,
    _mm_storeu_ps, _mm_unpackhi_ps, _mm_unpacklo_ps, _mm256_castpd128_pd256, _mm256_insertf128_pd,
    _mm256_loadu_pd, _mm256_permute2f128_pd, _mm256_permute4x64_pd, _mm256_storeu_pd, _mm256_sub_pd,
    _mm256_unpackhi_pd, _mm256_unpacklo_pd,
};

use super::{LANES, Lanes};

/// Nodes of a block: node `4 l + a` is corner `a` of lane `l`.
pub type BlockNodes = [[f64; 3]; 4 * LANES];

/// Per corner and component, the four lanes.
pub type Corners = [[Lanes<f64>; 3]; 4];

/// A vector's four values.
#[inline(always)]
fn lanes(v: __m256d) -> Lanes<f64> {
    // SAFETY: both are four f64, every bit pattern valid.
    Lanes(unsafe { core::mem::transmute::<__m256d, [f64; LANES]>(v) })
}

/// Four values as a vector.
#[inline(always)]
fn vector(x: Lanes<f64>) -> __m256d {
    // SAFETY: as in `lanes`.
    unsafe { core::mem::transmute::<[f64; LANES], __m256d>(x.0) }
}

/// Rows to columns of a 4 x 4 block.
#[inline]
#[target_feature(enable = "avx2")]
fn transpose(r: [__m256d; 4]) -> [__m256d; 4] {
    let t0 = _mm256_unpacklo_pd(r[0], r[1]);
    let t1 = _mm256_unpackhi_pd(r[0], r[1]);
    let t2 = _mm256_unpacklo_pd(r[2], r[3]);
    let t3 = _mm256_unpackhi_pd(r[2], r[3]);
    [
        _mm256_permute2f128_pd::<0x20>(t0, t2),
        _mm256_permute2f128_pd::<0x20>(t1, t3),
        _mm256_permute2f128_pd::<0x31>(t0, t2),
        _mm256_permute2f128_pd::<0x31>(t1, t3),
    ]
}

/// The block's node values per corner and component (lane `l` of
/// `[a][i]` is component `i` of node `4 l + a`).
///
/// # Safety
/// The CPU has AVX2.
#[inline]
#[target_feature(enable = "avx2")]
pub fn load_corners(nodes: &BlockNodes) -> Corners {
    let flat = nodes.as_flattened();
    let mut out = [[Lanes([0.0; LANES]); 3]; 4];
    // Component c = 3 a + i of lane l is flat[12 l + c]; group g holds
    // components 4 g .. 4 g + 4 of every lane.
    for g in 0..3 {
        // SAFETY: 12 l + 4 g + 3 <= 47 < 48 = flat.len().
        let rows = core::array::from_fn(|l| unsafe { _mm256_loadu_pd(flat.as_ptr().add(12 * l + 4 * g)) });
        for (k, col) in transpose(rows).into_iter().enumerate() {
            let c = 4 * g + k;
            out[c / 3][c % 3] = lanes(col);
        }
    }
    out
}

/// The inverse of [`load_corners`]: per-corner values back to the nodes.
///
/// # Safety
/// The CPU has AVX2.
#[inline]
#[target_feature(enable = "avx2")]
pub fn store_corners(values: &Corners, nodes: &mut BlockNodes) {
    let flat = nodes.as_flattened_mut();
    for g in 0..3 {
        let cols = core::array::from_fn(|k| {
            let c = 4 * g + k;
            vector(values[c / 3][c % 3])
        });
        for (l, row) in transpose(cols).into_iter().enumerate() {
            // SAFETY: 12 l + 4 g + 3 <= 47 < 48 = flat.len().
            unsafe { _mm256_storeu_pd(flat.as_mut_ptr().add(12 * l + 4 * g), row) };
        }
    }
}

/// [`store_corners`] for f32 forces.
///
/// # Safety
/// The CPU has AVX2.
#[inline]
#[target_feature(enable = "avx2")]
pub fn store_corners_f32(values: &[[Lanes<f32>; 3]; 4], nodes: &mut [[f32; 3]; 4 * LANES]) {
    let flat = nodes.as_flattened_mut();
    for g in 0..3 {
        let c: [__m128; 4] = core::array::from_fn(|k| {
            let c = 4 * g + k;
            // SAFETY: four f32.
            unsafe { _mm_loadu_ps(values[c / 3][c % 3].0.as_ptr()) }
        });
        let t0 = _mm_unpacklo_ps(c[0], c[1]);
        let t1 = _mm_unpacklo_ps(c[2], c[3]);
        let t2 = _mm_unpackhi_ps(c[0], c[1]);
        let t3 = _mm_unpackhi_ps(c[2], c[3]);
        let rows = [
            _mm_movelh_ps(t0, t1),
            _mm_movehl_ps(t1, t0),
            _mm_movelh_ps(t2, t3),
            _mm_movehl_ps(t3, t2),
        ];
        for (l, row) in rows.into_iter().enumerate() {
            // SAFETY: 12 l + 4 g + 3 <= 47 < 48 = flat.len().
            unsafe { _mm_storeu_ps(flat.as_mut_ptr().add(12 * l + 4 * g), row) };
        }
    }
}

/// A tet's four inverse masses spread over its twelve components (three
/// per node), as the three vectors of components `4 k .. 4 k + 4`.
///
/// # Safety
/// The CPU has AVX2.
#[inline]
#[target_feature(enable = "avx2")]
pub fn spread_nodes(m: &[f64; 4]) -> [Lanes<f64>; 3] {
    // SAFETY: four f64.
    let m = unsafe { _mm256_loadu_pd(m.as_ptr()) };
    // Nodes 0 0 0 1, 1 1 2 2, 2 3 3 3 (two bits per lane, lane 0 lowest).
    [
        lanes(_mm256_permute4x64_pd::<0b01_00_00_00>(m)),
        lanes(_mm256_permute4x64_pd::<0b10_10_01_01>(m)),
        lanes(_mm256_permute4x64_pd::<0b11_11_11_10>(m)),
    ]
}

/// The node at component offset `at[l]` of `flat` (three times the node
/// index in the `[[f64; 3]]` it flattens) in lane `l`, minus `own`: the
/// jump to a partner node, per component.
///
/// # Safety
/// The CPU has AVX2, and `at[l] + 3 <= flat.len()` for every lane.
#[inline]
#[target_feature(enable = "avx2")]
pub unsafe fn jump(flat: &[f64], at: [u32; LANES], own: &[Lanes<f64>; 3]) -> [Lanes<f64>; 3] {
    // SAFETY: each load reads within the three components at `at[l]`,
    // which are in bounds (the caller's promise).
    unsafe {
        let p = at.map(|n| flat.as_ptr().add(n as usize));
        let a = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(_mm_loadu_pd(p[0])), _mm_loadu_pd(p[2]));
        let b = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(_mm_loadu_pd(p[1])), _mm_loadu_pd(p[3]));
        let z01 = _mm_loadh_pd(_mm_load_sd(p[0].add(2)), p[1].add(2));
        let z23 = _mm_loadh_pd(_mm_load_sd(p[2].add(2)), p[3].add(2));
        let z = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(z01), z23);
        let up = [_mm256_unpacklo_pd(a, b), _mm256_unpackhi_pd(a, b), z];
        core::array::from_fn(|i| lanes(_mm256_sub_pd(up[i], vector(own[i]))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_match_the_portable_ones() {
        if !super::super::Isa::Avx2.available() {
            return;
        }
        let nodes: BlockNodes = core::array::from_fn(|n| [0, 1, 2].map(|i| (10 * n + i) as f64));
        // SAFETY: the CPU has AVX2 (checked above).
        let corners = unsafe { load_corners(&nodes) };
        for l in 0..LANES {
            for a in 0..4 {
                for i in 0..3 {
                    assert_eq!(corners[a][i].0[l], nodes[4 * l + a][i]);
                }
            }
        }
        let mut back = [[0.0; 3]; 4 * LANES];
        // SAFETY: as above.
        unsafe { store_corners(&corners, &mut back) };
        assert_eq!(back, nodes);
        let narrow = corners.map(|a| a.map(|x| Lanes(x.0.map(|v| v as f32))));
        let mut back32 = [[0.0f32; 3]; 4 * LANES];
        // SAFETY: as above.
        unsafe { store_corners_f32(&narrow, &mut back32) };
        assert_eq!(back32, nodes.map(|n| n.map(|v| v as f32)));
        let m = [1.0, 2.0, 3.0, 4.0];
        // SAFETY: as above.
        let spread = unsafe { spread_nodes(&m) };
        for c in 0..12 {
            assert_eq!(spread[c / 4].0[c % 4], m[c / 3]);
        }
        let u: Vec<[f64; 3]> = (0..9)
            .map(|n| [0, 1, 2].map(|i| (n * n + 7 * i) as f64))
            .collect();
        let own = [0, 1, 2].map(|i| Lanes([0.5, -1.0, 2.0, 0.0].map(|x| x * (i + 1) as f64)));
        // SAFETY: as above, and every offset is at most 3 (9 - 1) (the
        // last node too).
        let d = unsafe { jump(u.as_flattened(), [24, 0, 15, 15], &own) };
        for (l, n) in [8, 0, 5, 5].into_iter().enumerate() {
            for i in 0..3 {
                assert_eq!(d[i].0[l], u[n][i] - own[i].0[l]);
            }
        }
    }
}
