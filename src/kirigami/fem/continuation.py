"""Continuation in a parameter ``t`` from 0 to 1 with a secant predictor and adaptive steps.

For a stiffening ramp (the 3D cell's bulk modulus, :class:`kirigami.models.cell3d.BulkRamp`),
where :func:`kirigami.fem.newton.solve_path`'s step control (double after an easy step, any
later cut-back counted against one budget for the whole ramp) saw-tooths: a step doubled
after one easy step fails, is halved, succeeds, is doubled and fails again, until the budget
is spent far short of ``t = 1``.  Here each step ``t_n -> t_n + dt``

* starts from the secant predictor ``z_n + (z_n - z_{n-1}) dt / (t_n - t_{n-1})`` (the
  linear extrapolation of the last two converged states; ``z_n`` when it is not admissible
  or on the first step);
* is solved by :func:`kirigami.fem.newton.newton` (Armijo line search, exact tangent) with the
  shifted direction of :class:`kirigami.fem.shifted_newton.ShiftedSolver`,
  ``(K + tau D) p = -r`` with the smallest shift ``tau >= 0`` that makes the tangent positive
  definite (plain Newton where it is), to the looser ``path_rtol`` short of ``t = 1``
  and to ``rtol`` at ``t = 1``;
* sets the next increment from the iterations ``n_it`` it took, ``dt <- dt min(grow,
  max(1/2, sqrt(target / n_it)))`` (Deuflhard's rule of thumb for Newton-type continuation:
  the predictor error is ``O(dt^2)``), with no growth on the step after a failure;
* on a failure halves ``dt`` and retries from the same state.  Only ``max_failures``
  *consecutive* failures, or ``dt < min_step``, end the ramp (``converged = False`` at
  the last ``t`` reached);
* except that, with ``descent_iterations > 0``, a ramp about to end so tries (at most
  ``max_descents`` times) one long solve from its last state to ``t + first_step`` with that
  many iterations: where the followed equilibrium has lost its stability or met a fold, the
  shifted Newton's energy descent needs many steps to reach the stable state past it (a
  snap-through), more than a step of the ramp is allowed, and just past the fold its residual
  is too small to lead it anywhere fast.  When it converges the ramp goes on
  from there (``first_step`` again, no secant across the jump); its step is marked ``descent``.

The result counts the iterations that needed a shift and says whether the tangent of the
last converged state is positive definite (``stable``: a stable equilibrium).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, replace

import numpy as np

from kirigami.fem.newton import NewtonSettings, PathResult, gradient_and_tangent, newton
from kirigami.fem.shifted_newton import ShiftedSolver, ShiftSettings, positive_definite

log = logging.getLogger("kirigami")


@dataclass(frozen=True)
class ContinuationSettings:
    """Step control of :func:`continuation`: first and smallest increment of ``t``, the largest
    growth factor, the Newton iterations a step aims at, consecutive failures allowed."""

    first_step: float = 1.0 / 16.0
    min_step: float = 1e-4
    max_step: float = 0.25
    grow: float = 1.5
    target_iterations: int = 5
    max_failures: int = 8
    shift: ShiftSettings = field(default_factory=ShiftSettings)
    descent_iterations: int = 0
    max_descents: int = 1

    def __post_init__(self) -> None:
        if not 0 < self.min_step <= self.first_step <= self.max_step <= 1:
            raise ValueError(f"continuation steps: 0 < min_step {self.min_step} <= first_step {self.first_step} "
                             f"<= max_step {self.max_step} <= 1 is required")
        if self.grow < 1 or self.target_iterations < 1 or self.max_failures < 1:
            raise ValueError("continuation: grow >= 1, target_iterations >= 1 and max_failures >= 1 are required")
        if self.descent_iterations < 0 or self.max_descents < 0:
            raise ValueError("continuation: descent_iterations >= 0 and max_descents >= 0 are required")


@dataclass
class ContinuationResult(PathResult):
    """A :class:`kirigami.fem.newton.PathResult` with the Newton iterations that needed a shift and
    whether the tangent of the last converged state (``z0`` if none) is positive definite; the long
    solves past a lost equilibrium that converged (``descents``)."""

    shifted_iterations: int = 0
    stable: bool | None = None
    descents: int = 0


def predictor(problem, history: list, target: float) -> np.ndarray:
    """The secant extrapolation of the last two converged ``(t, z)`` to ``target``; the last state
    when there is one only or the extrapolation is not admissible (infinite energy)."""
    (t1, z1) = history[-1]
    if len(history) < 2:
        return z1
    t0, z0 = history[-2]
    guess = z1 + (z1 - z0) * (target - t1) / (t1 - t0)
    return guess if np.isfinite(problem.energy(guess, target)) else z1


def continuation(problem, z0: np.ndarray, s: NewtonSettings, c: ContinuationSettings = ContinuationSettings(),
                 describe=None) -> ContinuationResult:
    """Follow ``problem``'s equilibrium from ``z0`` (converged at ``t = 0``) to ``t = 1`` (module docstring).

    Returns a :class:`ContinuationResult`: ``load`` the last ``t`` reached, ``steps`` the
    converged states (``load``, ``iterations``, ``shifted``, ``residual`` and ``describe(z)``),
    ``cutbacks`` the failed steps in all, ``shifted_iterations``, ``stable``, ``descents``.
    """
    out = ContinuationResult(z=z0.copy(), converged=False, load=0.0)
    solver = ShiftedSolver(s.linear_solver, c.shift)
    history, dt, failures, descent = [(0.0, z0.copy())], c.first_step, 0, False
    while history[-1][0] < 1.0 - 1e-12:
        t, z = history[-1]
        target = min(1.0, t + (c.first_step if descent else dt))
        step_settings = s if target >= 1.0 else replace(s, rtol=max(s.rtol, s.path_rtol))
        if descent:
            step_settings = replace(step_settings, max_iter=c.descent_iterations)
            log.info("continuation: a long solve (%d iterations) from t %.4f to %.4f", c.descent_iterations, t, target)
        solver.start_step()
        start = z if descent else predictor(problem, history, target)
        ok, z_new, its, res, reason = newton(problem, start, target, step_settings, out.timing, solver)
        shifted = solver.shifted
        out.iterations += its
        out.shifted_iterations += shifted
        if not ok:
            out.cutbacks += 1
            failures += 1
            dt *= 0.5
            log.info("continuation t %.4f failed (%s); increment %.3g", target, reason, dt)
            if descent or dt < c.min_step or failures > c.max_failures:
                if not descent and c.descent_iterations > 0 and out.descents < c.max_descents:
                    descent = True  # the ramp would end: one long solve first
                    continue
                out.reason = f"{reason} at t {target:.4f} after {failures} consecutive failures"
                break
            continue
        history = [(target, z_new)] if descent else [history[-1], (target, z_new)]
        step = {"load": target, "iterations": its, "shifted": shifted, "residual": res,
                **({"descent": True} if descent else {}), **(describe(z_new) if describe else {})}
        if descent:
            out.descents += 1
            dt, failures, descent = c.first_step, 0, False
        out.steps.append(step)
        log.info("continuation t %.4f converged in %d iterations (%d shifted), |r| = %.2e %s", target, its, shifted,
                 res, " ".join(f"{k}={v:.5g}" for k, v in step.items()
                               if k not in ("load", "iterations", "shifted", "residual")))
        factor = max(0.5, np.sqrt(c.target_iterations / max(its, 1)))
        dt = min(c.max_step, dt * min(c.grow if failures == 0 else 1.0, factor))
        failures = 0
    out.z, out.load = history[-1][1], float(history[-1][0])
    out.converged = bool(out.load >= 1.0 - 1e-12)
    solver.release()
    out.stable = positive_definite(gradient_and_tangent(problem)[1](out.z, out.load), s.linear_solver)
    log.info("continuation: the tangent at t %.4f is %spositive definite", out.load, "" if out.stable else "not ")
    out.timing["linear"] = dict(solver.timing)
    return out
