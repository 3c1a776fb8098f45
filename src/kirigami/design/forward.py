r"""Forward models of the inverse design (Eqs. 2-3 and 5-6 of Jin et al. 2020) and the distance to a target.

* :func:`axisymmetric_rows`: Eqs. 2-3, where the rows of an axisymmetric design sit inflated.
* :func:`path_rows`: Eqs. 5-6, the centre line of a planar path design.
* :func:`polyline_distance`: ``d[(p), A]`` of Eqs. 1 and 4, the distance to the closest point of a polyline.
"""

from __future__ import annotations

import numpy as np

from kirigami.inputs.resample import douglas_peucker


#: point-segment pairs per pass of :func:`polyline_distance`: each temporary stays under 128 KiB, glibc's
#: threshold above which every allocation is a fresh ``mmap`` whose pages fault in again on each pass; a
#: batch of 51 designs x 50 rows against 111 segments took 3.8 ms instead of 11.2 ms in one pass
#: (docs/model.md section 10, "Session 16").  The arithmetic per pair is the same.
PAIRS_PER_PASS = 15000


def polyline_distance(points: np.ndarray, polyline: np.ndarray, squared: bool = False) -> np.ndarray:
    """Distance (or its square) from ``points[..., 2]`` to the closest point of the polyline ``(m, 2)``.

    For each segment ``a + t (b - a)``, ``t = clip((p - a).(b - a) / |b - a|^2, 0, 1)``;
    the distance is the smallest ``|p - a - t (b - a)|``.  Vectorised over points and segments, in passes
    of at most :data:`PAIRS_PER_PASS` point-segment pairs.
    """
    points = np.asarray(points, dtype=float)
    segments = _segments(polyline)
    per_pass = max(1, PAIRS_PER_PASS // max(1, segments[0].size))
    flat = points.reshape(-1, 2)
    if flat.shape[0] <= per_pass:
        d2 = _squared_distance(points, segments)
    else:
        d2 = np.empty(flat.shape[0])
        for k in range(0, flat.shape[0], per_pass):
            d2[k:k + per_pass] = _squared_distance(flat[k:k + per_pass], segments)
        d2 = d2.reshape(points.shape[:-1])
    return d2 if squared else np.sqrt(d2)


def _segments(polyline: np.ndarray) -> tuple[np.ndarray, ...]:
    """``(a_x, a_y, (b - a)_x, (b - a)_y, 1/|b - a|^2)`` of the polyline's segments."""
    ax, ay = polyline[:-1, 0], polyline[:-1, 1]
    bx, by = polyline[1:, 0] - ax, polyline[1:, 1] - ay
    return ax, ay, bx, by, 1.0 / (bx * bx + by * by)


def _squared_distance(points: np.ndarray, segments: tuple[np.ndarray, ...]) -> np.ndarray:
    """The smallest squared distance of each point to the segments (:func:`polyline_distance`)."""
    ax, ay, bx, by, inv = segments
    px = points[..., 0, None] - ax
    py = points[..., 1, None] - ay
    t = (px * bx + py * by) * inv
    np.clip(t, 0.0, 1.0, out=t)
    px -= t * bx
    py -= t * by
    px *= px
    py *= py
    px += py
    return px.min(axis=-1)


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

