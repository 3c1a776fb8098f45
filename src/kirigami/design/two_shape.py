r"""One balloon, two shapes: an axisymmetric design whose profile follows target ``A`` at the pressure
``P_A`` and target ``B`` at ``P_B > P_A``.

Each row ``i`` has one ``(H^i, delta1^i)``; its strains follow its own load path, read off the
load-path tables at each pressure (:mod:`kirigami.inputs.pressure_tables`), so that

.. math::

    f(u) = f_A\big(u;\ \varepsilon(\cdot, P_A)\big) + f_B\big(u;\ \varepsilon(\cdot, P_B)\big),

the sum of the two one-shape objectives of Eq. 1 (:class:`~kirigami.design.problems.AxisymmetricProblem`),
each on its own target with the tables at its own pressure.  ``2 n`` variables now meet ``2 (n + 1)``
conditions, so unlike Eq. 1 alone there is no flat valley to regularise.  What a row can do is bounded by
the spread of the load paths: rows that inflate alike at ``P_A`` can differ at ``P_B`` only as much as the
tables' ``eps(P_B)`` differ among the cells of one ``eps(P_A)`` (:func:`load_path_spread`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd

from kirigami.design.optimisers import OptimiserSettings, Run, best_run, optimise
from kirigami.design.problems import AxisymmetricProblem, DesignError, Problem
from kirigami.inputs.tables import CellTable

STATES = ("A", "B")


class TwoShapeProblem(Problem):
    """``f_A + f_B`` on the shared rows ``u`` of two :class:`AxisymmetricProblem` (same rows, cells, grid)."""

    kind = "axisymmetric"

    def __init__(self, a: AxisymmetricProblem, b: AxisymmetricProblem):
        if (a.n_rows, a.n_phi, a.L) != (b.n_rows, b.n_phi, b.L):
            raise DesignError(f"the two states need the same rows and cells: ({a.n_rows}, {a.n_phi}) against "
                              f"({b.n_rows}, {b.n_phi})")
        if not (np.allclose(a.lo, b.lo) and np.allclose(a.hi, b.hi)):
            raise DesignError("the tables at the two pressures must share their (H/L, delta1/L) grid")
        self.a, self.b = a, b
        self.n_rows, self.n_phi, self.L, self.R = a.n_rows, a.n_phi, a.L, a.R
        self.lo, self.hi, self.n_var = a.lo, a.hi, a.n_var
        self.polyline, self.target_size = b.polyline, b.target_size

    @property
    def states(self) -> dict[str, AxisymmetricProblem]:
        return {"A": self.a, "B": self.b}

    def decode(self, u):
        return self.a.decode(u)

    def encode(self, H_over_L, delta1_over_L) -> np.ndarray:
        return self.a.encode(H_over_L, delta1_over_L)

    def objective(self, u, smoothing: float = 0.0):
        """``f_A(u) + f_B(u)`` (mm), each Eq. 1 on its target at its pressure."""
        return self.a.objective(u, smoothing) + self.b.objective(u, smoothing)

    def terms(self, u) -> dict[str, dict[str, float]]:
        """Each state's objective terms (:meth:`Problem.terms`) and its objective."""
        return {k: {**p.terms(u), "objective_mm": float(p.objective(u))} for k, p in self.states.items()}

    def predict(self, u) -> dict[str, dict[str, np.ndarray]]:
        return {k: p.predict(u) for k, p in self.states.items()}

    def initial_guess(self) -> np.ndarray:
        """Of the two states' own initial guesses (equal rows of the target's height), the one of lower ``f``."""
        guesses = [self.a.initial_guess(), self.b.initial_guess()]
        return min(guesses, key=lambda u: float(self.objective(u)))


def two_shape_problem(targets: dict, tables: dict[str, CellTable], n_rows: int, n_phi: int, L: float) -> TwoShapeProblem:
    """The problem of ``targets = {"A": Target, "B": Target}`` on ``tables = {"A": CellTable, "B": CellTable}``
    (the cell tables at ``P_A`` and ``P_B``)."""
    a, b = (AxisymmetricProblem(targets[k], tables[k], n_rows, n_phi, L) for k in STATES)
    return TwoShapeProblem(a, b)


def design_two_shape(problem: TwoShapeProblem, settings: OptimiserSettings) -> tuple[dict[str, Run], Run]:
    """Every optimiser of ``settings`` on ``f_A + f_B``; ``(runs, the best run)``."""
    runs = optimise(problem, settings)
    return runs, best_run(runs)


def one_shape_bounds(problem: TwoShapeProblem, settings: OptimiserSettings) -> dict[str, float]:
    """The lowest objective each state reaches alone (its own Eq. 1 design, by the multistart L-BFGS-B of
    ``settings``): about the floor of that state's part of ``f``."""
    alone = replace(settings, methods=("lbfgsb-multistart",))
    return {k: float(best_run(optimise(p, alone)).objective) for k, p in problem.states.items()}


def two_shape_rows(problem: TwoShapeProblem, u: np.ndarray) -> pd.DataFrame:
    """One line per row: ``H``, ``delta1`` and, per state, the strains and the inflated ``r``, ``z``, ``h``."""
    pred = problem.predict(u)
    a = pred["A"]
    cols = {"index": np.arange(problem.n_rows), "H_mm": a["H_mm"], "H_over_L": a["H_over_L"],
            "delta1_over_L": a["delta1_over_L"]}
    for k, p in pred.items():
        cols.update({f"{c}_{k}": p[c] for c in ("eps_z", "eps_phi", "h_mm", "r_mm", "z_mm")})
    return pd.DataFrame(cols)


def load_path_spread(tables: dict[str, CellTable], n_bins: int = 8) -> pd.DataFrame:
    """What the grid can do between the two pressures: for bins of ``eps_phi(P_A)``, the range of ``eps_phi(P_B)``
    (and of ``eps_z(P_B)``) over the converged grid points whose ``eps_phi(P_A)`` falls in the bin."""
    a, b = tables["A"], tables["B"]
    ok = a.converged & b.converged
    ea, eb, zb = a.eps_phi[ok], b.eps_phi[ok], b.eps_z[ok]
    edges = np.linspace(ea.min(), ea.max(), n_bins + 1)
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (ea >= lo) & (ea <= hi)
        if m.any():
            rows.append({"eps_phi_A_lo": lo, "eps_phi_A_hi": hi, "points": int(m.sum()),
                         "eps_phi_B_min": float(eb[m].min()), "eps_phi_B_max": float(eb[m].max()),
                         "eps_z_B_min": float(zb[m].min()), "eps_z_B_max": float(zb[m].max())})
    return pd.DataFrame(rows)
