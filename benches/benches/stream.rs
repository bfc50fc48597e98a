//! A STREAM-like triad, `a[i] = b[i] + s c[i]` over arrays much larger
//! than the caches, one and two threads: the machine's memory bandwidth,
//! against which BENCHMARKS.md puts the explicit loop (the roofline line).
//! Throughput is in bytes (24 per element: two reads, one write).
//!
//! Run: `cargo bench -p hfdem-benches --bench stream`.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rayon::prelude::*;
use std::hint::black_box;

const N: usize = 1 << 24; // 16 M f64 per array, 384 MiB in all

fn triad(a: &mut [f64], b: &[f64], c: &[f64], s: f64) {
    for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
        *a = b + s * c;
    }
}

fn bench_stream(c: &mut Criterion) {
    let mut a = vec![0.0; N];
    let b = vec![1.0; N];
    let cc = vec![2.0; N];
    let mut group = c.benchmark_group("stream_triad");
    group.sample_size(10);
    group.throughput(Throughput::Bytes((24 * N) as u64));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.bench_function(BenchmarkId::new("triad", format!("{threads}threads")), |bench| {
            pool.install(|| {
                bench.iter(|| {
                    a.par_chunks_mut(N / 64)
                        .zip(b.par_chunks(N / 64))
                        .zip(cc.par_chunks(N / 64))
                        .for_each(|((a, b), c)| triad(a, b, c, black_box(3.0)));
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_stream);
criterion_main!(benches);
