r"""No turning the target does not ask for: a total-variation term on a path design's turnings, and the
measures of what a path design turns where its target is straight.

Eq. 4 asks each row's top centre to lie near the target; it does not see how the rows turn between
them.  A zig-zag of full bends (``+beta_max, -beta_max, ...``) keeps the points near a straight line and
buys length, and the last rows, whose points barely move with their own turning, may point anywhere.
The total variation of the turning sequence, padded with a straight row at both ends
(``beta^{-1} = beta^n = 0``), over ``dtheta_max``,

.. math::

    \tau(u) = \frac{1}{\Delta\theta_\mathrm{max}} \sum_{i=0}^{n} \big|\beta^i - \beta^{i-1}\big|,

is the turning a design does beyond what it needs: a target of straight parts and arcs of constant
curvature asks for a piecewise-constant ``beta`` (its ``tau`` counts each change of curvature once), and
TV, unlike a squared difference, does not smear those steps.  Added with a weight ``w`` (mm),
``f_w = f_P + w tau``; :func:`straighten` polishes the optimum ``u_0`` (``f_0 = f_P(u_0)``) on ``f_w`` by
:func:`kirigami.design.optimisers.refine` (:func:`~kirigami.design.smoothness.weighted_refine`) for the weights of :data:`TURNING_WEIGHTS`, smallest first, and
keeps the largest whose plain objective stays within ``smoothness_tolerance_mm`` of ``f_0`` (it stops at
the first weight over it).  With ``smoothing = s > 0`` each ``|.|`` is ``sqrt(a^2 + s^2) - s`` (the
continuation of the objective).

:func:`path_measures`: the largest ``|beta|`` of a row lying wholly on a straight part of the target
(the target's turning over the arc the row's two end points project to is below :data:`STRAIGHT_TOL`;
a row past the target's end is on none),
and the tip's direction error ``|sum_i beta^i - theta_P|``, ``theta_P`` the direction of the target's
last segment (from ``+z`` towards ``+x``).
"""

from __future__ import annotations

import logging

import numpy as np

from kirigami.design.optimisers import OptimiserSettings
from kirigami.design.problems import PathProblem
from kirigami.design.smoothness import Regularised, weighted_refine

log = logging.getLogger("kirigami")

#: weights ``w`` (mm per ``dtheta_max`` of total variation) tried, smallest first
TURNING_WEIGHTS = (0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0)
#: a target's turning (rad) over a row's span below which the row is on a straight part
STRAIGHT_TOL = 1e-6


def turning_variation(problem: PathProblem, u, smoothing: float = 0.0) -> np.ndarray | float:
    """``tau(u)``: the total variation of ``beta`` padded with 0 at both ends, over ``dtheta_max``
    (vectorised over ``u``; each ``|a|`` smoothed to ``sqrt(a^2 + s^2) - s`` with ``smoothing = s``)."""
    beta = problem.decode(np.clip(np.asarray(u, dtype=float), 0.0, 1.0)) / problem.beta_max
    pad = np.zeros(beta.shape[:-1] + (1,))
    jumps = np.diff(np.concatenate([pad, beta, pad], axis=-1), axis=-1)
    tv = (np.sqrt(jumps**2 + smoothing**2) - smoothing).sum(axis=-1) if smoothing > 0 else np.abs(jumps).sum(axis=-1)
    return float(tv) if np.ndim(tv) == 0 else tv


class TurningRegularised(Regularised):
    """``problem`` with the objective ``f(u, smoothing) + weight tau(u, smoothing)``."""

    def objective(self, u, smoothing: float = 0.0) -> np.ndarray | float:
        return self.problem.objective(u, smoothing) + self.weight * turning_variation(self.problem, u, smoothing)


def arc_positions(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Arc length along ``polyline (m, 2)`` of the closest point to each of ``points (k, 2)``."""
    a, seg = polyline[:-1], np.diff(polyline, axis=0)
    ds = np.hypot(*seg.T)
    s0 = np.r_[0.0, np.cumsum(ds)][:-1]
    rel = points[:, None, :] - a[None]
    t = np.clip((rel * seg[None]).sum(-1) / ds[None] ** 2, 0.0, 1.0)
    d2 = ((rel - t[..., None] * seg[None]) ** 2).sum(-1)
    k = np.argmin(d2, axis=1)
    return s0[k] + t[np.arange(len(points)), k] * ds[k]


def target_turning(polyline: np.ndarray):
    """``(arc length of the interior vertices, |turning angle| there)`` of a polyline, and its end direction."""
    seg = np.diff(polyline, axis=0)
    ang = np.unwrap(np.arctan2(seg[:, 0], seg[:, 1]))
    s = np.cumsum(np.hypot(*seg.T))[:-1]
    return s, np.abs(np.diff(ang)), float(ang[-1])


def path_measures(problem: PathProblem, u) -> dict:
    """Where the design turns and the target does not: the rows on the target's straight parts, their
    largest ``|beta|`` (rad and over ``dtheta_max``), the tip's direction error (rad) and ``tau``."""
    p = problem.predict(np.clip(np.asarray(u, dtype=float), 0.0, 1.0))
    pts = np.column_stack([np.r_[0.0, p["x_mm"]], np.r_[0.0, p["z_mm"]]])
    line = problem.target.points
    s = arc_positions(pts, line)
    sv, turn, end_dir = target_turning(line)
    lo, hi = np.minimum(s[:-1], s[1:]), np.maximum(s[:-1], s[1:])
    inside = (sv[None, :] > lo[:, None] - 1e-9) & (sv[None, :] < hi[:, None] + 1e-9)
    on_straight = ((inside * turn[None, :]).sum(axis=1) < STRAIGHT_TOL) & (lo < problem.target.length - 1e-9)
    beta = np.abs(p["beta_rad"])
    big = float(beta[on_straight].max()) if on_straight.any() else 0.0
    tip = float(np.sum(p["beta_rad"]))
    return {"rows_on_straight_parts": np.flatnonzero(on_straight).tolist(),
            "max_turn_on_straight_parts_rad": big, "max_turn_on_straight_parts_over_dtheta_max": big / problem.beta_max,
            "tip_direction_rad": tip, "target_tip_direction_rad": end_dir,
            "tip_direction_error_rad": float(abs(np.angle(np.exp(1j * (tip - end_dir))))),
            "straight_rows": int(np.sum(p["straight"])), "turning_variation": turning_variation(problem, u)}


def straighten(problem: PathProblem, u0: np.ndarray, settings: OptimiserSettings, f0: float | None = None,
               weights: tuple[float, ...] = TURNING_WEIGHTS) -> tuple[np.ndarray, dict]:
    """The least-turning design near ``u0`` whose plain objective stays within the tolerance: ``(u, record)``.

    For each ``w`` of ``weights`` (smallest first), ``refine`` from ``u0`` on ``f + w tau``; the
    largest ``w`` with ``f(u_w) <= f0 + settings.smoothness_tolerance_mm`` is kept (the loop stops at the
    first over it).  ``record``: the weight kept, the plain objective and :func:`path_measures` before
    and after, and every weight tried.  No weight within the tolerance keeps ``u0``.
    """
    u0 = np.clip(np.asarray(u0, dtype=float), 0.0, 1.0)
    f0 = float(problem.objective(u0)) if f0 is None else float(f0)
    tol, tried = float(settings.smoothness_tolerance_mm), []
    best_u, best_w, best_f = u0, 0.0, f0
    for w in sorted(weights):
        run, f, ok, entry = weighted_refine(TurningRegularised(problem, w), u0, settings, f0 + tol, "turning")
        tau = turning_variation(problem, run.u)
        tried.append({**entry, "turning_variation": tau})
        log.info("turning: weight %g mm: plain objective %.6g mm (optimum %.6g + %g), turning variation %.4g, "
                 "%d evaluations, %.2f s: %s", w, f, f0, tol, tau, run.evaluations, run.wall_time_s,
                 "within" if ok else "over the tolerance, stop")
        if not ok:
            break
        best_u, best_w, best_f = run.u, w, f
    return best_u, {"enabled": True, "term": "w x total variation of beta / dtheta_max (zero-padded)",
                    "weight": best_w, "tolerance_mm": tol, "objective_before_mm": f0, "objective_after_mm": best_f,
                    "before": path_measures(problem, u0), "after": path_measures(problem, best_u), "tried": tried}
