r"""The ring column (issue 19): the ring model (DESIGN.md section 4) stacked over the rows of a path design.

A sheet ``n_phi`` cells wide and ``sum H^i`` tall holds rows in order, each with its own ``delta1^i``
and its stiff cell (``delta1/L = ring.stiff_delta1_over_L``) in its own column (none for a uniform,
straight row).  It is periodic around with the hoop stretch ``lam_phi(Y)`` and the ring model's
cosine tilt ``a(Y) cos(2 pi (x - x_s)/W)`` as fields along the height, the same plastic, coating and
interface energies as the cell, and the pressure through the enclosed volume of the bent tube
(:mod:`kirigami.models.ring_column_problem` gives the kinematics and why that volume is exact).

Each row's FE turning is the change of the tilt across it over the radius, as in the ring model,
``dtheta^i = -(a(Y_{i+1}) - a(Y_i)) / (R lam_phi^i)``, ``R = n_phi L / 2 pi`` (positive: towards the
stiff cell of column 0); its ``eps_z`` is the width-mean meridian's stretch over the row and its
``eps_phi`` the row's mean hoop stretch less one.  The tilt is the cosine about the centre of cell 0
(the bending plane of a planar path design), so every stiff cell must sit in column 0 or
``n_phi / 2``.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace

import numpy as np

from kirigami.fem import linsolve
from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.geometry import sheet as geometry
from kirigami.geometry.mesh import MeshSizes, mesh_sheet
from kirigami.models.ring_column_problem import RingColumnProblem
from kirigami.models.sheet import Materials

log = logging.getLogger("kirigami")


class RingColumnError(ValueError):
    """Rows a ring column cannot hold (a stiff cell off the bending plane, mismatched lengths)."""


def ring_column_sheet(cfg: dict, H_over_L, delta1_over_L, stiff_column, n_phi: int) -> geometry.Sheet:
    """The ``n_rows x n_phi`` sheet, bottom row first: row ``i`` at ``delta1_over_L[i]``, its cell
    ``stiff_column[i]`` (``-1``: none) at the ring section's ``stiff_delta1_over_L``."""
    Hl, dl = np.atleast_1d(np.asarray(H_over_L, float)), np.atleast_1d(np.asarray(delta1_over_L, float))
    sc = np.atleast_1d(np.asarray(stiff_column, dtype=int))
    if not Hl.size == dl.size == sc.size:
        raise RingColumnError(f"H_over_L, delta1_over_L and stiff_column have {Hl.size}, {dl.size} and {sc.size} "
                              "rows: one value per row expected")
    off_plane = sorted(set(sc[(sc >= 0) & (sc != 0) & (sc != n_phi // 2)].tolist()))
    if off_plane or (n_phi % 2 and np.any(sc > 0)):
        raise RingColumnError(f"stiff_column {off_plane or sc.tolist()}: the ring column bends in the plane of cell 0, "
                              f"so a stiff cell must sit in column 0 or n_phi/2 = {n_phi // 2} (or -1: none)")
    g = cfg["geometry"]
    L = g["L_mm"]
    d1 = np.repeat(dl[:, None] * L, n_phi, axis=1)
    rows = np.flatnonzero(sc >= 0)
    d1[rows, sc[rows]] = cfg["ring"]["stiff_delta1_over_L"] * L
    return geometry.Sheet(L=L, b=g["slit_width_mm"], delta2=g["delta2_over_L"] * L, H=Hl * L, delta1=d1)


@dataclass
class RingColumnResult:
    """A ring column solve: its record (rows, path, cost), the problem and the final unknowns."""

    record: dict
    problem: RingColumnProblem
    z: np.ndarray


def solve_ring_column(cfg: dict, H_over_L, delta1_over_L, stiff_column, n_phi: int, mesh_factor: float = 1.0,
                      load_steps: int | None = None) -> RingColumnResult:
    """Inflate the ring column of the rows ``(H/L, delta1/L, stiff column)`` (bottom first) to ``Pbar``.

    The mesh is the cell's sizes times ``mesh_factor``; ``load_steps`` replaces ``solver.load_steps``
    (the first increments of the ramp).  Writes nothing; a failed ramp has no ``rows``.
    """
    t0 = time.perf_counter()
    sheet = ring_column_sheet(cfg, H_over_L, delta1_over_L, stiff_column, n_phi)
    sm = mesh_sheet(sheet, periodic_y=False, **MeshSizes.from_config(cfg["mesh"], mesh_factor).as_kwargs())
    problem = RingColumnProblem(sm, sheet, Materials.from_config(cfg), cfg["load"]["Pbar_N_per_mm"],
                                order=cfg["mesh"]["order"])
    t1 = time.perf_counter()
    log.info("ring column of %d rows x %d cells: %d unknowns, %d triangles", sheet.n_rows, n_phi, problem.n,
             sm.mesh.t.shape[1])
    settings = NewtonSettings.from_config(cfg["solver"])
    if load_steps is not None:
        settings = replace(settings, load_steps=int(load_steps))
    path = solve_path(problem, problem.z0, settings, describe=problem.summary)
    record = {
        "n_rows": sheet.n_rows, "n_phi": int(n_phi), "R_mm": problem.R, "mesh_factor": float(mesh_factor),
        "H_over_L": np.atleast_1d(H_over_L).astype(float).tolist(),
        "delta1_over_L": np.atleast_1d(delta1_over_L).astype(float).tolist(),
        "stiff_column": np.atleast_1d(stiff_column).astype(int).tolist(),
        "converged": path.converged, "reason": path.reason, "load_reached": path.load,
        "newton_iterations": path.iterations, "load_steps": len(path.steps), "cutbacks": path.cutbacks,
        "unknowns": problem.n, "triangles": int(sm.mesh.t.shape[1]),
        "linear_solver": linsolve.resolve(settings.linear_solver),
        "setup_s": t1 - t0, "solve_s": time.perf_counter() - t1,
        "path": [{"Pbar_N_per_mm": s["load"] * cfg["load"]["Pbar_N_per_mm"], "eps_z_mean": s["eps_z_mean"],
                  "turn_rad": s["turn_rad"]} for s in path.steps],
    }
    if path.converged:
        record["rows"] = {k: v.tolist() for k, v in problem.rows(path.z).items()}
    else:
        log.info("ring column FAILED: %s", path.reason)
    return RingColumnResult(record, problem, path.z)
