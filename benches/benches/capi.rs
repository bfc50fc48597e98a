//! C ABI cost: points per second through `hfdem_integrate_f64` /
//! `hfdem_integrate_f32` (called through an opaque `extern "C"` function
//! pointer, as a host code would) against the Rust `integrate_block`, for
//! blocks of 136 points (a typical Abaqus/Explicit `nblock`) and 4096
//! points, half of them on the softening branch.
//! - `rust_batch`: `integrate_block` over slices of `Opening`/`CohesiveState`;
//! - `capi_aos`: the C ABI on the same array-of-structs memory (component-
//!   fastest, point stride 3), separate old and new state;
//! - `capi_vumat`: the C ABI on point-fastest arrays `a(nblock, 3)` (the
//!   VUMAT layout) with the failure flag output.
//!
//! Run: `cargo bench -p hfdem-benches --bench capi`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hfdem_capi::{
    HFDEM_NPROPS, HfdemBlockF32, HfdemBlockF64, HfdemInF32, HfdemInF64, HfdemLawF32, HfdemLawF64,
    HfdemOutF32, HfdemOutF64, HfdemOutI32, HfdemReport, hfdem_integrate_f32, hfdem_integrate_f64,
    hfdem_law_init_f32, hfdem_law_init_f64,
};
use hfdem_kernel::{
    BlockInput, BlockOutput, CohesiveLaw, CohesiveState, LawParams, Opening, Real, Softening, Traction,
    integrate_block,
};
use std::hint::black_box;
use std::time::Duration;

const PROPS: [f64; 8] = [4.6e7, 4.6e7, 440.0, 440.0, 0.04, 0.04, 2.0, 0.0];

/// `n` points, half damaged, mixed-mode, some closing (as benches/kernel.rs).
fn points<T: Real>(n: usize) -> (Vec<T>, Vec<Opening<T>>, Vec<CohesiveState<T>>) {
    let d0 = 440.0 / 4.6e7;
    let mut strength = Vec::with_capacity(n);
    let mut opening = Vec::with_capacity(n);
    for i in 0..n {
        let x = (i as f64 * 0.618_033_988_75).fract();
        let e = if x < 0.5 {
            d0 * (1.5 + 8.0 * x)
        } else {
            d0 * 0.8 * x
        };
        let normal = if i % 7 == 0 { -0.3 * e } else { e };
        strength.push(T::from_f64(350.0 + 150.0 * x));
        opening.push(Opening {
            normal: T::from_f64(normal),
            shear1: T::from_f64(0.2 * e),
            shear2: T::from_f64(-0.1 * e),
        });
    }
    (strength, opening, vec![CohesiveState::default(); n])
}

/// Point-fastest copy `a[c * n + p]` of three-component points.
fn point_fastest<T: Copy>(values: &[[T; 3]]) -> Vec<T> {
    (0..3).flat_map(|c| values.iter().map(move |v| v[c])).collect()
}

/// The scalar types of the C ABI with their entry points.
trait Prec: Real {
    type Law: Copy;
    type Block;
    fn law() -> Self::Law;
    fn integrate() -> unsafe extern "C" fn(*const Self::Law, *const Self::Block, *mut HfdemReport) -> i32;
    /// A block over arrays (pointer, point stride, component stride).
    fn block(n: usize, arrays: [(*mut Self, usize, usize); 5], failed: *mut i32) -> Self::Block;
}

macro_rules! prec {
    ($t:ty, $law:ident, $block:ident, $in:ident, $out:ident, $init:ident, $integrate:ident) => {
        impl Prec for $t {
            type Law = $law;
            type Block = $block;
            fn law() -> $law {
                let props = PROPS.map(|p| p as $t);
                let mut law = $law {
                    props: [0.0; 8],
                    tag: 0,
                    reserved: 0,
                };
                // SAFETY: `props` holds HFDEM_NPROPS values; no message buffer.
                let status = unsafe {
                    $init(
                        &mut law,
                        props.as_ptr(),
                        HFDEM_NPROPS,
                        std::ptr::null_mut(),
                        0,
                    )
                };
                assert_eq!(status, 1);
                law
            }
            fn integrate() -> unsafe extern "C" fn(*const $law, *const $block, *mut HfdemReport) -> i32 {
                $integrate
            }
            fn block(n: usize, a: [(*mut $t, usize, usize); 5], failed: *mut i32) -> $block {
                let input = |(d, p, c): (*mut $t, usize, usize)| $in {
                    data: d.cast_const(),
                    point_stride: p,
                    comp_stride: c,
                };
                let output = |(d, p, c): (*mut $t, usize, usize)| $out {
                    data: d,
                    point_stride: p,
                    comp_stride: c,
                };
                let none = $out {
                    data: std::ptr::null_mut(),
                    point_stride: 0,
                    comp_stride: 0,
                };
                $block {
                    nblock: n,
                    strength: input(a[0]),
                    opening: input(a[1]),
                    state_old: input(a[2]),
                    state_new: output(a[3]),
                    traction: output(a[4]),
                    failed: HfdemOutI32 {
                        data: failed,
                        point_stride: 1,
                    },
                    dissipated: none,
                    dt_factor: none,
                }
            }
        }
    };
}

prec!(
    f64,
    HfdemLawF64,
    HfdemBlockF64,
    HfdemInF64,
    HfdemOutF64,
    hfdem_law_init_f64,
    hfdem_integrate_f64
);
prec!(
    f32,
    HfdemLawF32,
    HfdemBlockF32,
    HfdemInF32,
    HfdemOutF32,
    hfdem_law_init_f32,
    hfdem_integrate_f32
);

fn bench_precision<T: Prec>(c: &mut Criterion, name: &str) {
    // Opaque parameters, as a host's (and the C path's) are: a law built
    // from constants would let the compiler fold its mode-mix criterion
    // into the Rust loop (measured: 127.5 against 143.3 instructions per
    // point) and flatter the baseline.
    let law = CohesiveLaw::<T>::new(black_box(LawParams::PAPER.cast()), Softening::Linear).unwrap();
    let claw = T::law();
    let integrate = black_box(T::integrate());
    let mut group = c.benchmark_group(format!("capi_{name}"));
    for n in [136usize, 4096] {
        group.throughput(Throughput::Elements(n as u64));
        let (mut strength, opening, old) = points::<T>(n);
        let mut new = vec![CohesiveState::default(); n];
        let mut traction = vec![Traction::default(); n];
        group.bench_function(BenchmarkId::new("rust_batch", n), |b| {
            b.iter(|| {
                let input = BlockInput {
                    strength: &strength,
                    opening: &opening,
                    old: &old,
                };
                let output = BlockOutput {
                    new: &mut new,
                    traction: &mut traction,
                };
                black_box(integrate_block(&law, black_box(input), output).unwrap())
            })
        });
        // The same array-of-structs memory, through the C ABI.
        let mut aos_open: Vec<T> = opening
            .iter()
            .flat_map(|o| [o.normal, o.shear1, o.shear2])
            .collect();
        let mut aos_old: Vec<T> = vec![T::ZERO; 3 * n];
        let mut aos_new: Vec<T> = vec![T::ZERO; 3 * n];
        let mut aos_tr: Vec<T> = vec![T::ZERO; 3 * n];
        let aos = T::block(
            n,
            [
                (strength.as_mut_ptr(), 1, 0),
                (aos_open.as_mut_ptr(), 3, 1),
                (aos_old.as_mut_ptr(), 3, 1),
                (aos_new.as_mut_ptr(), 3, 1),
                (aos_tr.as_mut_ptr(), 3, 1),
            ],
            std::ptr::null_mut(),
        );
        group.bench_function(BenchmarkId::new("capi_aos", n), |b| {
            b.iter(|| {
                // SAFETY: the block describes live arrays of n points.
                black_box(unsafe { integrate(&claw, black_box(&aos), std::ptr::null_mut()) })
            })
        });
        let triples: Vec<[T; 3]> = opening.iter().map(|o| [o.normal, o.shear1, o.shear2]).collect();
        let mut pf_open = point_fastest(&triples);
        let mut pf_old = vec![T::ZERO; 3 * n];
        let mut pf_new = vec![T::ZERO; 3 * n];
        let mut pf_tr = vec![T::ZERO; 3 * n];
        let mut failed = vec![0i32; n];
        let vumat = T::block(
            n,
            [
                (strength.as_mut_ptr(), 1, 0),
                (pf_open.as_mut_ptr(), 1, n),
                (pf_old.as_mut_ptr(), 1, n),
                (pf_new.as_mut_ptr(), 1, n),
                (pf_tr.as_mut_ptr(), 1, n),
            ],
            failed.as_mut_ptr(),
        );
        group.bench_function(BenchmarkId::new("capi_vumat", n), |b| {
            b.iter(|| {
                // SAFETY: the block describes live arrays of n points.
                black_box(unsafe { integrate(&claw, black_box(&vumat), std::ptr::null_mut()) })
            })
        });
        // Same results through both paths (bitwise), outside the timing.
        let input = BlockInput {
            strength: &strength,
            opening: &opening,
            old: &old,
        };
        integrate_block(
            &law,
            input,
            BlockOutput {
                new: &mut new,
                traction: &mut traction,
            },
        )
        .unwrap();
        // SAFETY: as above.
        unsafe { integrate(&claw, &aos, std::ptr::null_mut()) };
        let want: Vec<T> = traction
            .iter()
            .flat_map(|t| [t.normal, t.shear1, t.shear2])
            .collect();
        assert!(
            want.iter()
                .zip(&aos_tr)
                .all(|(a, b)| a.to_f64().to_bits() == b.to_f64().to_bits())
        );
    }
    group.finish();
}

fn bench_capi(c: &mut Criterion) {
    bench_precision::<f64>(c, "f64");
    bench_precision::<f32>(c, "f32");
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    targets = bench_capi
}
criterion_main!(benches);
