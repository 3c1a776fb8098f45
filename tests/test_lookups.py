"""The design objective's two lookups: the cell table's bilinear interpolation and the distance to a polyline.

Both are written for speed (docs/model.md section 10, "Session 16"); these tests hold them to what they
replace or split: scipy's ``RegularGridInterpolator`` bit for bit, and the one-pass distance bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

from kirigami.design import forward
from kirigami.design.forward import polyline_distance
from kirigami.inputs.bilinear import Bilinear

X = np.array([0.5, 0.75, 1.0, 1.5, 2.0])
Y = np.array([0.02, 0.05, 0.08, 0.12, 0.15, 0.18])


def _values(k: int = 3) -> np.ndarray:
    rng = np.random.default_rng(3)
    return rng.normal(size=(X.size, Y.size, k))


def test_bilinear_is_scipys_linear_interpolator_bit_for_bit():
    v = _values()
    ref = RegularGridInterpolator((X, Y), v, method="linear")
    rng = np.random.default_rng(0)
    gx, gy = np.meshgrid(X, Y, indexing="ij")
    x = np.r_[rng.uniform(X[0], X[-1], 5000), gx.ravel(), X[0], X[-1]]
    y = np.r_[rng.uniform(Y[0], Y[-1], 5000), gy.ravel(), Y[-1], Y[0]]
    got = Bilinear(X, Y, v)(x, y)
    assert got.shape == (x.size, 3)
    assert np.array_equal(got, ref(np.column_stack([x, y])))
    # the grid's own values at its points, and any leading shape
    assert np.array_equal(Bilinear(X, Y, v)(gx, gy), v)


def test_bilinear_by_hand_and_nan():
    v = np.zeros((2, 2, 1))
    v[1, 0, 0], v[0, 1, 0], v[1, 1, 0] = 1.0, 2.0, 4.0  # v = x + 2 y + x y on the unit square
    b = Bilinear(np.array([0.0, 1.0]), np.array([0.0, 1.0]), v)
    x, y = np.array([0.25, 0.5, 1.0]), np.array([0.5, 0.5, 0.0])
    np.testing.assert_allclose(b(x, y)[:, 0], x + 2 * y + x * y, rtol=0, atol=1e-15)
    assert np.isnan(b(np.array([np.nan]), np.array([0.5]))).all()
    assert b(np.float64(0.5), np.float64(0.5)).shape == (1,)


def _distance_by_hand(p, poly):
    best = np.inf
    for a, b in zip(poly[:-1], poly[1:]):
        t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
        best = min(best, float(np.hypot(*(p - a - t * (b - a)))))
    return best


@pytest.mark.parametrize("per_pass", [7, 64, 10**9])
def test_polyline_distance_in_passes_is_the_one_pass_distance(monkeypatch, per_pass):
    rng = np.random.default_rng(1)
    poly = np.cumsum(rng.uniform(0.1, 2.0, (40, 2)), axis=0)
    pts = rng.uniform(0.0, 60.0, (7, 11, 2))
    one_pass = polyline_distance(pts, poly, squared=True)
    monkeypatch.setattr(forward, "PAIRS_PER_PASS", per_pass)
    got = polyline_distance(pts, poly, squared=True)
    assert got.shape == (7, 11)
    assert np.array_equal(got, one_pass)
    flat = pts.reshape(-1, 2)
    np.testing.assert_allclose(np.sqrt(got).ravel(), [_distance_by_hand(p, poly) for p in flat], rtol=1e-12)
