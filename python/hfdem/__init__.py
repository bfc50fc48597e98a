"""hfdem from Python: the cohesive law of hfdem (Eqs. 1-6 of Zhou et al.,
Modelling 4(1) 2023, with the corrections of docs/theory.md) as a
vectorised numpy call, the Eq. (8) facet-strength sampler, mesh
statistics, and runs of a scene.

Units: mm, N, s, MPa, N/mm.

>>> import numpy as np, hfdem
>>> law = hfdem.Law()                      # Table 1
>>> t, state, status = law.update(np.array([[5e-5, 0.0, 0.0]]), 440.0)
>>> bool(state[0, 1] > 0)                  # damaged past the onset
True
"""

import json
import os

import numpy as np

from ._hfdem import HfdemError, Law, __version__, facet_strengths
from . import _hfdem

__all__ = ["HfdemError", "Law", "facet_strengths", "mesh_stats", "run", "__version__"]


def mesh_stats(case=None, h=None, mesh=None, lx=1.5, ly=0.5, lz=2.5, seed=0, structured=False):
    """Statistics of a mesh as `hfdem mesh --json` reports them (a dict):
    a Table 2 `case` (1-4), a box of cell size `h` (mm) and size lx x ly x
    lz, or a Gmsh file `mesh` (MSH 4.1 or 2.2)."""
    text = _hfdem.mesh_stats_json(
        case=case,
        h=h,
        mesh=None if mesh is None else os.fspath(mesh),
        lx=lx,
        ly=ly,
        lz=lz,
        seed=seed,
        structured=structured,
    )
    return json.loads(text)


def run(scene=None, progress=False, write=False):
    """Runs a scene to its end, the GIL released while it runs.

    `scene` is a TOML path (str or path-like), a dict with the TOML's
    structure (e.g. {"mesh": {"case": 1}, "loading": {"velocity": 100.0}}),
    or None for the built-in paper scene. `progress` reports on stderr;
    `write` writes the run's files to `output.dir` as `hfdem run` does.

    Returns (curve, summary): the curve a dict of numpy arrays (step,
    time, strain, stress, bottom_stress, damaged, failed), the summary the
    dict of `summary.json`. Bad input raises HfdemError with the CLI's
    message.
    """
    if scene is None:
        scene = {}
    if isinstance(scene, dict):
        curve, summary = _hfdem.run_json(json=json.dumps(scene), progress=progress, write=write)
    else:
        curve, summary = _hfdem.run_json(path=os.fspath(scene), progress=progress, write=write)
    columns = {k: np.asarray(v) for k, v in json.loads(curve).items()}
    for k in ("step", "damaged", "failed"):
        columns[k] = columns[k].astype(np.int64)
    return columns, json.loads(summary)
