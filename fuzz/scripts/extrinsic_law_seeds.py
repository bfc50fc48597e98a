#!/usr/bin/env python3
"""Writes the seed corpus fuzz/corpus/extrinsic_law/seed-00..07.

Deterministic (random.Random(0x45585452)); run from the repository root:
`python3 fuzz/scripts/extrinsic_law_seeds.py`. Each input follows the byte
layout decoded by `hfdem_tests::invariants::extrinsic_law`: the mapped law
parameters (rejection-sampled so that `ExtrinsicLaw::new` accepts them, with
the rules of `CohesiveLaw::new`), the softening byte (ignored), a flag and a
raw f64 for the first facet's strength, four strength fractions, then opening
steps (one mode byte, four points of three signed 16-bit openings; mode 0xFF
makes a step of raw f64 openings). Sizes 64-256 bytes.
"""

import math
import random
import struct
from pathlib import Path

OUT = Path("fuzz/corpus/extrinsic_law")


def log_range(t16, lo, hi):
    return lo * (hi / lo) ** (t16 / 65535.0)


def valid(k1, k2, s0, t0, g1, gs):
    m = 1.0 + 1e-3
    ratio = t0 / s0
    limit = min(math.sqrt(2 * g1 * k1 / m), math.sqrt(2 * gs * k2 / m) / ratio)
    mode_ratio = (ratio / k2) * k1
    return s0 <= limit and 1e-6 <= mode_ratio <= 1e6


def params(rng):
    while True:
        words = [rng.randrange(65536) for _ in range(6)]
        k1, k2 = (log_range(w, 1e5, 1e9) for w in words[:2])
        s0, t0 = (log_range(w, 10.0, 2000.0) for w in words[2:4])
        g1, gs = (log_range(w, 1e-3, 1.0) for w in words[4:6])
        if valid(k1, k2, s0, t0, g1, gs):
            return b"".join(struct.pack("<H", w) for w in words)


def main():
    rng = random.Random(0x45585452)
    OUT.mkdir(parents=True, exist_ok=True)
    raw_strengths = [float("nan"), -1.0, 0.0, float("inf"), 1e300, 5e-324]
    for i in range(8):
        data = bytearray([0x00])  # no raw parameters
        data += params(rng)
        data += bytes([rng.randrange(256)])  # exponent 1..3
        data += bytes([rng.randrange(256)])  # softening (ignored)
        raw = i >= 6  # the last two probe inadmissible strengths
        data += bytes([0x80 if raw else 0x00])
        data += struct.pack("<d", raw_strengths[i % len(raw_strengths)] if raw else 0.0)
        data += bytes(rng.randrange(256) for _ in range(8))  # strength fractions
        size = rng.randrange(64, 257) if i != 5 else 230
        while len(data) < size:
            if i == 5 and len(data) + 97 <= size:
                data += b"\xff"
                for _ in range(12):
                    data += struct.pack("<d", rng.choice([float("nan"), 1e308, -1e308, 1e-5, -1e-300]))
            else:
                data += bytes([rng.randrange(255)])
                data += bytes(rng.randrange(256) for _ in range(24))
        (OUT / f"seed-{i:02}").write_bytes(bytes(data[:size]))


if __name__ == "__main__":
    main()
