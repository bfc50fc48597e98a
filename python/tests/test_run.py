"""Runs and meshes through Python: the curve and summary of a short run,
the same seed giving the same run, errors with the CLI's messages."""

import threading

import numpy as np
import pytest

import hfdem

# The built-in scene (Case 1) at v0 = 100 mm/s with the linear start: about
# a second.
FAST = {"loading": {"velocity": 100.0, "initial": "linear"}}


def test_run_returns_curve_and_summary():
    curve, summary = hfdem.run(FAST)
    assert set(curve) >= {"strain", "stress", "step", "failed"}
    assert len(curve["strain"]) > 50
    assert np.all(np.diff(curve["strain"]) >= 0)
    # The summary's peak is read from every step, so it bounds the rows'.
    assert summary["peak_stress"] >= curve["stress"].max() - 1e-9
    assert 300.0 < summary["peak_stress"] < 600.0
    assert summary["tets"] > 600 and summary["fragments"] >= 2


def test_same_seed_same_run_and_gil_released():
    results = []

    def work():
        results.append(hfdem.run(FAST)[1]["peak_stress"])

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 2 and results[0] == results[1]


def test_run_from_toml_path(tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text('[loading]\nvelocity = 100.0\ninitial = "linear"\n')
    a = hfdem.run(path)[1]["peak_stress"]
    b = hfdem.run(FAST)[1]["peak_stress"]
    assert a == b


def test_bad_scene_raises_with_the_field():
    with pytest.raises(hfdem.HfdemError, match="material.poisson_ratio"):
        hfdem.run({"material": {"poisson_ratio": 0.5}})
    with pytest.raises(hfdem.HfdemError, match="unknown field"):
        hfdem.run({"loading": {"speed": 1.0}})
    with pytest.raises(hfdem.HfdemError):
        hfdem.run("/nonexistent/scene.toml")


def test_mesh_stats_of_a_case():
    m = hfdem.mesh_stats(case=2)
    assert m["case"] == 2 and m["cohesive"] > 6000
    with pytest.raises(hfdem.HfdemError, match="case"):
        hfdem.mesh_stats(case=7)
