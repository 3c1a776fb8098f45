r"""The optimisers of the inverse design, all on the same objective of normalised variables ``u in [0, 1]^n``.

* ``nelder-mead``: the paper's, :func:`scipy.optimize.minimize` with bounds;
  the baseline.
* ``lbfgsb-multistart``: L-BFGS-B from the same start plus seeded random
  starts, with a forward-difference gradient evaluated as one vectorised batch.
* ``differential-evolution``: seeded, vectorised over the population, then
  polished by the L-BFGS-B above.

The kept design is the one of lowest objective (:func:`best_run`).  The
settings are one :class:`OptimiserSettings`, built once from the config's
``designs.optimisers`` section (and a study's overrides).  :func:`refine` is
the L-BFGS-B of the above from one given start (no multistart), for a polish
of a known optimum (the smoothness term of :mod:`kirigami.design.smoothness`,
the FE-true loop).
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass, fields

import numpy as np
from scipy.optimize import differential_evolution, minimize
from threadpoolctl import threadpool_limits

from kirigami.design.problems import DesignError, Problem

log = logging.getLogger("kirigami")

METHODS = ("nelder-mead", "lbfgsb-multistart", "differential-evolution")


@dataclass(frozen=True)
class OptimiserSettings:
    """The ``designs.optimisers`` section: which optimisers run, their seed and iteration limits."""

    methods: tuple[str, ...] = METHODS
    seed: int = 1
    nelder_mead_maxiter: int = 20000
    lbfgsb_starts: int = 8
    lbfgsb_maxiter: int = 2000
    de_maxiter: int = 300
    de_popsize: int = 10
    log_every: int = 500
    #: weights ``w`` (mm per unit^2 of ``(H/L, delta1/L)`` change) of the smoothness term tried, largest first;
    #: empty: no smoothness term (:mod:`kirigami.design.smoothness`)
    smoothness_weights: tuple[float, ...] = (10.0, 3.0, 1.0, 0.3, 0.1, 0.03)
    #: how far (mm) the regularised design's plain objective may exceed the unregularised optimum's
    smoothness_tolerance_mm: float = 0.1

    @classmethod
    def from_config(cls, section: dict | None = None, *overrides: dict | None) -> OptimiserSettings:
        """The defaults, updated by ``section`` (``designs.optimisers``) and then by each of ``overrides``
        (e.g. ``removal.optimisers``, ``designs.resolution``), whose keys that are not settings are ignored."""
        if isinstance(section, OptimiserSettings):
            section = section.as_dict()
        names = {f.name for f in fields(cls)}
        merged = dict(section or {})
        for extra in overrides:
            merged.update({k: v for k, v in (extra or {}).items() if k in names})
        unknown = sorted(set(merged) - names)
        if unknown:
            raise DesignError(f"unknown optimiser setting(s) {', '.join(unknown)}; known: {', '.join(sorted(names))}")
        if "methods" in merged:
            merged["methods"] = tuple(merged["methods"])
        if "smoothness_weights" in merged:
            merged["smoothness_weights"] = tuple(float(w) for w in merged["smoothness_weights"])
        return cls(**merged)

    def as_dict(self) -> dict:
        """The settings as plain data (``methods`` a list), as a summary records them."""
        out = asdict(self)
        out["methods"] = list(self.methods)
        out["smoothness_weights"] = list(self.smoothness_weights)
        return out


#: the settings of an empty ``designs.optimisers`` section, as plain data
DEFAULT_OPTIMISERS = OptimiserSettings().as_dict()



@dataclass
class Run:
    """One optimiser's result on a problem."""

    name: str
    u: np.ndarray
    objective: float
    evaluations: int
    iterations: int
    wall_time_s: float
    message: str = ""


class _Counter:
    """Counts objective evaluations (a batch of k points counts k) and logs progress."""

    def __init__(self, problem: Problem, name: str, log_every: int):
        self.problem, self.name, self.log_every = problem, name, max(1, int(log_every))
        self.evaluations = 0
        self.iterations = 0
        self.best = np.inf

    def __call__(self, u, smoothing: float = 0.0):
        f = self.problem.objective(u, smoothing)
        self.evaluations += int(np.size(f))
        if smoothing == 0:
            self.best = min(self.best, float(np.min(f)))
        return f

    def value_and_grad(self, u, smoothing: float = 0.0, step: float = 1e-7):
        """``f(u)`` and its forward-difference gradient (backward at the upper bound), one batch."""
        s = np.where(u + step <= 1.0, step, -step)
        U = np.vstack([u, u + np.diag(s)])
        f = self(U, smoothing)
        return float(f[0]), (f[1:] - f[0]) / s

    def step(self, *_, **__) -> None:
        self.iterations += 1
        if self.iterations % self.log_every == 0:
            log.info("%s: iteration %d, %d evaluations, best objective %.6g mm",
                     self.name, self.iterations, self.evaluations, self.best)


def _callback(counter: _Counter):
    def cb(intermediate_result):  # the name scipy looks for
        counter.step()
    return cb


#: smoothing continuation of the gradient optimiser (mm); the last stage is the objective itself
SMOOTHING = (1.0, 0.1, 0.01, 1e-3, 1e-4, 0.0)


def _lbfgsb_words(res, smoothing: float, f: float, maxiter: int) -> tuple[str, bool]:
    """scipy's L-BFGS-B status of one smoothing stage in words a user can act on, and whether it failed."""
    stage = "smoothing 0 (the objective itself)" if smoothing == 0 else f"smoothing {smoothing:g} mm"
    text = str(res.message).strip().rstrip(":").strip()
    head = text.split(":")[0].strip()
    value = f"objective {f:.3g} mm at its end"
    if not np.isfinite(f):
        return f"{stage}: FAILED, the objective is not finite ({f}); scipy: {text}", True
    if head == "CONVERGENCE":
        why = ("the projected gradient is below gtol 1e-10" if "GRADIENT" in text
               else "the objective stopped decreasing (relative change below ftol 1e-12)")
        return f"{stage}: converged, {why}; {value}", False
    if head == "ABNORMAL":
        if smoothing == 0:
            return (f"{stage}: line search stopped at a kink of |.| (the objective is not differentiable there): "
                    f"expected at the exact objective, not a failure; {value}"), False
        return (f"{stage}: line search found no further decrease (the forward-difference gradient is at "
                f"rounding level): the stage ends here, not a failure; {value}"), False
    if head == "STOP":
        if "ITERATIONS" in text:
            return (f"{stage}: not converged, stopped at the iteration limit {maxiter} (raise "
                    f"designs.optimisers.lbfgsb_maxiter to go on); {value}"), False
        if "EVALUATIONS" in text:
            return (f"{stage}: not converged, stopped at scipy's limit of objective evaluations; {value}"), False
        return f"{stage}: stopped ({text.lower()}); {value}", False
    return f"{stage}: FAILED, scipy's L-BFGS-B reports {text or 'no status'}; {value}", True


def _lbfgsb(counter: _Counter, u0: np.ndarray, maxiter: int, smoothing=SMOOTHING):
    """L-BFGS-B through the smoothing stages, each from the last; returns ``(u, f, message)`` of the
    best point of any stage on the objective (smoothing 0).  The message says, in words, how the kept
    stage ended (:func:`_lbfgsb_words`), and names any stage that failed."""
    n = u0.size
    f0 = counter(u0)
    u, best_u, best_f = u0, u0, f0
    msg = f"no stage improved on the start: kept the start point (objective {float(f0):.3g} mm)"
    failed = []
    for s in smoothing:
        res = minimize(counter.value_and_grad, u, args=(s,), jac=True, method="L-BFGS-B",
                       bounds=[(0.0, 1.0)] * n, callback=_callback(counter),
                       options={"maxiter": int(maxiter), "ftol": 1e-12, "gtol": 1e-10})
        u = np.clip(res.x, 0.0, 1.0)
        f = counter(u)
        words, bad = _lbfgsb_words(res, s, float(f), maxiter)
        log.debug("%s: L-BFGS-B stage %s", counter.name, words)
        if bad:
            failed.append(words)
        if f <= best_f:
            best_u, best_f, msg = u, f, words
    if not np.isfinite(best_f):
        msg = f"FAILED: no finite objective at any stage or the start; {msg}"
    if failed:
        msg += "; " + "; ".join(failed)
    return best_u, float(best_f), msg


def _nelder_mead_words(res, settings: OptimiserSettings) -> str:
    text = str(res.message)
    if not np.isfinite(res.fun):
        return f"FAILED: the objective is not finite ({res.fun}); scipy: {text}"
    if res.success:
        return "converged: the simplex is within xatol 1e-8 and fatol 1e-10"
    if "iterations" in text:
        return (f"not converged, stopped at the iteration limit {int(settings.nelder_mead_maxiter)} "
                "(raise designs.optimisers.nelder_mead_maxiter to go on)")
    if "function evaluations" in text:
        return (f"not converged, stopped at the evaluation limit {4 * int(settings.nelder_mead_maxiter)} "
                "(4 x designs.optimisers.nelder_mead_maxiter)")
    return f"stopped: {text}"


def _de_words(res, settings: OptimiserSettings) -> str:
    text = str(res.message)
    if res.success:
        return "the population converged"
    if "iterations" in text:
        return (f"ran its {int(settings.de_maxiter)} generations (designs.optimisers.de_maxiter) without the "
                "population converging; the polish finishes it")
    return f"stopped: {text}"


def run_nelder_mead(problem: Problem, settings: OptimiserSettings) -> Run:
    """The paper's optimiser: bounded Nelder-Mead from :meth:`initial_guess`."""
    c = _Counter(problem, "nelder-mead", settings.log_every)
    t0 = time.perf_counter()
    u0 = problem.initial_guess()
    res = minimize(c, u0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * problem.n_var, callback=_callback(c),
                   options={"maxiter": int(settings.nelder_mead_maxiter),
                            "maxfev": 4 * int(settings.nelder_mead_maxiter), "xatol": 1e-8, "fatol": 1e-10})
    return Run("nelder-mead", np.clip(res.x, 0, 1), float(problem.objective(res.x)), c.evaluations, c.iterations,
               time.perf_counter() - t0, _nelder_mead_words(res, settings))


def run_lbfgsb_multistart(problem: Problem, settings: OptimiserSettings) -> Run:
    """L-BFGS-B from :meth:`initial_guess` and ``lbfgsb_starts - 1`` seeded uniform random starts."""
    c = _Counter(problem, "lbfgsb-multistart", settings.log_every)
    t0 = time.perf_counter()
    rng = np.random.default_rng(int(settings.seed))
    k = max(1, int(settings.lbfgsb_starts))
    starts = np.vstack([problem.initial_guess()[None, :], rng.uniform(size=(k - 1, problem.n_var))])
    best = None
    for s, u0 in enumerate(starts):
        u, f, msg = _lbfgsb(c, u0, settings.lbfgsb_maxiter)
        log.info("lbfgsb-multistart: start %d/%d -> objective %.6g mm (%s)", s + 1, k, f, msg)
        if best is None or f < best[1]:
            best = (u, f, msg)
    return Run("lbfgsb-multistart", best[0], best[1], c.evaluations, c.iterations, time.perf_counter() - t0,
               f"best of {k} starts: {best[2]}")


#: the polish of differential evolution starts near a minimum: finer smoothing only
POLISH_SMOOTHING = (0.01, 1e-3, 1e-4, 0.0)


def run_differential_evolution(problem: Problem, settings: OptimiserSettings) -> Run:
    """Seeded differential evolution (vectorised over the population), polished by L-BFGS-B."""
    c = _Counter(problem, "differential-evolution", settings.log_every)
    t0 = time.perf_counter()
    res = differential_evolution(
        lambda U: c(U.T), [(0.0, 1.0)] * problem.n_var, seed=int(settings.seed),
        maxiter=int(settings.de_maxiter), popsize=int(settings.de_popsize), tol=1e-10, atol=0.0,
        init="latinhypercube", x0=problem.initial_guess(), polish=False, vectorized=True, updating="deferred",
        callback=_callback(c))
    u, f, msg = _lbfgsb(c, np.clip(res.x, 0, 1), settings.lbfgsb_maxiter, POLISH_SMOOTHING)
    return Run("differential-evolution", u, f, c.evaluations, c.iterations, time.perf_counter() - t0,
               f"{_de_words(res, settings)}; polish: {msg}")


def refine(problem: Problem, u0: np.ndarray, settings: OptimiserSettings | dict | None = None,
           name: str = "lbfgsb-refine", smoothing: tuple[float, ...] = SMOOTHING) -> Run:
    """L-BFGS-B from ``u0`` alone through the smoothing continuation (``smoothing``, mm; the last stage the
    objective itself): the best point on ``problem.objective`` of any stage, as a :class:`Run` named ``name``.

    No multistart: a polish of a known optimum, or of the last iterate of a loop.  BLAS on one thread, as in
    :func:`optimise`.
    """
    s = settings if isinstance(settings, OptimiserSettings) else OptimiserSettings.from_config(settings)
    c = _Counter(problem, name, s.log_every)
    t0 = time.perf_counter()
    with threadpool_limits(limits=1, user_api="blas"):
        u, f, msg = _lbfgsb(c, np.clip(np.asarray(u0, dtype=float), 0.0, 1.0), s.lbfgsb_maxiter, smoothing)
    return Run(name, u, f, c.evaluations, c.iterations, time.perf_counter() - t0, msg)


RUNNERS = {"nelder-mead": run_nelder_mead, "lbfgsb-multistart": run_lbfgsb_multistart,
           "differential-evolution": run_differential_evolution}


def optimise(problem: Problem, settings: OptimiserSettings | dict | None = None) -> dict[str, Run]:
    """Run every optimiser of ``settings.methods`` on ``problem``; ``{name: Run}``.

    ``settings`` may also be a plain ``designs.optimisers``-like dict (:meth:`OptimiserSettings.from_config`).
    BLAS runs on one thread meanwhile: L-BFGS-B calls it on matrices of a few dozen entries, and with
    BLAS threads on a loaded machine (the FE jobs) each call waits milliseconds for them (19x slower measured).
    """
    s = settings if isinstance(settings, OptimiserSettings) else OptimiserSettings.from_config(settings)
    runs = {}
    for name in s.methods:
        if name not in RUNNERS:
            raise DesignError(f"unknown optimiser {name!r}; known: {', '.join(RUNNERS)}")
        log.info("%s: %d variables, %s design of %d rows", name, problem.n_var, problem.kind, problem.n_rows)
        with threadpool_limits(limits=1, user_api="blas"):
            run = RUNNERS[name](problem, s)
        if np.isfinite(run.objective):
            log.info("%s: objective %.6g mm, %d evaluations, %d iterations, %.2f s (%s)", name, run.objective,
                     run.evaluations, run.iterations, run.wall_time_s, run.message)
        else:
            log.warning("%s: FAILED, no finite objective after %d evaluations, %.2f s (%s)", name,
                        run.evaluations, run.wall_time_s, run.message)
        runs[name] = run
    return runs


def best_run(runs: dict[str, Run]) -> Run:
    """The run of lowest objective."""
    return min(runs.values(), key=lambda r: r.objective)
