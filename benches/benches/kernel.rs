//! Kernel speed: the cohesive traction update per point (f64 and f32,
//! single call and batch) and Eq. (8) strength samples per second.
//!
//! Run: `cargo bench -p hfdem-benches --bench kernel`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hfdem_kernel::{
    BlockInput, BlockOutput, CohesiveLaw, CohesiveState, LawParams, Opening, Real, Softening, Traction,
    Weibull, WeibullParams, integrate_block,
};
use std::hint::black_box;

const POINTS: usize = 4096;

/// A block of points: `damaged_fraction` of them on the softening branch,
/// the rest elastic; openings mixed-mode, some closing.
fn block<T: Real>(damaged_fraction: f64) -> (Vec<T>, Vec<Opening<T>>, Vec<CohesiveState<T>>) {
    let d0 = 440.0 / 4.6e7;
    let mut strength = Vec::with_capacity(POINTS);
    let mut opening = Vec::with_capacity(POINTS);
    let mut state = Vec::with_capacity(POINTS);
    for i in 0..POINTS {
        let x = (i as f64 * 0.618_033_988_75).fract();
        let damaged = x < damaged_fraction;
        let e = if damaged {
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
        state.push(CohesiveState::default());
    }
    (strength, opening, state)
}

fn bench_update<T: Real>(c: &mut Criterion, name: &str) {
    let law = CohesiveLaw::<T>::new(LawParams::PAPER.cast(), Softening::Linear).unwrap();
    let mut group = c.benchmark_group(format!("cohesive_update_{name}"));
    group.throughput(Throughput::Elements(POINTS as u64));
    for damaged in [0.0, 0.5, 1.0] {
        let (strength, opening, old) = block::<T>(damaged);
        let mut new = vec![CohesiveState::default(); POINTS];
        let mut traction = vec![Traction::default(); POINTS];
        group.bench_function(BenchmarkId::new("batch", format!("damaged{damaged}")), |b| {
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
        group.bench_function(BenchmarkId::new("single", format!("damaged{damaged}")), |b| {
            b.iter(|| {
                for i in 0..POINTS {
                    let up = black_box(&law).update(strength[i], &old[i], black_box(&opening[i]));
                    black_box(up);
                }
            })
        });
    }
    group.finish();
}

fn bench_cohesive(c: &mut Criterion) {
    bench_update::<f64>(c, "f64");
    bench_update::<f32>(c, "f32");
}

fn bench_strengths(c: &mut Criterion) {
    let w = Weibull::new(WeibullParams::PAPER).unwrap();
    let n = 65_536;
    let areas: Vec<f64> = (0..n)
        .map(|i| 0.005 + 0.03 * ((i as f64 * 0.618).fract()))
        .collect();
    let mut out = vec![0.0; n];
    let mut group = c.benchmark_group("strength_samples");
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("facet_strengths_chacha12", |b| {
        b.iter(|| {
            w.facet_strengths(black_box(7), 0, black_box(&areas), &mut out)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench_cohesive, bench_strengths);
criterion_main!(benches);
