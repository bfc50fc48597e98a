"""The Eq. (8) sampler through Python: reproducible per facet, and its
sample statistics against the Weibull law it samples."""

import math

import numpy as np
import pytest

import hfdem


def test_strengths_are_per_facet_and_chunk_free():
    area = np.linspace(0.005, 0.03, 1000)
    whole = hfdem.facet_strengths(area, seed=7)
    parts = np.concatenate([hfdem.facet_strengths(area[:333], 7), hfdem.facet_strengths(area[333:], 7, first=333)])
    np.testing.assert_array_equal(whole, parts)
    assert not np.array_equal(whole, hfdem.facet_strengths(area, seed=8))


def test_strengths_follow_the_weibull_law():
    # At A = A0 Eq. (8) is a Weibull law of modulus m0 and scale sigma_0:
    # mean sigma_0 Gamma(1 + 1/m0); 2e5 samples put the mean within 0.1 %.
    n = 200_000
    s = hfdem.facet_strengths(np.full(n, 0.013), seed=3)
    mean = 440.0 * math.gamma(1.0 + 1.0 / 11.0)
    assert abs(s.mean() / mean - 1.0) < 1e-3
    # P(s <= sigma_0) = 1 - 1/e.
    assert abs((s <= 440.0).mean() - (1.0 - math.exp(-1.0))) < 5e-3


def test_bad_area_is_named():
    with pytest.raises(hfdem.HfdemError, match=r"area\[2\]"):
        hfdem.facet_strengths(np.array([0.01, 0.02, 0.0]), seed=1)
    with pytest.raises(hfdem.HfdemError):
        hfdem.facet_strengths(np.array([0.01]), seed=1, m0=-1.0)
