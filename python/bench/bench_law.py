"""Cost per point of the vectorised law call from Python (hfdem.Law.update)
for blocks of 136, 4096 and 1 048 576 points, half of them on the
softening branch (the points of benches/benches/capi.rs), against the
same points through the Rust batch call, which `cargo bench -p
hfdem-benches --bench capi` times (`rust_batch`).

Run: python bench/bench_law.py  (prints one line per block size: the
median of 15 timings of the call, in ns per point).
"""

import statistics
import time

import numpy as np

import hfdem


def points(n):
    d0 = 440.0 / 4.6e7
    x = (np.arange(n) * 0.618_033_988_75) % 1.0
    e = np.where(x < 0.5, d0 * (1.5 + 8.0 * x), d0 * 0.8 * x)
    normal = np.where(np.arange(n) % 7 == 0, -0.3 * e, e)
    opening = np.stack([normal, 0.2 * e, -0.1 * e], axis=1)
    return opening, 350.0 + 150.0 * x


def main():
    law = hfdem.Law()
    for n in (136, 4096, 1 << 20):
        opening, strength = points(n)
        state = np.zeros((n, 3))
        reps = max(1, 200_000 // n)
        samples = []
        for _ in range(15):
            t0 = time.perf_counter()
            for _ in range(reps):
                law.update(opening, strength, state)
            samples.append((time.perf_counter() - t0) / reps / n * 1e9)
        print(f"n = {n:8d}: {statistics.median(samples):6.1f} ns per point (median of 15, {reps} calls each)")


if __name__ == "__main__":
    main()
