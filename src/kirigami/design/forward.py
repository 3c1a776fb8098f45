r"""Forward models of the inverse design (Eqs. 2-3 and 5-6 of Jin et al. 2020) and the distance to a target.

* :func:`axisymmetric_rows`: Eqs. 2-3, where the rows of an axisymmetric design sit inflated.
* :func:`path_rows`: Eqs. 5-6, the centre line of a planar path design.
* :func:`polyline_distance`: ``d[(p), A]`` of Eqs. 1 and 4, the distance to the closest point of a polyline.
"""

from __future__ import annotations

import numpy as np

from kirigami.inputs.resample import douglas_peucker


def polyline_distance(points: np.ndarray, polyline: np.ndarray, squared: bool = False) -> np.ndarray:
    """Distance (or its square) from ``points[..., 2]`` to the closest point of the polyline ``(m, 2)``.

    For each segment ``a + t (b - a)``, ``t = clip((p - a).(b - a) / |b - a|^2, 0, 1)``;
    the distance is the smallest ``|p - a - t (b - a)|``.  Vectorised over points and segments.
    """
    ax, ay = polyline[:-1, 0], polyline[:-1, 1]
    bx, by = polyline[1:, 0] - ax, polyline[1:, 1] - ay
    inv = 1.0 / (bx * bx + by * by)
    px = points[..., 0, None] - ax
    py = points[..., 1, None] - ay
    t = (px * bx + py * by) * inv
    np.clip(t, 0.0, 1.0, out=t)
    px -= t * bx
    py -= t * by
    px *= px
    py *= py
    px += py
    d2 = px.min(axis=-1)
    return d2 if squared else np.sqrt(d2)


def simplified(polyline: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """The polyline without its (to ``tol`` mm) collinear vertices: the same distances, fewer segments.

    Douglas-Peucker at ``tol`` (:func:`kirigami.inputs.resample.douglas_peucker`); the default only drops
    exactly collinear points: a target's resampling to what a design resolves is done once, on loading
    (:class:`kirigami.inputs.targets.TargetSettings`)."""
    return douglas_peucker(polyline, tol)


def axisymmetric_rows(H, eps_z, eps_phi, R: float):
    """Eqs. 2-3: ``r^i = R (1 + eps_phi^i)``, ``z^i = h^i/2 + sum_{j<i} h^j``, ``h = H (1 + eps_z)``.

    Arrays broadcast over leading axes (rows last).  Returns ``(r, z, z_top)``.
    """
    h = np.asarray(H) * (1.0 + np.asarray(eps_z))
    top = np.cumsum(h, axis=-1)
    return R * (1.0 + np.asarray(eps_phi)), top - h / 2.0, top[..., -1]


def path_rows(h, beta):
    """Eqs. 5-6: ``theta^j = beta^j/2 + sum_{k<j} beta^k``, ``x^i = sum_{j<=i} h^j sin theta^j``,
    ``z^i = sum_{j<=i} h^j cos theta^j``.  Returns ``(x, z, theta)``."""
    h = np.asarray(h, dtype=float)
    beta = np.asarray(beta, dtype=float)
    theta = np.cumsum(beta, axis=-1) - beta / 2.0
    return np.cumsum(h * np.sin(theta), axis=-1), np.cumsum(h * np.cos(theta), axis=-1), theta

