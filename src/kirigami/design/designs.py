"""A design: the problem of its kind set up from the tables, every optimiser's run on it, the kept one.

:func:`build_design` sets up :class:`~kirigami.design.problems.AxisymmetricProblem` (Eq. 1) or
:class:`~kirigami.design.problems.PathProblem` (Eq. 4) for a :class:`~kirigami.design.settings.DesignSpec`
and runs the optimisers of its settings; an axisymmetric design is then regularised
(:func:`kirigami.design.smoothness.regularise`: the smoothest rows within ``smoothness_tolerance_mm`` of the
best optimum), a path design straightened (:func:`kirigami.design.turning.straighten`: the least total
variation of its turnings within the same tolerance).  :class:`Design` gives the kept rows (Tables S1-S4) and the flat sheet to cut.  Nothing is written here (:mod:`kirigami.pipeline.design` writes).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from kirigami.design.optimisers import Run, best_run, optimise
from kirigami.design.problems import AxisymmetricProblem, DesignError, PathProblem, Problem
from kirigami.design.settings import DesignSpec
from kirigami.design.smoothness import regularise
from kirigami.design.turning import straighten
from kirigami.inputs.sections import Geometry
from kirigami.geometry.sheet import Sheet
from kirigami.inputs.tables import CellTable, RingTable
from kirigami.inputs.targets import Target

log = logging.getLogger("kirigami")


@dataclass
class Design:
    """The optimised design of ``name``: the problem, every optimiser's run, the best one, and the kept point
    ``kept_u`` (the best run's regularised by the smoothness term; the best run's own when ``None``) with
    the record of its regularisation ``smoothness``."""

    name: str
    problem: Problem
    runs: dict[str, Run]
    kept_u: np.ndarray | None = None
    smoothness: dict | None = None
    best: str = field(init=False)

    def __post_init__(self) -> None:
        self.best = best_run(self.runs).name

    @property
    def kind(self) -> str:
        return self.problem.kind

    @property
    def u(self) -> np.ndarray:
        """The kept design's variables: the regularised point if any, else the best run's."""
        return self.runs[self.best].u if self.kept_u is None else self.kept_u

    @property
    def objective(self) -> float:
        """The plain objective (Eq. 1 or 4, mm) of the kept design."""
        return float(self.problem.objective(self.u))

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
                    "row": np.where(p["straight"], "uniform", "ring"),
                    "delta1_over_L": p["delta1_over_L"], "phi_rad": p["phi_rad"],
                    "stiff_column": self.stiff_columns(), "beta_rad": p["beta_rad"], "eps_z": p["eps_z"],
                    "h_mm": p["h_mm"], "theta_rad": p["theta_rad"], "x_mm": p["x_mm"], "z_mm": p["z_mm"]}
            if "radius_mm" in p:
                cols["radius_mm"] = p["radius_mm"]
        return pd.DataFrame(cols)

    def stiff_columns(self) -> np.ndarray:
        """Column of each row's stiff cell: 0 for ``phi = 0``, ``n_phi // 2`` for ``phi = pi``, -1 for a uniform
        (straight) row, which has none."""
        return self.prediction["stiff_column"]

    def sheet(self, geometry: Geometry, stiff_delta1_over_L: float | None = None) -> Sheet:
        """The flat kirigami sheet: ``n_phi`` cells around, each row its ``H`` and ``delta1`` (a path design's
        ring rows their stiff cell at ``stiff_delta1_over_L``; its uniform rows every cell at their ``delta1``)."""
        p = self.prediction
        if self.kind == "axisymmetric":
            return rows_sheet(geometry, p["H_mm"], p["delta1_over_L"], self.problem.n_phi)
        return rows_sheet(geometry, np.full(self.problem.n_rows, self.problem.H), p["delta1_over_L"],
                          self.problem.n_phi, self.stiff_columns(), stiff_delta1_over_L)


def rows_sheet(geometry: Geometry, H_mm, delta1_over_L, n_phi: int, stiff_columns=None,
               stiff_delta1_over_L: float | None = None) -> Sheet:
    """The flat sheet of a design's rows: ``n_phi`` cells around, row ``i`` of height ``H^i`` with every cell at
    its ``delta1^i``, except (a path's ring rows, ``stiff_columns[i] >= 0``) its stiff cell at ``stiff_delta1_over_L``."""
    L = geometry.L_mm
    d1 = np.repeat(np.asarray(delta1_over_L, dtype=float)[:, None] * L, n_phi, axis=1)
    if stiff_columns is not None:
        cols = np.asarray(stiff_columns, dtype=int)
        ring_rows = np.flatnonzero(cols >= 0)
        d1[ring_rows, cols[ring_rows]] = stiff_delta1_over_L * L
    return Sheet(L=L, b=geometry.slit_width_mm, delta2=geometry.delta2_over_L * L, H=np.asarray(H_mm, dtype=float),
                 delta1=d1)


def path_turn_per_row(target: Target, problem: PathProblem) -> float:
    """The target's largest turning per row of the longest height, ``kappa_max H (1 + max eps_z)`` (rad)."""
    ring = problem.ring
    return target.max_curvature() * problem.H * (1 + float(np.nanmax(ring.eps_z[ring.converged])))


def design_problem(spec: DesignSpec, target: Target, cells: CellTable | None, ring: RingTable | None) -> Problem:
    """The problem of ``spec.kind`` on ``target``: Eq. 1 with the cell table, Eq. 4 with the ring table."""
    spec.check()
    if spec.kind == "axisymmetric":
        if cells is None:
            raise DesignError("an axisymmetric design needs the cell table (cell_strains.csv)")
        return AxisymmetricProblem(target, cells, spec.n_rows, spec.n_phi, spec.L)
    if ring is None:
        raise DesignError("a path design needs the ring table (ring.csv)")
    problem = PathProblem(target, ring, spec.n_rows, spec.n_phi, spec.L, cells)
    turn = path_turn_per_row(target, problem)
    if turn > ring.dtheta_max:
        log.warning("design %s: the target turns up to %.4g rad per row of the longest height, more than the "
                    "ring can bend (dtheta_max = %.4g rad): its tightest curve cannot be followed", spec.name, turn,
                    ring.dtheta_max)
    return problem


def build_design(spec: DesignSpec, target: Target, cells: CellTable | None, ring: RingTable | None) -> Design:
    """Set up the problem of ``spec``, run its optimisers on it and regularise the best run (axisymmetric
    designs, :func:`~kirigami.design.smoothness.regularise`) or straighten it (path designs,
    :func:`~kirigami.design.turning.straighten`); refuse a design on unconverged data."""
    problem = design_problem(spec, target, cells, ring)
    log.info("design %s: %s target %s, %d rows x %d cells, R = %.4g mm", spec.name, spec.kind, target.source,
             spec.n_rows, spec.n_phi, problem.R)
    runs = optimise(problem, spec.optimisers)
    best = best_run(runs)
    if problem.kind == "path":
        kept_u, record = straighten(problem, best.u, spec.optimisers, best.objective)
    else:
        kept_u, record = regularise(problem, best.u, spec.optimisers, best.objective)
    design = Design(spec.name, problem, runs, kept_u, record)
    bad = problem.terms(design.u)["invalid_rows"]
    if bad:
        raise DesignError(f"design {spec.name}: even the best optimiser ({design.best}) leaves {bad} row(s) where "
                          "the tables have no converged data; see the excluded points in the log")
    return design
