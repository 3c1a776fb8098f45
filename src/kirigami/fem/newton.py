"""Newton's method on a total potential with a load ramp (knows nothing of kirigami).

A *problem* offers ``assemble(z, load) -> (Pi, r, K)`` (potential, its gradient
and exact Hessian), ``energy(z, load) -> Pi`` (``+inf`` outside the admissible
set) and ``force_scale`` (the norm the residual tolerance is relative to).

Each load step solves ``r(z; load) = 0`` by Newton with a backtracking line
search on ``Pi`` (Armijo), so no step leaves the admissible set.  A step whose
line search accepts only steps shorter than ``stall_step`` for ``stall_iterations``
iterations in a row has stalled (it crawls towards the edge of the admissible
set, e.g. rubber near its locking stretch) and fails, so the ramp cuts back
instead of halving its way down to a step of 1e-8.  The ramp
starts with ``load_steps`` equal increments, grows the increment after easy
steps, halves the increment it tried after a failed one (the *cut-back*; not the
running increment, which after easy steps can exceed what is left to a stop or
the full load, so halving it could retry the same load from the same state),
and predicts each step's start by extrapolating the last two converged states.  Close to convergence
(``|r| <= chord_rtol`` times the force scale) an iteration reuses the step's last factorised tangent
instead of assembling and factoring a new one (a *chord* step: triangular solves only), for as long as each
such step shrinks the residual by ``chord_contraction`` at least; the converged state is the same to the
tolerance, since only the residual decides convergence.  A step short of the full
load is only a way to the next one, so it stops at the looser ``path_rtol``; the
last step converges to ``rtol``.  A ramp may be given *stops*: load factors it
must land on (an increment never steps over one), where it converges to ``rtol``
as at full load and marks the step ``stop = True``: the recorded states of a
load path.  A ramp that cannot go on
(increment below ``min_increment``, or more than ``max_cutbacks`` cut-backs)
ends with ``converged = False`` and the last load it reached.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace

import numpy as np

from kirigami.fem import linsolve

log = logging.getLogger("kirigami")


@dataclass(frozen=True)
class NewtonSettings:
    rtol: float = 1e-8
    max_iter: int = 25
    load_steps: int = 8
    min_increment: float = 1e-4
    max_cutbacks: int = 12
    linear_solver: str = "auto"
    path_rtol: float = 1e-5
    stall_step: float = 1e-3
    stall_iterations: int = 3  # 0: never stop a step for stalling
    chord_rtol: float = 1e-3  # reuse the last factorisation below this relative residual (0: never)
    chord_contraction: float = 0.1  # ... while each reuse shrinks the residual by this factor at least

    @classmethod
    def from_config(cls, solver: dict) -> "NewtonSettings":
        return cls(
            rtol=solver["newton_rtol"],
            max_iter=solver["newton_max_iter"],
            load_steps=solver["load_steps"],
            min_increment=solver["min_load_increment"],
            max_cutbacks=solver["max_cutbacks"],
            linear_solver=solver["linear_solver"],
            path_rtol=solver.get("path_rtol", cls.path_rtol),
            stall_step=solver.get("stall_step", cls.stall_step),
            stall_iterations=solver.get("stall_iterations", cls.stall_iterations),
            chord_rtol=solver.get("chord_rtol", cls.chord_rtol),
            chord_contraction=solver.get("chord_contraction", cls.chord_contraction),
        )


@dataclass
class PathResult:
    z: np.ndarray
    converged: bool
    load: float
    steps: list[dict] = field(default_factory=list)
    iterations: int = 0
    cutbacks: int = 0
    reason: str = ""
    # assemble_s: gradients at step starts and tangents; solve_s: linear solves (split in "linear");
    # line_search_s: the trial gradient (reused by the next iteration) and any backtracking energies
    timing: dict = field(default_factory=lambda: {"assemble_s": 0.0, "solve_s": 0.0, "line_search_s": 0.0})


def gradient_and_tangent(problem):
    """``(gradient, tangent)`` of a problem: its own, or both taken from ``assemble``."""
    if hasattr(problem, "tangent"):
        return problem.gradient, problem.tangent
    return (lambda z, load: problem.assemble(z, load)[:2]), (lambda z, load: problem.assemble(z, load)[2])


def line_search(problem, gradient, z: np.ndarray, p: np.ndarray, load: float, Pi: float, slope: float):
    """Backtracking (Armijo) along ``p``: the first ``alpha = 1, 1/2, 1/4, ...`` with
    ``Pi(z + alpha p) <= Pi(z) + 1e-4 alpha r.p`` (and finite); ``(alpha, Pi_new, r_new)``, ``r_new`` the
    gradient when the full step was accepted (it comes with its energy), else None; ``(None, None, None)``
    when no ``alpha >= 1e-8`` is admissible."""
    alpha = 1.0
    Pi_new, r_new = gradient(z + p, load)
    while not (np.isfinite(Pi_new) and Pi_new <= Pi + 1e-4 * alpha * slope + 1e-12 * abs(Pi)):
        alpha *= 0.5
        if alpha < 1e-8:
            return None, None, None
        Pi_new, r_new = problem.energy(z + alpha * p, load), None
    return alpha, Pi_new, r_new


def newton(problem, z: np.ndarray, load: float, s: NewtonSettings, timing: dict, solver):
    """Solve one load step from ``z``; returns ``(converged, z, iterations, residual, reason)``.

    Each iteration: the tangent ``K`` at ``z``, ``p = -K^-1 r``, then the line
    search ``z + alpha p``.  The full step's energy comes with its gradient, so an
    accepted full step (the usual case) hands the next iteration its residual
    and costs no separate energy evaluation.  A chord iteration (``|r| <=
    chord_rtol * force_scale``, and the previous chord step, if the last was one,
    shrank ``|r|`` by ``chord_contraction``) takes ``p = -K_last^-1 r`` with the
    step's last factorised tangent: it converges linearly, at a rate of the
    tangent's change since, which this close to the solution is small.  A chord
    direction that does not descend, or whose line search finds no admissible
    step, is dropped and the iteration taken again with a new tangent.
    ``iterations`` and ``max_iter`` count both kinds.
    """
    gradient, tangent = gradient_and_tangent(problem)
    reuse = getattr(solver, "resolve", None) if s.chord_rtol > 0 else None
    scale = problem.force_scale
    t0 = time.perf_counter()
    Pi, r = gradient(z, load)
    timing["assemble_s"] += time.perf_counter() - t0
    stalled = 0  # iterations in a row whose accepted step was shorter than stall_step
    it = 0
    factored = False  # a tangent of this step has been factorised
    chord_from = None  # |r| before the last iteration, when it was a chord step
    fresh = False  # the last chord direction was dropped: the next iteration takes a new tangent
    while True:
        rnorm = float(np.linalg.norm(r))
        if not np.isfinite(Pi) or not np.isfinite(rnorm):
            return False, z, it, rnorm, "non-finite energy or residual"
        if rnorm <= s.rtol * scale:
            return True, z, it, rnorm, ""
        chord = (reuse is not None and factored and not fresh and rnorm <= s.chord_rtol * scale
                 and (chord_from is None or rnorm <= s.chord_contraction * chord_from))
        if it == s.max_iter:
            break
        it += 1
        t0 = time.perf_counter()
        if not chord:
            K = tangent(z, load)
        t1 = time.perf_counter()
        timing["assemble_s"] += t1 - t0
        try:
            p = reuse(-r) if chord else solver(K, -r)
        except MemoryError:
            raise
        except Exception as e:  # a singular or broken tangent (SuperLU, PARDISO): a failed step, not a crash
            timing["solve_s"] += time.perf_counter() - t1
            return False, z, it, rnorm, f"linear solve failed ({type(e).__name__}: {e})"
        t2 = time.perf_counter()
        timing["solve_s"] += t2 - t1
        chord_from = rnorm if chord else None
        factored, fresh = factored or not chord, False
        slope = float(r @ p) if np.all(np.isfinite(p)) else np.nan
        if not slope < 0.0:
            if chord:
                fresh = True
                continue
            return False, z, it, rnorm, ("linear solve failed" if np.isnan(slope) else
                                         "tangent not positive definite along the Newton direction")
        alpha, Pi_new, r_new = line_search(problem, gradient, z, p, load, Pi, slope)
        if alpha is None:
            timing["line_search_s"] += time.perf_counter() - t2
            if chord:
                fresh = True
                continue
            return False, z, it, rnorm, "line search found no admissible descent"
        z = z + alpha * p
        log.info("  load %.4f iteration %d%s: |r| = %.2e, step %.3g", load, it, " (chord)" if chord else "", rnorm, alpha)
        stalled = stalled + 1 if alpha < s.stall_step else 0
        if s.stall_iterations and stalled >= s.stall_iterations:
            timing["line_search_s"] += time.perf_counter() - t2
            return False, z, it, rnorm, (f"line search stalled (steps below {s.stall_step:g} for "
                                         f"{s.stall_iterations} iterations)")
        if r_new is None:
            Pi, r = gradient(z, load)
        else:
            Pi, r = Pi_new, r_new
        timing["line_search_s"] += time.perf_counter() - t2
    return False, z, it, rnorm, f"no convergence in {s.max_iter} iterations"


def load_stops(stops) -> np.ndarray:
    """The sorted load factors of ``stops`` in ``(0, 1]``, with the full load 1 always among them."""
    out = np.unique(np.append(np.asarray(stops, dtype=float), 1.0))
    if out[0] <= 0.0 or out[-1] > 1.0:
        raise ValueError(f"load stops {list(stops)}: each must be in (0, 1]")
    return out


def solve_path(problem, z0: np.ndarray, s: NewtonSettings, describe=None, stops=()) -> PathResult:
    """Ramp the load factor from 0 to 1 through the load factors ``stops``; ``describe(z)`` gives the
    quantities logged per step."""
    z, lam, dlam = z0.copy(), 0.0, 1.0 / s.load_steps
    marks = load_stops(stops)
    prev: tuple[float, np.ndarray] | None = None
    out = PathResult(z=z, converged=False, load=0.0)
    solver = linsolve.DirectSolver(s.linear_solver)
    while lam < 1.0 - 1e-12:
        stop = marks[marks > lam + 1e-12][0]
        target = min(stop, lam + dlam)
        at_stop = target >= stop - 1e-12
        target = stop if at_stop else target
        starts = [z]
        if prev is not None:
            guess = z + (z - prev[1]) * (target - lam) / (lam - prev[0])
            if np.isfinite(problem.energy(guess, target)):
                starts.insert(0, guess)
        step_settings = s if at_stop else replace(s, rtol=max(s.rtol, s.path_rtol))
        for start in starts:
            ok, z_new, its, res, reason = newton(problem, start, target, step_settings, out.timing, solver)
            out.iterations += its
            if ok:
                break
        if ok:
            prev, z, lam = (lam, z), z_new, target
            step = {"load": lam, "iterations": its, "residual": res, "stop": bool(at_stop)}
            if describe is not None:
                step.update(describe(z))
            out.steps.append(step)
            log.info("load %.4f converged in %d iterations, |r| = %.2e %s", lam, its, res,
                     " ".join(f"{k}={v:.5g}" for k, v in step.items() if k not in ("load", "iterations", "residual", "stop")))
            if its <= 4:
                dlam = min(2.0 * dlam, 1.0)
            elif its <= 8:
                dlam = min(1.5 * dlam, 1.0)
        else:
            out.cutbacks += 1
            dlam = 0.5 * (target - lam)  # half the increment tried (a stop or the full load may have cut dlam short)
            log.info("load %.4f failed (%s); cut back to increment %.3g", target, reason, dlam)
            if dlam < s.min_increment or out.cutbacks > s.max_cutbacks:
                out.z, out.load, out.reason = z, lam, f"{reason} at load {target:.4f} after {out.cutbacks} cut-backs"
                out.timing["linear"] = dict(solver.timing)
                return out
    out.z, out.load, out.converged = z, lam, True
    out.timing["linear"] = dict(solver.timing)
    return out
