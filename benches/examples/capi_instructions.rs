//! Instruction counts of the Rust batch call against the C ABI's
//! contiguous path, for callgrind (deterministic where timings on shared
//! cores are not): `MODE` `rust` calls `integrate_block`, `capi` calls
//! `hfdem_integrate_f64` through an opaque function pointer on the same
//! array-of-structs memory (4096 points, half softening, as
//! benches/benches/capi.rs), `REPS` times. Per point:
//! (Ir(2 R) - Ir(R)) / (R x 4096), e.g.
//!
//! ```text
//! cargo build --release -p hfdem-benches --example capi_instructions
//! for r in 10 20; do valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!   target/release/examples/capi_instructions capi $r; done
//! ```
#![allow(unsafe_code)]
use hfdem_capi::*;
use hfdem_kernel::{
    BlockInput, BlockOutput, CohesiveLaw, CohesiveState, LawParams, Opening, Softening, Traction,
    integrate_block,
};
use std::hint::black_box;
fn main() {
    let mut args = std::env::args().skip(1);
    let usage = "usage: capi_instructions rust|capi REPS";
    let mode = args.next().expect(usage);
    let reps: usize = args.next().and_then(|r| r.parse().ok()).expect(usage);
    let n = 4096;
    let d0 = 440.0 / 4.6e7;
    let mut strength = vec![0.0; n];
    let mut opening = vec![Opening::default(); n];
    for i in 0..n {
        let x = (i as f64 * 0.618_033_988_75).fract();
        let e = if x < 0.5 {
            d0 * (1.5 + 8.0 * x)
        } else {
            d0 * 0.8 * x
        };
        let normal = if i % 7 == 0 { -0.3 * e } else { e };
        strength[i] = 350.0 + 150.0 * x;
        opening[i] = Opening {
            normal,
            shear1: 0.2 * e,
            shear2: -0.1 * e,
        };
    }
    let old = vec![CohesiveState::default(); n];
    let mut new = vec![CohesiveState::default(); n];
    let mut traction = vec![Traction::default(); n];
    let law = black_box(CohesiveLaw::new(black_box(LawParams::PAPER), Softening::Linear).unwrap());
    let props = [4.6e7, 4.6e7, 440.0, 440.0, 0.04, 0.04, 2.0, 0.0];
    let mut claw = HfdemLawF64 {
        props: [0.0; 8],
        tag: 0,
        reserved: 0,
    };
    // SAFETY: 8 properties, the law writable, no message.
    let status = unsafe { hfdem_law_init_f64(&mut claw, props.as_ptr(), 8, std::ptr::null_mut(), 0) };
    assert_eq!(status, HFDEM_OK);
    let none = HfdemOutF64 {
        data: std::ptr::null_mut(),
        point_stride: 0,
        comp_stride: 0,
    };
    let block = HfdemBlockF64 {
        nblock: n,
        strength: HfdemInF64 {
            data: strength.as_ptr(),
            point_stride: 1,
            comp_stride: 0,
        },
        opening: HfdemInF64 {
            data: opening.as_ptr().cast(),
            point_stride: 3,
            comp_stride: 1,
        },
        state_old: HfdemInF64 {
            data: old.as_ptr().cast(),
            point_stride: 3,
            comp_stride: 1,
        },
        state_new: HfdemOutF64 {
            data: new.as_mut_ptr().cast(),
            point_stride: 3,
            comp_stride: 1,
        },
        traction: HfdemOutF64 {
            data: traction.as_mut_ptr().cast(),
            point_stride: 3,
            comp_stride: 1,
        },
        failed: HfdemOutI32 {
            data: std::ptr::null_mut(),
            point_stride: 0,
        },
        dissipated: none,
        dt_factor: none,
    };
    let f: unsafe extern "C" fn(*const HfdemLawF64, *const HfdemBlockF64, *mut HfdemReport) -> i32 =
        black_box(hfdem_integrate_f64);
    for _ in 0..reps {
        if mode == "rust" {
            let input = BlockInput {
                strength: &strength,
                opening: &opening,
                old: &old,
            };
            let output = BlockOutput {
                new: &mut new,
                traction: &mut traction,
            };
            black_box(integrate_block(&law, black_box(input), output).unwrap());
        } else {
            // SAFETY: the block describes live arrays of n points.
            black_box(unsafe { f(&claw, black_box(&block), std::ptr::null_mut()) });
        }
    }
}
