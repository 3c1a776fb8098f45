r"""Bilinear interpolation on a rectilinear grid, for the design objectives' many small queries.

On the cell ``[x_i, x_{i+1}] x [y_j, y_{j+1}]`` that holds ``(x, y)``, with
``s = (x - x_i)/(x_{i+1} - x_i)`` and ``t = (y - y_j)/(y_{j+1} - y_j)``,

.. math::

    v(x, y) = v_{ij} (1-s)(1-t) + v_{i,j+1} (1-s) t + v_{i+1,j} s (1-t) + v_{i+1,j+1} s t .

This is :class:`scipy.interpolate.RegularGridInterpolator` with ``method='linear'``, term by term and in
its order of summation (scipy 1.17: the interval ``x_i <= x < x_{i+1}``, the last one closed), so the two
agree bit for bit (``tests/test_lookups.py``).  It exists because the optimisers evaluate a design of 20 rows
one point at a time: scipy's interpolator spends about 180 us per call on checking and reshaping its
input, this about 30 us (docs/model.md section 10, "Session 16").  The caller keeps the query inside the
grid; a NaN coordinate gives NaN.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Bilinear:
    """``v(x, y)`` bilinear between the grid's values; ``values`` is ``(x.size, y.size, k)``."""

    x: np.ndarray
    y: np.ndarray
    values: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "_corners", self.values.reshape(-1, self.values.shape[-1]))
        object.__setattr__(self, "_steps", (np.diff(self.x), np.diff(self.y)))

    def __call__(self, x, y) -> np.ndarray:
        """The ``k`` interpolated values at each ``(x, y)``: shape ``x.shape + (k,)``."""
        i, s = _interval(self.x, self._steps[0], x)
        j, t = _interval(self.y, self._steps[1], y)
        s1, t1, ny, v = 1.0 - s, 1.0 - t, self.y.size, self._corners
        k = i * ny + j
        out = v.take(k, axis=0) * (s1 * t1)[..., None]
        out += v.take(k + 1, axis=0) * (s1 * t)[..., None]
        out += v.take(k + ny, axis=0) * (s * t1)[..., None]
        out += v.take(k + ny + 1, axis=0) * (s * t)[..., None]
        return out


def _interval(grid: np.ndarray, steps: np.ndarray, x) -> tuple[np.ndarray, np.ndarray]:
    """``(i, (x - grid_i)/(grid_{i+1} - grid_i))`` with ``grid_i <= x < grid_{i+1}``, ``i`` in ``[0, n - 2]``
    (the first and last intervals extended outwards; a NaN falls in the last)."""
    i = np.searchsorted(grid[1:-1], x, side="right")
    return i, (x - grid[i]) / steps[i]
