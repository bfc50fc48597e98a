#!/usr/bin/env python3
"""Writes the seed corpus fuzz/corpus/explicit_loop/seed-00..15.

Deterministic (random.Random(0x4c4f4f50)); run from the repository root:
`python3 fuzz/scripts/explicit_loop_seeds.py`. Each input is 64 random
bytes, the layout `hfdem_tests::loop_input::decode` reads (seed, sides,
tet count, mesher, option flags, law, Weibull modulus, ends, reach);
the fuzzer then mutates them across the options.
"""

import random
from pathlib import Path

OUT = Path("fuzz/corpus/explicit_loop")
rng = random.Random(0x4C4F4F50)
OUT.mkdir(parents=True, exist_ok=True)
for i in range(16):
    data = bytearray(rng.getrandbits(8) for _ in range(64))
    (OUT / f"seed-{i:02}").write_bytes(bytes(data))
print(f"16 seeds in {OUT}")
