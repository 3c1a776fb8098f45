r"""One design per target: a smoothness term on the row-to-row changes of an axisymmetric design.

Eq. 1 leaves a flat valley: ``2 n`` variables ``(H^i, delta1^i)`` against ``n + 1`` conditions (each row
on the target, the height), so its optimum is one point of many, and the optimiser's choice zig-zags
from row to row and moves with noise in the tables.  The roughness of the rows

.. math::

    \rho(u) = \sum_{i=0}^{n-2} \Big[\Big(\frac{H^{i+1}/L - H^i/L}{\Delta_H}\Big)^2
              + \Big(\frac{\delta_1^{i+1}/L - \delta_1^i/L}{\Delta_\delta}\Big)^2\Big]
            = \sum_{i=0}^{n-2} \big(u_H^{i+1} - u_H^i\big)^2 + \big(u_\delta^{i+1} - u_\delta^i\big)^2,

``Delta_H``, ``Delta_delta`` the spans of the cell table in ``H/L`` and ``delta1/L`` (1.5 and 0.16 for the
study's table), i.e. the squared row-to-row changes of the normalised variables ``u`` the optimisers
see.  (Unscaled, a change of ``delta1/L`` would cost ~90 times less than the same change of ``H/L`` although
``eps_z`` varies as much over the table's ``delta1`` span as over its ``H`` span; the rows then smooth
``H`` at the cost of a ``delta1`` zig-zag across half its range.)  Added with a weight ``w`` (mm per
unit^2),

.. math::

    f_w(u) = f_A(u) + w\,\rho(u),

it picks one point of the valley.  :func:`regularise` polishes the unregularised optimum ``u_0`` (plain
objective ``f_0 = f_A(u_0)``) on ``f_w`` by :func:`kirigami.design.optimisers.refine` for each ``w`` of
``smoothness_weights``, largest first, and keeps the first whose plain objective stays within
``smoothness_tolerance_mm`` of ``f_0``: ``f_A(u_w) <= f_0 + tol``.  If none does, ``u_0`` is kept
(weight 0).  Path designs (Eq. 4) are left as they are: their turnings are fixed by the path.
"""

from __future__ import annotations

import logging

import numpy as np

from kirigami.design.optimisers import OptimiserSettings, refine
from kirigami.design.problems import Problem

log = logging.getLogger("kirigami")


def roughness(problem: Problem, u) -> np.ndarray | float:
    r"""``rho(u) = sum_i (u_H^{i+1} - u_H^i)^2 + (u_delta^{i+1} - u_delta^i)^2``: the squared row-to-row changes
    of ``H/L`` and ``delta1/L``, each over the table's span (vectorised over ``u``)."""
    u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
    n = problem.n_rows
    rho = (np.diff(u[..., :n], axis=-1) ** 2).sum(axis=-1) + (np.diff(u[..., n:], axis=-1) ** 2).sum(axis=-1)
    return float(rho) if np.ndim(rho) == 0 else rho


def largest_changes(problem: Problem, u) -> dict[str, float]:
    """The largest row-to-row change of ``H/L`` and of ``delta1/L`` at ``u`` (0 for a single row)."""
    Hl, d = problem.decode(np.clip(np.asarray(u, dtype=float), 0.0, 1.0))
    return {"H_over_L": float(np.max(np.abs(np.diff(Hl)), initial=0.0)),
            "delta1_over_L": float(np.max(np.abs(np.diff(d)), initial=0.0))}


class Regularised:
    """``problem`` with the objective ``f(u, smoothing) + weight rho(u)``; every other attribute is the
    problem's (``n_var``, ``kind``, ``n_rows``, ``decode``, ``initial_guess``...), so the optimisers take it."""

    def __init__(self, problem: Problem, weight: float):
        self.problem, self.weight = problem, float(weight)

    def __getattr__(self, name: str):
        return getattr(self.problem, name)

    def objective(self, u, smoothing: float = 0.0) -> np.ndarray | float:
        """``f_w = f + w rho`` (mm); ``smoothing`` smooths ``f`` only (``rho`` is smooth)."""
        return self.problem.objective(u, smoothing) + self.weight * roughness(self.problem, u)


def unregularised_record(problem: Problem, u0: np.ndarray, f0: float, reason: str) -> dict:
    """The record of a design kept without the smoothness term, and why."""
    rho, big = roughness(problem, u0), largest_changes(problem, u0)
    return {"enabled": False, "reason": reason, "weight": 0.0, "objective_before_mm": f0, "objective_after_mm": f0,
            "roughness_before": rho, "roughness_after": rho, "max_change_before": big, "max_change_after": big,
            "tried": []}


def weighted_refine(regularised: Regularised, u0: np.ndarray, settings: OptimiserSettings, limit: float,
                    what: str):
    """:func:`refine` from ``u0`` on a regularised objective of weight ``regularised.weight``; ``(run, plain
    objective, whether it is <= limit, the record of the try)``."""
    w = regularised.weight
    run = refine(regularised, u0, settings, name=f"{what} w={w:g}")
    f = float(regularised.problem.objective(run.u))
    ok = f <= limit
    return run, f, ok, {"weight": w, "objective_mm": f, "evaluations": run.evaluations,
                        "wall_time_s": run.wall_time_s, "within_tolerance": ok}


def regularise(problem: Problem, u0: np.ndarray, settings: OptimiserSettings | dict | None = None,
               f0: float | None = None) -> tuple[np.ndarray, dict]:
    """The smoothest design near ``u0`` whose plain objective stays within the tolerance: ``(u, record)``.

    For each ``w`` of ``settings.smoothness_weights`` (largest first), :func:`refine` from ``u0`` on
    ``f + w rho``; the first ``w`` with ``f(u_w) <= f0 + settings.smoothness_tolerance_mm`` is kept
    (``f0 = f(u0)`` unless given).  ``record``: the weight kept, the plain objective, the roughness and
    the largest row-to-row changes before and after, and every weight tried.  A path problem, an empty
    weight list or no weight within the tolerance returns ``u0`` itself.
    """
    s = settings if isinstance(settings, OptimiserSettings) else OptimiserSettings.from_config(settings)
    u0 = np.clip(np.asarray(u0, dtype=float), 0.0, 1.0)
    f0 = float(problem.objective(u0)) if f0 is None else float(f0)
    if problem.kind != "axisymmetric":
        return u0, {"enabled": False, "reason": f"a {problem.kind} design has no smoothness term", "weight": 0.0,
                    "objective_before_mm": f0, "objective_after_mm": f0, "tried": []}
    if not s.smoothness_weights:
        return u0, unregularised_record(problem, u0, f0, "no smoothness weights (designs.optimisers)")
    tol, rho0, tried = float(s.smoothness_tolerance_mm), roughness(problem, u0), []
    for w in sorted(s.smoothness_weights, reverse=True):
        run, f, ok, entry = weighted_refine(Regularised(problem, w), u0, s, f0 + tol, "smoothness")
        rho = roughness(problem, run.u)
        tried.append({**entry, "roughness": rho})
        log.info("smoothness: weight %g mm: plain objective %.6g mm (optimum %.6g + %g), roughness %.6g "
                 "(was %.6g), %d evaluations, %.2f s: %s", w, f, f0, tol, rho, rho0, run.evaluations,
                 run.wall_time_s, "kept" if ok else "over the tolerance")
        if ok:
            return run.u, {"enabled": True, "weight": w, "tolerance_mm": tol, "objective_before_mm": f0,
                           "objective_after_mm": f, "roughness_before": rho0, "roughness_after": rho,
                           "max_change_before": largest_changes(problem, u0),
                           "max_change_after": largest_changes(problem, run.u), "tried": tried}
    log.warning("smoothness: no weight of %s keeps the plain objective within %g mm of %.6g mm; the "
                "unregularised design is kept", list(s.smoothness_weights), tol, f0)
    rec = unregularised_record(problem, u0, f0, "no weight within the tolerance")
    rec["tried"] = tried
    return u0, rec
