"""Targets from real sources: a dense or noisy polyline brought, once on loading, to what a design resolves.

* :func:`douglas_peucker`: the Douglas-Peucker simplification to a tolerance ``tol`` (mm): the
  endpoints are kept, every point of the input lies within ``tol`` of the result and every point
  of the result within ``tol`` of the input.  Its vertices are input vertices, so a profile's ``z``
  stays strictly increasing and its height ``z_last - z_0`` is unchanged.
* :func:`smoothed`: an optional Gaussian smoothing of width ``sigma`` (mm) for a digitised profile's
  jitter, ``r(z)`` along ``z`` (axisymmetric) or ``x(s), z(s)`` along the arc length ``s`` (path),
  with odd reflection at both ends so the endpoints and any straight stretch are kept.
* :func:`prepare`: both, with the report a design's ``summary.json`` records (points before and
  after, the largest deviation, the smoothing's effect).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from scipy.ndimage import gaussian_filter1d

#: samples of the smoothing grid per ``sigma`` (at least; more when the input is denser, up to 64)
GRID_PER_SIGMA = 8
MAX_GRID_PER_SIGMA = 64
#: the kernel is cut at this many ``sigma``
TRUNCATE = 4.0


class ResampleError(ValueError):
    """A smoothing or resampling that cannot be done on this polyline; the message says why."""


def douglas_peucker(points: np.ndarray, tol: float) -> np.ndarray:
    """Douglas-Peucker simplification of the polyline ``points (m, 2)`` to ``tol`` (mm), endpoints kept.

    Recursively: keep the vertex farthest from the chord of a run when it is farther than ``tol``,
    split there, else replace the run by its chord (``shapely.simplify`` without topology repair).
    """
    line = shapely.simplify(shapely.LineString(np.asarray(points, dtype=float)), float(tol), preserve_topology=False)
    return np.asarray(line.coords, dtype=float)


def deviation(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Distance (mm) of every point of ``points (n, 2)`` to the polyline ``(m, 2)``."""
    return shapely.distance(shapely.points(np.asarray(points, dtype=float)), shapely.LineString(polyline))


def two_way_deviation(a: np.ndarray, b: np.ndarray) -> float:
    """``max(max_i d(a_i, B), max_j d(b_j, A))``: the largest distance between the polylines' vertices and
    the other polyline (mm)."""
    return float(max(deviation(a, b).max(), deviation(b, a).max()))


def arc_length(points: np.ndarray) -> np.ndarray:
    """Cumulative length ``s_k`` of the polyline at its vertices, ``s_0 = 0``."""
    return np.r_[0.0, np.cumsum(np.hypot(*np.diff(points, axis=0).T))]


def _odd_padded(v: np.ndarray, pad: int) -> np.ndarray:
    """``v`` extended by ``pad`` samples at each end, reflected through its end values (``2 v_0 - v_k``)."""
    head = 2.0 * v[0] - v[pad:0:-1]
    tail = 2.0 * v[-1] - v[-2:-pad - 2:-1]
    return np.concatenate([head, v, tail])


def smoothed(points: np.ndarray, kind: str, sigma: float) -> np.ndarray:
    """The polyline smoothed by a Gaussian of standard deviation ``sigma`` (mm).

    The parameter ``t`` is ``z`` for an axisymmetric profile (``r`` is smoothed, ``z`` is the grid)
    and the arc length for a path (``x`` and ``z`` are).  The coordinates are interpolated linearly
    onto a uniform grid of ``t`` (spacing ``sigma / 8``, finer for denser input, down to
    ``sigma / 64``), padded by odd reflection ``v(t_0 - u) = 2 v(t_0) - v(t_0 + u)`` at both ends
    and convolved with the kernel cut at ``4 sigma``: a symmetric kernel on the odd extension
    returns ``v(t_0)`` at the end, so the endpoints (and the height or the start) are kept, and a
    linear stretch is unchanged.  ``sigma`` must be at most a quarter of the span of ``t``.
    """
    pts = np.asarray(points, dtype=float)
    t = pts[:, 1] if kind == "axisymmetric" else arc_length(pts)
    values = pts[:, [0]] if kind == "axisymmetric" else pts
    span = float(t[-1] - t[0])
    if not 0.0 < sigma <= span / TRUNCATE:
        raise ResampleError(f"smoothing width {sigma:g} mm must be in (0, {span / TRUNCATE:.4g}] mm: a quarter of the "
                            f"target's {'height' if kind == 'axisymmetric' else 'length'} {span:.4g} mm")
    spacing = span / max(len(pts) - 1, 1)
    h = min(max(spacing, sigma / MAX_GRID_PER_SIGMA), sigma / GRID_PER_SIGMA)
    n = int(math.ceil(span / h)) + 1
    grid = np.linspace(t[0], t[-1], n)
    pad = int(math.ceil(TRUNCATE * sigma / (span / (n - 1))))
    pad = min(pad, n - 1)
    out = np.empty((n, values.shape[1]))
    for j in range(values.shape[1]):
        v = np.interp(grid, t, values[:, j])
        s = gaussian_filter1d(_odd_padded(v, pad), sigma / (span / (n - 1)), mode="nearest", truncate=TRUNCATE)
        out[:, j] = s[pad:pad + n]
        out[[0, -1], j] = v[[0, -1]]
    return np.column_stack([out[:, 0], grid]) if kind == "axisymmetric" else out


def prepare(points: np.ndarray, kind: str, tolerance: float, exact_up_to: int, smooth: float = 0.0,
            always: bool = False) -> tuple[np.ndarray, float, dict]:
    """The polyline a design uses, the size it keeps and the report: smoothing (when ``smooth > 0``), then
    Douglas-Peucker to ``tolerance`` when smoothed, ``always``, or when it has more than ``exact_up_to``
    points (a target of at most that many is used as written).

    Returns ``(points, length, report)``: ``length`` is the polyline's before simplification (the
    path's length ``L_P`` a design aims for; a profile's height is kept by the endpoints).  The report:
    ``points_read``, ``points_used``, ``resampled``, ``tolerance_mm``, ``max_deviation_mm`` (the
    largest distance of the points read, smoothed when asked, from the polyline used) and
    ``smoothing`` (``sigma_mm``, ``max_change_mm``, ``rms_change_mm``: the distance of the points read
    from the smoothed polyline) or None.
    """
    pts = np.asarray(points, dtype=float)
    report: dict = {"points_read": int(len(pts)), "tolerance_mm": float(tolerance), "smoothing": None}
    work = pts
    if smooth:
        work = smoothed(pts, kind, float(smooth))
        change = deviation(pts, work)
        report["smoothing"] = {"sigma_mm": float(smooth), "max_change_mm": float(change.max()),
                               "rms_change_mm": float(np.sqrt(np.mean(change**2)))}
    resample = bool(smooth) or always or len(pts) > exact_up_to
    used = douglas_peucker(work, tolerance) if resample else work
    report.update({"points_used": int(len(used)), "resampled": resample,
                   "max_deviation_mm": float(deviation(work, used).max()) if resample else 0.0})
    if not resample:
        report["kept_as_read"] = f"{len(pts)} points, no more than {exact_up_to}"
    return used, float(np.sum(np.hypot(*np.diff(work, axis=0).T))), report
