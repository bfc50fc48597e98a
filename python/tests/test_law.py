"""The law through Python: the vectorised call against analytic values
of the law (docs/theory.md), the kernel's invariants, and its errors."""

import numpy as np
import pytest

import hfdem

K1 = 4.6e7
G1C = 0.04


def test_elastic_below_onset_is_the_penalty():
    law = hfdem.Law()
    d = np.array([[1e-6, 2e-6, -3e-6], [-5e-6, 0.0, 0.0]])
    t, state, status = law.update(d, 440.0)
    np.testing.assert_allclose(t, K1 * d, rtol=1e-15)
    assert (status == 0).all()
    assert (state[:, 1] == 0.0).all()


def test_mode_i_dissipates_g1c_at_any_step_count():
    # Proportional mode I to past the final opening 2 G1c / s, in one
    # vectorised call per step over points of different strengths.
    law = hfdem.Law()
    s = np.array([300.0, 380.0, 440.0, 500.0])
    dc = 2.0 * G1C / s
    state = np.zeros((4, 3))
    for i in range(1, 51):
        d = np.zeros((4, 3))
        d[:, 0] = 1.05 * dc * i / 50
        t, new, status = law.update(d, s, state)
        assert (new[:, 1] >= state[:, 1]).all(), "damage never decreases"
        state = new
    assert (state[:, 1] == 1.0).all()
    np.testing.assert_allclose(state[:, 2], G1C, rtol=1e-9)
    assert (t == 0.0).all()


def test_benzeggagh_kenane_matches_moose():
    # MOOSE bilinear_mixed_energy (docs/theory.md#mixed-mode-criteria):
    # penalty 100, G1c 1, GIIc 2, strengths 1, eta 2: mixed 1.25.
    law = hfdem.Law(100.0, 100.0, 1.0, 1.0, 1.0, 2.0, 2.0, mixed_mode="benzeggagh_kenane")
    state = np.zeros((1, 3))
    for i in range(1, 11):
        _, state, _ = law.update(np.array([[0.6 * i, 0.6 * i, 0.0]]), 1.0, state)
    assert state[0, 1] == 1.0
    assert abs(state[0, 2] - 1.25) < 1e-12


def test_rejected_points_keep_their_state():
    law = hfdem.Law()
    state = np.array([[1e-5, 0.3, 0.01], [1e-5, 0.3, 0.01]])
    t, new, status = law.update(np.array([[np.nan, 0, 0], [1e-5, 0, 0]]), np.array([440.0, 1e9]), state)
    assert list(status) == [1, 2]
    np.testing.assert_array_equal(new, state)
    assert (t == 0.0).all()


def test_bad_input_raises_with_the_field_named():
    with pytest.raises(hfdem.HfdemError, match="normal_toughness"):
        hfdem.Law(normal_toughness=-1.0)
    with pytest.raises(hfdem.HfdemError, match="exponent"):
        hfdem.Law(exponent=0.5)
    hfdem.Law(exponent=0.5, mixed_mode="benzeggagh_kenane")
    with pytest.raises(hfdem.HfdemError, match="mixed_mode"):
        hfdem.Law(mixed_mode="bk")
    law = hfdem.Law()
    with pytest.raises(hfdem.HfdemError, match="opening"):
        law.update(np.zeros((3, 2)), 440.0)
    with pytest.raises(hfdem.HfdemError, match="strength"):
        law.update(np.zeros((3, 3)), np.ones(2))
    with pytest.raises(hfdem.HfdemError, match="state"):
        law.update(np.zeros((3, 3)), 440.0, np.zeros((2, 3)))
    assert issubclass(hfdem.HfdemError, ValueError)
