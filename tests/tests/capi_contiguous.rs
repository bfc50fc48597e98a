//! Goal: the contiguous fast path of `hfdem_integrate_*` (array-of-structs
//! layout, one strength per point, separate old and new state, no
//! optional output: the arrays passed to the Rust `integrate_block` as
//! slices) gives bit for bit what the general strided loop gives, report
//! included, and is not taken where it must not be (in-place state,
//! overlapping outputs).
//!
//! Setup: 257 points, a third damaged, some closing, some failed, two
//! rejected (a NaN opening, an inadmissible strength), f64 and f32; the
//! same block once contiguous and once with a `dt_factor` output (which
//! sends it through the strided loop), and once in place (state_new =
//! state_old).
//! Expected: equal bits of new states and tractions, equal reports
//! (counts, first rejected index 17), status `HFDEM_UNRELIABLE` in all.

use hfdem_capi::*;
use hfdem_kernel::Real;

const N: usize = 257;

fn inputs<T: Real>() -> (Vec<T>, Vec<T>, Vec<T>) {
    let d0 = 440.0 / 4.6e7;
    let mut strength = vec![T::from_f64(440.0); N];
    let mut opening = Vec::with_capacity(3 * N);
    let mut old = vec![T::ZERO; 3 * N];
    for i in 0..N {
        let x = (i as f64 * 0.618_033_988_75).fract();
        let e = d0 * (0.5 + 20.0 * x);
        let normal = if i % 5 == 0 { -0.2 * e } else { e };
        opening.extend([normal, 0.3 * e, -0.2 * e].map(T::from_f64));
        strength[i] = T::from_f64(350.0 + 150.0 * x);
        if i % 3 == 0 {
            old[3 * i] = T::from_f64(2.0 * d0);
            old[3 * i + 1] = T::from_f64(0.4);
            old[3 * i + 2] = T::from_f64(0.01);
        }
    }
    opening[3 * 17] = T::from_f64(f64::NAN);
    strength[40] = T::from_f64(1e9);
    (strength, opening, old)
}

macro_rules! paths {
    ($name:ident, $t:ty, $law:ident, $block:ident, $in:ident, $out:ident, $init:ident, $integrate:ident) => {
        #[test]
        fn $name() {
            let props = [4.6e7, 4.6e7, 440.0, 440.0, 0.04, 0.04, 2.0, 0.0].map(|p| p as $t);
            let mut law = $law {
                props: [0.0; 8],
                tag: 0,
                reserved: 0,
            };
            // SAFETY: 8 props, law writable, no message.
            assert_eq!(
                unsafe { $init(&mut law, props.as_ptr(), 8, core::ptr::null_mut(), 0) },
                HFDEM_OK
            );
            let (strength, opening, old) = inputs::<$t>();
            let run = |dt: bool, in_place: bool| {
                let mut state = old.clone();
                let mut new = vec![-7.0 as $t; 3 * N];
                let mut traction = vec![-7.0 as $t; 3 * N];
                let mut dt_out = vec![0.0 as $t; N];
                let aos = |p: *const $t| $in {
                    data: p,
                    point_stride: 3,
                    comp_stride: 1,
                };
                let out = |p: *mut $t| $out {
                    data: p,
                    point_stride: 3,
                    comp_stride: 1,
                };
                let new_ptr = if in_place {
                    state.as_mut_ptr()
                } else {
                    new.as_mut_ptr()
                };
                let block = $block {
                    nblock: N,
                    strength: $in {
                        data: strength.as_ptr(),
                        point_stride: 1,
                        comp_stride: 0,
                    },
                    opening: aos(opening.as_ptr()),
                    state_old: aos(state.as_ptr()),
                    state_new: out(new_ptr),
                    traction: out(traction.as_mut_ptr()),
                    failed: HfdemOutI32 {
                        data: core::ptr::null_mut(),
                        point_stride: 0,
                    },
                    dissipated: $out {
                        data: core::ptr::null_mut(),
                        point_stride: 0,
                        comp_stride: 0,
                    },
                    dt_factor: if dt {
                        $out {
                            data: dt_out.as_mut_ptr(),
                            point_stride: 1,
                            comp_stride: 0,
                        }
                    } else {
                        $out {
                            data: core::ptr::null_mut(),
                            point_stride: 0,
                            comp_stride: 0,
                        }
                    },
                };
                let mut report = HfdemReport::default();
                // SAFETY: every array holds N points in the layout described.
                let status = unsafe { $integrate(&law, &block, &mut report) };
                let result = if in_place { state } else { new };
                let bits: Vec<u64> = result
                    .iter()
                    .chain(&traction)
                    .map(|v| v.to_f64().to_bits())
                    .collect();
                (status, report, bits)
            };
            let fast = run(false, false);
            let strided = run(true, false);
            let in_place = run(false, true);
            assert_eq!(fast.0, HFDEM_UNRELIABLE);
            assert_eq!(fast.1.first_rejected, 17);
            assert_eq!((fast.1.n_non_finite, fast.1.n_invalid_strength), (1, 1));
            assert!(fast.1.n_failed > 10 && fast.1.n_ok == N - 2, "{:?}", fast.1);
            for other in [&strided, &in_place] {
                assert_eq!(fast.0, other.0);
                assert_eq!(fast.1, other.1);
                assert!(fast.2 == other.2, "states or tractions differ");
            }
        }
    };
}

paths!(
    contiguous_equals_strided_f64,
    f64,
    HfdemLawF64,
    HfdemBlockF64,
    HfdemInF64,
    HfdemOutF64,
    hfdem_law_init_f64,
    hfdem_integrate_f64
);
paths!(
    contiguous_equals_strided_f32,
    f32,
    HfdemLawF32,
    HfdemBlockF32,
    HfdemInF32,
    HfdemOutF32,
    hfdem_law_init_f32,
    hfdem_integrate_f32
);
