#!/usr/bin/env python3
"""Writes the seed corpus fuzz/corpus/scene_file/seed-*.toml.

Run from the repository root after `cargo build --release --bin hfdem`:
`python3 fuzz/scripts/scene_file_seeds.py`. The seeds are the built-in
default scene (`hfdem run --print-scene`) and variants of it that the
fuzzer mutates: small meshes that run (Case 1, a coarse h), each loading
and insertion option, f32, the flaw model, the scaled penalty, and
refused values (NaN, absurd magnitudes, unknown fields, wrong types).
"""

import subprocess
from pathlib import Path

OUT = Path("fuzz/corpus/scene_file")
BASE = subprocess.run(
    ["target/release/hfdem", "run", "--print-scene"], check=True, capture_output=True, text=True
).stdout

SMALL = "[mesh]\nh = 0.25\n"
SEEDS = {
    "default": BASE,
    "case1-linear": "[loading]\nvelocity = 100.0\ninitial = \"linear\"\n",
    "coarse-f32": 'precision = "f32"\n' + SMALL,
    "both-ends": SMALL + '[loading]\nvelocity = 3000.0\nends = "both"\ninitial = "linear"\n',
    "expansion": SMALL + '[loading]\nvelocity = 3000.0\nends = "expansion"\ninitial = "linear"\n',
    "extrinsic": SMALL + '[cohesive]\ninsertion = "extrinsic"\ninserted_law = "shifted"\n',
    "flaws-scaled": 'strength_model = "flaws"\n' + SMALL + '[cohesive]\npenalty = "scaled"\n',
    "bk-gauss": SMALL + '[cohesive]\nmixed_mode = "benzeggagh_kenane"\nintegration = "gauss"\n',
    "adaptive": SMALL + "[loading]\nvelocity = 1.0\nfast_velocity = 300.0\nramp_time = 1e-7\n",
    "nan": "[loading]\nvelocity = nan\n",
    "huge-velocity": "[loading]\nvelocity = 1e30\n",
    "tiny-density": "[material]\ndensity = 1e-300\n",
    "huge-modulus": "[material]\nyoungs_modulus = 1e300\n",
    "tiny-specimen": "[specimen]\nlx = 1e-12\nly = 1e-12\nlz = 1e-12\n",
    "huge-penalty": "[cohesive]\nnormal_stiffness = 1e300\n",
    "unknown-field": "[loading]\nspeed = 3.0\n",
    "wrong-type": '[mesh]\ncase = "one"\n',
    "checkpoint": SMALL + '[output]\ncheckpoint_every = "10 s"\n',
}

OUT.mkdir(parents=True, exist_ok=True)
for name, text in SEEDS.items():
    (OUT / f"seed-{name}.toml").write_text(text)
print(f"{len(SEEDS)} seeds in {OUT}")
