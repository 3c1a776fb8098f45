"""The jar's resolution study (the paper's Fig. S12): its mismatch over ``n_z x n_phi`` rows and cells.

``R = n_phi L / 2 pi`` changes with ``n_phi`` while the cells' strains do not, so the target is kept in
units of ``R``: it is scaled by ``R(n_phi) / R(n_phi of the design)``, and the mismatch is reported both
in mm and over ``R`` (the mean row distance over ``R`` is the comparable one).  Returns the table; the
pipeline writes it.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd

from kirigami.design.optimisers import OptimiserSettings, best_run, optimise
from kirigami.design.problems import AxisymmetricProblem, DesignError
from kirigami.inputs.tables import CellTable
from kirigami.inputs.targets import Target

log = logging.getLogger("kirigami")


@dataclass(frozen=True)
class ResolutionStudy:
    """The ``designs.resolution`` section: the grid ``n_z x n_phi`` around the design ``design``."""

    design: str
    n_z: tuple[int, ...]
    n_phi: tuple[int, ...]
    reference_n_phi: int
    L_mm: float
    optimisers: OptimiserSettings

    @classmethod
    def from_config(cls, designs: dict, geometry: dict) -> ResolutionStudy:
        """From the ``designs`` section (its ``resolution``, the design it names, ``optimisers``) and ``geometry``."""
        res = designs["resolution"]
        ref = designs.get(res["design"])
        if ref is None or ref.get("kind") != "axisymmetric":
            raise DesignError(f"designs.resolution.design = {res['design']!r} must name an axisymmetric design of "
                              "the config's designs section")
        return cls(res["design"], tuple(res["n_z"]), tuple(res["n_phi"]), ref["n_phi"], geometry["L_mm"],
                   OptimiserSettings.from_config(designs.get("optimisers", {}), res))

    def radius(self, n_phi: int) -> float:
        return n_phi * self.L_mm / (2 * np.pi)


def resolution_point(study: ResolutionStudy, target: Target, cells: CellTable, n_z: int, n_phi: int) -> dict:
    """One line of the table: the jar of ``n_z`` rows x ``n_phi`` cells, its target scaled to its ``R``."""
    R = study.radius(n_phi)
    scale = R / study.radius(study.reference_n_phi)
    prob = AxisymmetricProblem(target.scaled(scale), cells, n_z, n_phi, study.L_mm)
    runs = optimise(prob, study.optimisers)
    best = best_run(runs)
    t = prob.terms(best.u)
    line = {"n_z": n_z, "n_phi": n_phi, "R_mm": R, "target_scale": scale,
            "target_height_mm": prob.target_size, "optimiser": best.name,
            "objective_mm": best.objective, "objective_over_R": best.objective / R,
            "height_error_mm": t["size_error_mm"], "mean_distance_mm": t["distance_mean_mm"],
            "mean_distance_over_R": t["distance_mean_mm"] / R,
            "shape_mismatch_mm": prob.shape_mismatch(best.u),
            "shape_mismatch_over_R": prob.shape_mismatch(best.u) / R,
            "max_distance_over_R": t["distance_max_mm"] / R,
            "evaluations": sum(r.evaluations for r in runs.values()),
            "wall_time_s": sum(r.wall_time_s for r in runs.values())}
    log.info("resolution: n_z = %d, n_phi = %d: objective %.4g mm, shape mismatch / R = %.4g", n_z, n_phi,
             best.objective, line["shape_mismatch_over_R"])
    return line


def resolution_table(study: ResolutionStudy, target: Target, cells: CellTable) -> pd.DataFrame:
    """Every ``(n_phi, n_z)`` of the study, ``n_z`` fastest (the rows of ``jar_resolution.csv``)."""
    return pd.DataFrame([resolution_point(study, target, cells, n_z, n_phi)
                         for n_phi in study.n_phi for n_z in study.n_z])
