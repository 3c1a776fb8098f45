r"""Inverse design of kirigami inflatables (Eqs. 1-6 of Jin et al. 2020).

**Axisymmetric profile** ``A`` (Eqs. 1-3).  Row ``i`` (``i = 0`` at the base)
has height ``H^i`` and hinge ``delta1^i``; its strains come from the cell
table, ``eps^i = eps(H^i/L, delta1^i/L)``.  Inflated, the row sits at

.. math::

    r^i = R (1 + \varepsilon_\varphi^i), \qquad
    z^i = \tfrac12 H^i (1 + \varepsilon_z^i) + \sum_{j<i} H^j (1 + \varepsilon_z^j),

``R = n_phi L / 2 pi``, and the design minimises

.. math::

    f_A = |z^\mathrm{top} - H_A| + \sum_i d\big[(r^i, z^i), A\big],
    \qquad z^\mathrm{top} = \sum_i H^i (1 + \varepsilon_z^i),

``d`` the distance to the closest point of the target polyline, ``H_A`` its
height.

**Planar path** ``P`` (Eqs. 4-6).  Every row is a ring of ``H/L = 0.5`` with
one stiff cell at angle ``phi^i`` (0 or pi) and ``n_phi - 1`` cells of hinge
``delta1^i``; the ring bends by ``dtheta(delta1^i)`` towards its stiff cell.
The design variable is the signed turning ``beta^i = cos(phi^i) dtheta^i`` in
``[-dtheta_max, dtheta_max]``; ``delta1^i`` follows by inverting the monotone
ring curve (:meth:`kirigami.tables.RingTable.row`) and ``phi^i = 0`` for
``beta^i >= 0`` (bending towards ``+x``), ``pi`` otherwise.  With
``h^i = H (1 + eps_z^i)`` (ring table),

.. math::

    \theta^j = \tfrac12 \beta^j + \sum_{k<j} \beta^k, \qquad
    x^i = \sum_{j\le i} h^j \sin\theta^j, \qquad
    z^i = \sum_{j\le i} h^j \cos\theta^j,

so ``(x^i, z^i)`` is the centre of row ``i``'s top plane, reached along the
chord of row ``i`` at its mid-height direction; the design minimises

.. math::

    f_P = \Big|\sum_i h^i - L_P\Big| + \sum_i d\big[(x^i, z^i), P\big].

(The equations are those of DESIGN.md section 6; the paper's full text was
not at hand to cross-check the indices of Eqs. 5-6.)

**Optimisers**, all on the same objective of normalised variables
``u in [0, 1]^n`` (``H`` and ``delta1`` of a row differ by two orders of
magnitude in mm, so every optimiser sees them scaled to their bounds):

* ``nelder-mead``: the paper's, :func:`scipy.optimize.minimize` with bounds;
  the baseline.
* ``lbfgsb-multistart``: L-BFGS-B from the same start plus seeded random
  starts, with a forward-difference gradient evaluated as one vectorised batch.
* ``differential-evolution``: seeded, vectorised over the population, then
  polished by the L-BFGS-B above.

The kept design is the one of lowest objective.  A row that lands where the
tables have no converged data costs :data:`PENALTY` mm, so every optimiser
stays out (and a final design there is refused).
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import shapely
from scipy.optimize import differential_evolution, minimize

from kirigami.geometry.sheet import Sheet
from kirigami.files import write_csv, write_json
from kirigami.inputs.tables import CellTable, RingTable, file_digest, load_cell_table, load_ring_table
from kirigami.inputs.targets import Target, load_target

log = logging.getLogger("kirigami")

KINDS = ("axisymmetric", "path")
METHODS = ("nelder-mead", "lbfgsb-multistart", "differential-evolution")
#: objective (mm) charged per row that falls where the tables have no converged data
PENALTY = 1.0e6
DEFAULT_OPTIMISERS = {
    "methods": list(METHODS),
    "seed": 1,
    "nelder_mead_maxiter": 20000,
    "lbfgsb_starts": 8,
    "lbfgsb_maxiter": 2000,
    "de_maxiter": 300,
    "de_popsize": 10,
    "log_every": 500,
}


class DesignError(ValueError):
    """An impossible design request (rows, cells, kind, tables); the message says which."""


# --------------------------------------------------------------------------- geometry of Eqs. 2-3, 5-6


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
    """The polyline without its (to ``tol`` mm) collinear vertices: the same distances, fewer segments."""
    line = shapely.simplify(shapely.LineString(polyline), tol, preserve_topology=False)
    return np.asarray(line.coords, dtype=float)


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


# --------------------------------------------------------------------------- the two problems


class _Problem:
    """An objective ``f(u)`` on ``u in [0, 1]^n_var`` (vectorised: ``u`` may be ``(k, n_var)``)."""

    kind = ""
    n_var = 0
    polyline: np.ndarray
    target_size = 0.0

    def _rows(self, u):  # -> points (..., n, 2), total (...), invalid rows (...)
        raise NotImplementedError

    def objective(self, u, smoothing: float = 0.0) -> np.ndarray | float:
        """Eq. 1 or Eq. 4: ``|size - target size| + sum_i d_i`` (mm).

        ``smoothing = s > 0`` replaces each ``|a|`` (the size error and every
        distance) by ``sqrt(a^2 + s^2) - s``, a smooth function within ``s`` of
        it, for the continuation of the gradient optimiser; 0 is the objective.
        """
        u = np.asarray(u, dtype=float)
        pts, total, n_bad = self._rows(np.clip(u, 0.0, 1.0))
        with np.errstate(invalid="ignore"):
            d2 = polyline_distance(np.nan_to_num(pts), self.polyline, squared=True)
            if smoothing > 0:
                s2 = smoothing**2
                f = (np.sqrt((total - self.target_size) ** 2 + s2) + np.sqrt(d2 + s2).sum(axis=-1)
                     - smoothing * (1 + d2.shape[-1]))
            else:
                f = np.abs(total - self.target_size) + np.sqrt(d2).sum(axis=-1)
        f = np.where(n_bad > 0, PENALTY * (1.0 + n_bad), f)
        return float(f) if f.ndim == 0 else f

    def terms(self, u) -> dict[str, float]:
        """The two parts of the objective and the largest row distance, mm."""
        pts, total, n_bad = self._rows(np.clip(np.asarray(u, dtype=float), 0.0, 1.0))
        dist = polyline_distance(pts, self.polyline)
        return {"size_error_mm": float(abs(total - self.target_size)), "distance_sum_mm": float(dist.sum()),
                "distance_max_mm": float(dist.max()), "distance_mean_mm": float(dist.mean()),
                "invalid_rows": int(n_bad)}


class AxisymmetricProblem(_Problem):
    """Eq. 1: rows ``(H^i, delta1^i)`` whose inflated radii and heights follow the profile."""

    kind = "axisymmetric"

    def __init__(self, target: Target, cells: CellTable, n_rows: int, n_phi: int, L: float):
        if target.kind != "axisymmetric":
            raise DesignError(f"an axisymmetric design needs an axisymmetric (r, z) target, not {target.kind}")
        self.target, self.cells, self.n_rows, self.n_phi, self.L = target, cells, int(n_rows), int(n_phi), float(L)
        self.R = n_phi * L / (2.0 * np.pi)
        (h0, h1), (d0, d1) = cells.bounds
        n = self.n_rows
        self.lo = np.r_[np.full(n, h0), np.full(n, d0)]
        self.hi = np.r_[np.full(n, h1), np.full(n, d1)]
        self.n_var = 2 * n
        self.polyline = simplified(target.points)
        self.target_size = target.height

    def decode(self, u):
        """``(H/L, delta1/L)`` per row of the normalised ``u``."""
        v = self.lo + np.asarray(u, dtype=float) * (self.hi - self.lo)
        return v[..., : self.n_rows], v[..., self.n_rows:]

    def encode(self, H_over_L, delta1_over_L) -> np.ndarray:
        v = np.concatenate([np.asarray(H_over_L, float), np.asarray(delta1_over_L, float)], axis=-1)
        return (v - self.lo) / (self.hi - self.lo)

    def predict(self, u) -> dict[str, np.ndarray]:
        Hl, d = self.decode(u)
        eps_z, eps_phi = self.cells.strains(Hl, d)
        r, z, z_top = axisymmetric_rows(Hl * self.L, eps_z, eps_phi, self.R)
        return {"H_over_L": Hl, "delta1_over_L": d, "H_mm": Hl * self.L, "eps_z": eps_z, "eps_phi": eps_phi,
                "h_mm": Hl * self.L * (1 + eps_z), "r_mm": r, "z_mm": z, "z_top_mm": z_top}

    def _rows(self, u):
        p = self.predict(u)
        bad = np.isnan(p["eps_z"]) | np.isnan(p["eps_phi"])
        return np.stack([p["r_mm"], p["z_mm"]], axis=-1), p["z_top_mm"], bad.sum(axis=-1)

    def profile(self, u) -> np.ndarray:
        """The predicted profile polyline ``(r^0, 0), (r^i, z^i)..., (r^{n-1}, z_top)``."""
        p = self.predict(u)
        return np.column_stack([np.r_[p["r_mm"][0], p["r_mm"], p["r_mm"][-1]], np.r_[0.0, p["z_mm"], p["z_top_mm"]]])

    def shape_mismatch(self, u) -> float:
        """How far the predicted profile is from the target's, mm: the mean of (the mean distance of the
        target's points to the predicted profile) and (of the predicted profile's points to the target).

        Unlike the objective, which only asks each row's point to lie on the target, this sees a
        profile too coarse to follow the target (few rows) and one that overshoots its height.
        """
        pred = self.profile(u)
        return 0.5 * float(polyline_distance(self.target.points, pred).mean()
                           + polyline_distance(pred, self.target.points).mean())

    def initial_guess(self) -> np.ndarray:
        """Equal rows, mid-range ``delta1``, ``H`` chosen so that their height matches ``H_A``."""
        s = np.linspace(0.0, 1.0, 201)
        u = np.concatenate([np.repeat(s[:, None], self.n_rows, 1), np.full((s.size, self.n_rows), 0.5)], axis=1)
        p = self.predict(u)
        miss = np.abs(p["z_top_mm"] - self.target_size)
        miss[~np.isfinite(miss)] = np.inf
        return u[int(np.argmin(miss))]


class PathProblem(_Problem):
    """Eq. 4: rows of ``H/L = ring.H_over_L``, one stiff cell each, signed turning ``beta^i``."""

    kind = "path"

    def __init__(self, target: Target, ring: RingTable, n_rows: int, n_phi: int, L: float,
                 cells: CellTable | None = None):
        if target.kind != "path":
            raise DesignError(f"a path design needs a planar (x, z) path target, not {target.kind}")
        self.target, self.ring, self.n_rows, self.n_phi, self.L = target, ring, int(n_rows), int(n_phi), float(L)
        self.cells = cells
        self.R = n_phi * L / (2.0 * np.pi)
        self.H = ring.H_over_L * L
        self.beta_max = ring.dtheta_max
        self.n_var = self.n_rows
        self.lo = np.full(self.n_rows, -self.beta_max)
        self.hi = np.full(self.n_rows, self.beta_max)
        self.polyline = simplified(target.points)
        self.target_size = target.length

    def decode(self, u) -> np.ndarray:
        """``beta`` per row of the normalised ``u``."""
        return (2.0 * np.asarray(u, dtype=float) - 1.0) * self.beta_max

    def encode(self, beta) -> np.ndarray:
        return (np.asarray(beta, dtype=float) / self.beta_max + 1.0) / 2.0

    def predict(self, u) -> dict[str, np.ndarray]:
        beta = self.decode(u)
        d, eps_z = self.ring.row(np.abs(beta))
        h = self.H * (1.0 + eps_z)
        x, z, theta = path_rows(h, beta)
        out = {"beta_rad": beta, "delta1_over_L": d, "phi_rad": np.where(beta < 0, np.pi, 0.0), "eps_z": eps_z,
               "h_mm": h, "theta_rad": theta, "x_mm": x, "z_mm": z, "length_mm": h.sum(axis=-1)}
        if self.cells is not None:
            _, eps_phi = self.cells.strains(np.full_like(d, self.ring.H_over_L), d)
            out["eps_phi"] = eps_phi
            out["radius_mm"] = self.R * (1.0 + eps_phi)
        return out

    def _rows(self, u):
        p = self.predict(u)
        return np.stack([p["x_mm"], p["z_mm"]], axis=-1), p["length_mm"], np.isnan(p["eps_z"]).sum(axis=-1)

    def initial_guess(self) -> np.ndarray:
        """A straight balloon: the smallest turning the ring table allows (0 when ``d`` reaches the stiff value)."""
        return np.full(self.n_rows, self.encode(self.ring.dtheta_min))


# --------------------------------------------------------------------------- optimisers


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

    def __init__(self, problem: _Problem, name: str, log_every: int):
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


def _lbfgsb(counter: _Counter, u0: np.ndarray, maxiter: int, smoothing=SMOOTHING):
    """L-BFGS-B through the smoothing stages, each from the last; returns ``(u, f, message)`` of the
    best point of any stage on the objective (smoothing 0)."""
    n = u0.size
    u, best_u, best_f, msg = u0, u0, counter(u0), "start"
    for s in smoothing:
        res = minimize(counter.value_and_grad, u, args=(s,), jac=True, method="L-BFGS-B",
                       bounds=[(0.0, 1.0)] * n, callback=_callback(counter),
                       options={"maxiter": int(maxiter), "ftol": 1e-12, "gtol": 1e-10})
        u = np.clip(res.x, 0.0, 1.0)
        f = counter(u)
        if f <= best_f:
            best_u, best_f, msg = u, f, f"smoothing {s:g} mm: {res.message}"
    return best_u, float(best_f), msg


def run_nelder_mead(problem: _Problem, settings: dict) -> Run:
    """The paper's optimiser: bounded Nelder-Mead from :meth:`initial_guess`."""
    c = _Counter(problem, "nelder-mead", settings["log_every"])
    t0 = time.perf_counter()
    u0 = problem.initial_guess()
    res = minimize(c, u0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * problem.n_var, callback=_callback(c),
                   options={"maxiter": int(settings["nelder_mead_maxiter"]),
                            "maxfev": 4 * int(settings["nelder_mead_maxiter"]), "xatol": 1e-8, "fatol": 1e-10})
    return Run("nelder-mead", np.clip(res.x, 0, 1), float(problem.objective(res.x)), c.evaluations, c.iterations,
               time.perf_counter() - t0, str(res.message))


def run_lbfgsb_multistart(problem: _Problem, settings: dict) -> Run:
    """L-BFGS-B from :meth:`initial_guess` and ``lbfgsb_starts - 1`` seeded uniform random starts."""
    c = _Counter(problem, "lbfgsb-multistart", settings["log_every"])
    t0 = time.perf_counter()
    rng = np.random.default_rng(int(settings["seed"]))
    k = max(1, int(settings["lbfgsb_starts"]))
    starts = np.vstack([problem.initial_guess()[None, :], rng.uniform(size=(k - 1, problem.n_var))])
    best = None
    for s, u0 in enumerate(starts):
        u, f, msg = _lbfgsb(c, u0, settings["lbfgsb_maxiter"])
        log.info("lbfgsb-multistart: start %d/%d -> objective %.6g mm (%s)", s + 1, k, f, msg)
        if best is None or f < best[1]:
            best = (u, f, msg)
    return Run("lbfgsb-multistart", best[0], best[1], c.evaluations, c.iterations, time.perf_counter() - t0,
               f"best of {k} starts: {best[2]}")


#: the polish of differential evolution starts near a minimum: finer smoothing only
POLISH_SMOOTHING = (0.01, 1e-3, 1e-4, 0.0)


def run_differential_evolution(problem: _Problem, settings: dict) -> Run:
    """Seeded differential evolution (vectorised over the population), polished by L-BFGS-B."""
    c = _Counter(problem, "differential-evolution", settings["log_every"])
    t0 = time.perf_counter()
    res = differential_evolution(
        lambda U: c(U.T), [(0.0, 1.0)] * problem.n_var, seed=int(settings["seed"]),
        maxiter=int(settings["de_maxiter"]), popsize=int(settings["de_popsize"]), tol=1e-10, atol=0.0,
        init="latinhypercube", x0=problem.initial_guess(), polish=False, vectorized=True, updating="deferred",
        callback=_callback(c))
    u, f, msg = _lbfgsb(c, np.clip(res.x, 0, 1), settings["lbfgsb_maxiter"], POLISH_SMOOTHING)
    return Run("differential-evolution", u, f, c.evaluations, c.iterations, time.perf_counter() - t0,
               f"{res.message}; polish: {msg}")


@contextlib.contextmanager
def single_blas_thread():
    """Run OpenBLAS on one thread inside the block (restored after).

    L-BFGS-B calls BLAS on matrices of a few dozen entries; with OpenBLAS's
    threads on a loaded machine (the FE jobs) each call waits milliseconds for
    them (19x slower measured).  The loaded OpenBLAS libraries are found in
    ``/proc/self/maps`` and set through their ``openblas_set_num_threads``
    (what threadpoolctl does); elsewhere this does nothing.
    """
    saved = []
    try:
        with open("/proc/self/maps") as f:
            paths = sorted({ln.split()[-1] for ln in f if "openblas" in ln.lower() and ln.split()[-1].startswith("/")})
    except OSError:
        paths = []
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for prefix in ("", "scipy_"):
            for suffix in ("", "64_"):
                get = getattr(lib, f"{prefix}openblas_get_num_threads{suffix}", None)
                put = getattr(lib, f"{prefix}openblas_set_num_threads{suffix}", None)
                if get is not None and put is not None:
                    saved.append((put, int(get())))
                    put(1)
    try:
        yield
    finally:
        for put, n in saved:
            put(n)


RUNNERS = {"nelder-mead": run_nelder_mead, "lbfgsb-multistart": run_lbfgsb_multistart,
           "differential-evolution": run_differential_evolution}


def optimise(problem: _Problem, settings: dict | None = None) -> dict[str, Run]:
    """Run every optimiser of ``settings['methods']`` on ``problem``; ``{name: Run}``."""
    s = {**DEFAULT_OPTIMISERS, **(settings or {})}
    runs = {}
    for name in s["methods"]:
        if name not in RUNNERS:
            raise DesignError(f"unknown optimiser {name!r}; known: {', '.join(RUNNERS)}")
        log.info("%s: %d variables, %s design of %d rows", name, problem.n_var, problem.kind, problem.n_rows)
        with single_blas_thread():
            run = RUNNERS[name](problem, s)
        log.info("%s: objective %.6g mm, %d evaluations, %d iterations, %.2f s (%s)", name, run.objective,
                 run.evaluations, run.iterations, run.wall_time_s, run.message)
        runs[name] = run
    return runs


def best_run(runs: dict[str, Run]) -> Run:
    return min(runs.values(), key=lambda r: r.objective)


# --------------------------------------------------------------------------- a design and its outputs


@dataclass
class Design:
    """The optimised design of ``name``: the problem, every optimiser's run, the kept one."""

    name: str
    problem: _Problem
    runs: dict[str, Run]
    best: str = field(init=False)

    def __post_init__(self) -> None:
        self.best = best_run(self.runs).name

    @property
    def kind(self) -> str:
        return self.problem.kind

    @property
    def u(self) -> np.ndarray:
        return self.runs[self.best].u

    @property
    def prediction(self) -> dict[str, np.ndarray]:
        return self.problem.predict(self.u)

    def rows(self) -> pd.DataFrame:
        """One line per kirigami row (row 0 at the base), as the paper's Tables S1-S4."""
        p = self.prediction
        n = self.problem.n_rows
        if self.kind == "axisymmetric":
            cols = {"index": np.arange(n), "H_mm": p["H_mm"], "H_over_L": p["H_over_L"],
                    "delta1_over_L": p["delta1_over_L"], "eps_z": p["eps_z"], "eps_phi": p["eps_phi"],
                    "h_mm": p["h_mm"], "r_mm": p["r_mm"], "z_mm": p["z_mm"]}
        else:
            ring = self.problem.ring
            cols = {"index": np.arange(n), "H_mm": np.full(n, self.problem.H), "H_over_L": np.full(n, ring.H_over_L),
                    "delta1_over_L": p["delta1_over_L"], "phi_rad": p["phi_rad"],
                    "stiff_column": self.stiff_columns(), "beta_rad": p["beta_rad"], "eps_z": p["eps_z"],
                    "h_mm": p["h_mm"], "theta_rad": p["theta_rad"], "x_mm": p["x_mm"], "z_mm": p["z_mm"]}
            if "radius_mm" in p:
                cols["radius_mm"] = p["radius_mm"]
        return pd.DataFrame(cols)

    def stiff_columns(self) -> np.ndarray:
        """Column of each row's stiff cell: 0 for ``phi = 0``, ``n_phi // 2`` for ``phi = pi``."""
        return np.where(self.prediction["phi_rad"] > 0, self.problem.n_phi // 2, 0)

    def sheet(self, geometry: dict, stiff_delta1_over_L: float | None = None) -> Sheet:
        """The flat kirigami sheet: ``n_phi`` cells around, each row its ``H`` and ``delta1``."""
        L = geometry["L_mm"]
        p = self.prediction
        n, m = self.problem.n_rows, self.problem.n_phi
        d1 = np.repeat(p["delta1_over_L"][:, None] * L, m, axis=1)
        if self.kind == "axisymmetric":
            H = p["H_mm"]
        else:
            H = np.full(n, self.problem.H)
            d1[np.arange(n), self.stiff_columns()] = stiff_delta1_over_L * L
        return Sheet(L=L, b=geometry["slit_width_mm"], delta2=geometry["delta2_over_L"] * L, H=H, delta1=d1)


def _check_request(kind: str, n_rows: int, n_phi: int, cfg: dict) -> None:
    if kind not in KINDS:
        raise DesignError(f"design kind {kind!r} is not one of {', '.join(KINDS)}")
    if int(n_rows) != n_rows or n_rows < 1:
        raise DesignError(f"rows = {n_rows}: a design needs at least one row (an integer)")
    if int(n_phi) != n_phi or n_phi < 3:
        raise DesignError(f"n_phi = {n_phi}: a balloon needs at least 3 cells around (an integer)")
    if kind == "path" and n_phi != cfg["ring"]["n_cells"]:
        raise DesignError(f"n_phi = {n_phi}: a path design bends with the ring table, computed for a ring of "
                          f"ring.n_cells = {cfg['ring']['n_cells']} cells; use that n_phi or recompute the ring")


def build_design(name: str, target: Target, kind: str, n_rows: int, n_phi: int, cfg: dict,
                 cells: CellTable | None, ring: RingTable | None) -> Design:
    """Set up the problem of ``kind`` and run the configured optimisers on it."""
    _check_request(kind, n_rows, n_phi, cfg)
    L = cfg["geometry"]["L_mm"]
    if kind == "axisymmetric":
        if cells is None:
            raise DesignError("an axisymmetric design needs the cell table (cell_strains.csv)")
        problem = AxisymmetricProblem(target, cells, n_rows, n_phi, L)
    else:
        if ring is None:
            raise DesignError("a path design needs the ring table (ring.csv)")
        problem = PathProblem(target, ring, n_rows, n_phi, L, cells)
        turn = target.max_curvature() * problem.H * (1 + float(np.nanmax(ring.eps_z[ring.converged])))
        if turn > ring.dtheta_max:
            log.warning("design %s: the target turns up to %.4g rad per row of the longest height, more than the "
                        "ring can bend (dtheta_max = %.4g rad): its tightest curve cannot be followed", name, turn,
                        ring.dtheta_max)
    settings = {**DEFAULT_OPTIMISERS, **cfg.get("designs", {}).get("optimisers", {})}
    log.info("design %s: %s target %s, %d rows x %d cells, R = %.4g mm", name, kind, target.source, n_rows, n_phi,
             problem.R)
    design = Design(name, problem, optimise(problem, settings))
    bad = problem.terms(design.u)["invalid_rows"]
    if bad:
        raise DesignError(f"design {name}: even the best optimiser ({design.best}) leaves {bad} row(s) where the "
                          "tables have no converged data; see the excluded points in the log")
    return design


def _table_record(path, table) -> dict:
    rec = {"path": str(path), "sha256": file_digest(path)}
    rec["excluded_points"] = [list(p) if isinstance(p, tuple) else p for p in table.failed_points]
    return rec


def summary(design: Design, cfg: dict, target: Target, tables: dict[str, tuple]) -> dict:
    """The summary.json record of a design."""
    prob = design.problem
    settings = {**DEFAULT_OPTIMISERS, **cfg.get("designs", {}).get("optimisers", {})}
    Pbar = cfg["load"]["Pbar_N_per_mm"]
    out = {
        "name": design.name, "kind": design.kind, "n_rows": prob.n_rows, "n_phi": prob.n_phi,
        "R_mm": prob.R, "Pbar_N_per_mm": Pbar, "P_kPa": 1000.0 * Pbar / prob.R,
        "target": {"path": target.source, "sha256": file_digest(target.source),
                   ("height_mm" if design.kind == "axisymmetric" else "length_mm"): prob.target_size},
        "objectives": {k: r.objective for k, r in design.runs.items()},
        "evaluations": {k: r.evaluations for k, r in design.runs.items()},
        "iterations": {k: r.iterations for k, r in design.runs.items()},
        "wall_time_s": {k: r.wall_time_s for k, r in design.runs.items()},
        "messages": {k: r.message for k, r in design.runs.items()},
        "best": design.best, "objective": design.runs[design.best].objective,
        "objective_terms": prob.terms(design.u),
        "optimiser_settings": settings,
        "tables": {k: _table_record(p, t) for k, (p, t) in tables.items()},
        "variables": "u in [0, 1]^n scaled to the bounds",
    }
    if design.kind == "axisymmetric":
        out["shape_mismatch_mm"] = prob.shape_mismatch(design.u)
        (h0, h1), (d0, d1) = prob.cells.bounds
        out["bounds"] = {"H_over_L": [h0, h1], "delta1_over_L": [d0, d1]}
    else:
        out["bounds"] = {"beta_rad": [-prob.beta_max, prob.beta_max]}
        out["dtheta_max_rad"] = prob.beta_max
        out["target"]["max_curvature_per_mm"] = target.max_curvature()
        h_max = prob.H * (1 + float(np.nanmax(prob.ring.eps_z[prob.ring.converged])))
        out["target"]["max_turn_per_row_rad"] = target.max_curvature() * h_max
        out["ring_H_over_L"] = prob.ring.H_over_L
        out["stiff_delta1_over_L"] = cfg["ring"]["stiff_delta1_over_L"]
    return out


def reach_warnings(kind: str, target: Target, rows: int, n_phi: int, cfg: dict, cells: CellTable | None,
                   ring: RingTable | None) -> list[str]:
    """Can the tables reach ``target`` at all (:func:`targets.check_reach`)?  Warnings, or a refusal.

    Axisymmetric: radii ``R (1 + eps_phi)`` over the converged cell table and heights
    ``rows x H (1 + eps_z)``; path: lengths ``rows x H_ring (1 + eps_z)`` over the converged ring
    table.  Raises :class:`~kirigami.targets.TargetError` for a target entirely out of reach.
    """
    from kirigami.inputs.targets import check_reach

    L = cfg["geometry"]["L_mm"]
    if kind == "axisymmetric":
        ok = cells.converged
        R = n_phi * L / (2 * np.pi)
        ep = cells.eps_phi[ok]
        h = (cells.H_over_L[:, None] * L * (1 + cells.eps_z))[ok]
        return check_reach(target, radius=(R * (1 + ep.min()), R * (1 + ep.max())),
                           size=(rows * h.min(), rows * h.max()), R=R, L=L)
    h = ring.H_over_L * L * (1 + ring.eps_z[ring.converged])
    return check_reach(target, size=(rows * float(np.min(h)), rows * float(np.max(h))))


def run_design(name: str, target_path: str | Path, kind: str, n_rows: int, n_phi: int, cfg: dict,
               design_dir: str | Path, figure_stem: str | Path, cell_table: str | Path | None = None,
               ring_table: str | Path | None = None, summary_name: str = "summary.json") -> Design:
    """Design ``name`` and write ``design.csv``, ``summary.json``, ``cut_pattern.svg``, ``shape.vtp``
    into ``design_dir`` and the figure ``figure_stem.png/.pdf``.  The workflow and the CLI both call this
    (the workflow names the summary ``design_summary.json``: its ``summary.json`` adds the column check).
    """
    from kirigami.geometry import cut_file as pattern
    from kirigami.design import shapes as shape
    from kirigami.plots import design as fig

    _check_request(kind, n_rows, n_phi, cfg)
    target = load_target(target_path, kind)
    tables: dict[str, tuple] = {}
    cells = ring = None
    if cell_table is not None:
        cells = load_cell_table(cell_table)
        tables["cell"] = (cell_table, cells)
    if ring_table is not None and kind == "path":
        ring = load_ring_table(ring_table, cfg["ring"]["H_over_L"], cfg["ring"]["stiff_delta1_over_L"])
        tables["ring"] = (ring_table, ring)
    if (kind == "axisymmetric" and cells is not None) or (kind == "path" and ring is not None):
        for warning in reach_warnings(kind, target, n_rows, n_phi, cfg, cells, ring):
            log.warning("design %s: %s", name, warning)
    design = build_design(name, target, kind, n_rows, n_phi, cfg, cells, ring)
    design_dir = Path(design_dir)
    write_csv(design_dir / "design.csv", design.rows())
    sheet = design.sheet(cfg["geometry"], cfg["ring"]["stiff_delta1_over_L"])
    n_slits = pattern.write_svg(sheet, design_dir / "cut_pattern.svg", title=f"kirigami sheet of design {name}")
    p = design.prediction
    if kind == "axisymmetric":
        mesh = shape.axisymmetric_shape(p["r_mm"], p["z_mm"], float(p["z_top_mm"]))
    else:
        radius = p.get("radius_mm", np.full(n_rows, design.problem.R))
        mesh = shape.path_shape(p["x_mm"], p["z_mm"], radius)
    shape.save(mesh, design_dir / "shape.vtp")
    summ = summary(design, cfg, target, tables)
    summ["cut_pattern"] = {"slits": n_slits, "width_mm": sheet.width, "height_mm": sheet.height}
    write_json(design_dir / summary_name, summ)
    fig.plot_design(design, target, figure_stem)
    log.info("design %s: kept %s, objective %.6g mm; written to %s", name, design.best,
             design.runs[design.best].objective, design_dir)
    return design


# --------------------------------------------------------------------------- resolution study (Fig. S12)


def resolution_study(target_path: str | Path, cell_table: str | Path, cfg: dict, out_csv: str | Path,
                     figure_stem: str | Path) -> pd.DataFrame:
    """Jar mismatch over ``n_z x n_phi`` (the paper's Fig. S12).

    ``R = n_phi L / 2 pi`` changes with ``n_phi`` while the cells' strains do
    not, so the target is kept in units of ``R``: it is scaled by
    ``R(n_phi) / R(n_phi of the design)``, and the mismatch is reported both in
    mm and over ``R`` (the mean row distance over ``R`` is the comparable one).
    """
    from kirigami.plots import design as fig

    res = cfg["designs"]["resolution"]
    ref = cfg["designs"].get(res["design"])
    if ref is None or ref.get("kind") != "axisymmetric":
        raise DesignError(f"designs.resolution.design = {res['design']!r} must name an axisymmetric design of "
                          "the config's designs section")
    L = cfg["geometry"]["L_mm"]
    target = load_target(target_path, "axisymmetric")
    cells = load_cell_table(cell_table)
    settings = {**DEFAULT_OPTIMISERS, **cfg["designs"].get("optimisers", {}),
                **{k: v for k, v in res.items() if k in DEFAULT_OPTIMISERS}}
    R_ref = ref["n_phi"] * L / (2 * np.pi)
    lines = []
    for n_phi in res["n_phi"]:
        for n_z in res["n_z"]:
            R = n_phi * L / (2 * np.pi)
            prob = AxisymmetricProblem(target.scaled(R / R_ref), cells, n_z, n_phi, L)
            runs = optimise(prob, settings)
            best = best_run(runs)
            t = prob.terms(best.u)
            lines.append({"n_z": n_z, "n_phi": n_phi, "R_mm": R, "target_scale": R / R_ref,
                          "target_height_mm": prob.target_size, "optimiser": best.name,
                          "objective_mm": best.objective, "objective_over_R": best.objective / R,
                          "height_error_mm": t["size_error_mm"], "mean_distance_mm": t["distance_mean_mm"],
                          "mean_distance_over_R": t["distance_mean_mm"] / R,
                          "shape_mismatch_mm": prob.shape_mismatch(best.u),
                          "shape_mismatch_over_R": prob.shape_mismatch(best.u) / R,
                          "max_distance_over_R": t["distance_max_mm"] / R,
                          "evaluations": sum(r.evaluations for r in runs.values()),
                          "wall_time_s": sum(r.wall_time_s for r in runs.values())})
            log.info("resolution: n_z = %d, n_phi = %d: objective %.4g mm, shape mismatch / R = %.4g", n_z, n_phi,
                     best.objective, lines[-1]["shape_mismatch_over_R"])
    frame = pd.DataFrame(lines)
    write_csv(out_csv, frame)
    fig.plot_resolution(frame, figure_stem)
    return frame
