"""The unit-cell FE model of the cell database (DESIGN.md section 3, the paper's Fig. 2a).

One periodic cell ``[0, L] x [0, H]`` with the macro stretch
``Fbar = [[lam_phi, gamma], [0, lam_z]]`` among the unknowns, loaded by the
capped cylinder's pressure through its potential per cell

    Pi_ext = -(Pbar L H / 2) lam_phi^2 lam_z,

whose derivatives are the hoop force ``Pbar H lam_phi lam_z`` and the axial
force ``Pbar L lam_phi^2 / 2``.  Output: ``eps_phi = lam_phi - 1``,
``eps_z = lam_z - 1`` at every converged load step.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from kirigami.inputs import config as kconfig
from kirigami.geometry import sheet as geometry
from kirigami.fem import linsolve
from kirigami.files import write_json
from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.models.sheet import Materials, SheetProblem, affine_kinematics

log = logging.getLogger("kirigami")


def cylinder_pressure(Pbar: float, width: float, height: float):
    """``Pi_ext(m; load) = -load Pbar (W H / 2) lam_phi^2 lam_z`` with gradient and Hessian in ``m``.

    ``m = (lam_phi, gamma, lam_z, ...)``; any further unknowns do not change the
    enclosed volume (the ring's tilt changes it only at second order in the
    mean, which the cosine averages out).
    """

    def external(m: np.ndarray, load: float):
        c = load * Pbar * width * height / 2.0
        lp, lz = m[0], m[2]
        g = np.zeros_like(m)
        h = np.zeros((m.size, m.size))
        g[0], g[2] = -2.0 * c * lp * lz, -c * lp**2
        h[0, 0], h[0, 2], h[2, 0] = -2.0 * c * lz, -2.0 * c * lp, -2.0 * c * lp
        return -c * lp**2 * lz, g, h

    return external


def mesh_sizes(cfg: dict) -> dict:
    m = cfg["mesh"]
    return {"size_slit": m["size_slit_mm"], "size_panel": m["size_panel_mm"], "size_hinge": m["size_hinge_mm"]}


def build_mesh(cfg: dict, H_over_L: float, d1_over_L: float):
    """The periodic gmsh mesh of the cell ``(H/L, delta1/L)``."""
    from kirigami.geometry.mesh import mesh_sheet

    p = kconfig.cell_params_mm(cfg, H_over_L, d1_over_L)
    sheet = geometry.unit_cell(p["L"], p["H"], p["delta1"], p["delta2"], p["b"])
    return mesh_sheet(sheet, periodic_y=True, **mesh_sizes(cfg))


def cell_problem(cfg: dict, sheet_mesh) -> SheetProblem:
    """The cell's total potential on ``sheet_mesh`` with the config's materials and pressure."""
    ext = cylinder_pressure(cfg["load"]["Pbar_N_per_mm"], sheet_mesh.width, sheet_mesh.height)
    return SheetProblem(sheet_mesh, Materials.from_config(cfg), affine_kinematics(), ext, order=cfg["mesh"]["order"])


def strains(problem: SheetProblem, z: np.ndarray) -> dict[str, float]:
    m = problem.m(z)
    return {"eps_phi": float(m[0] - 1.0), "gamma": float(m[1]), "eps_z": float(m[2] - 1.0)}


def inflate(cfg: dict, problem: SheetProblem, describe, header: dict, setup_s: float, vtu_path=None) -> dict:
    """Ramp the load to ``Pbar`` on ``problem``: the record a sweep point writes.

    ``header`` (the point's parameters) first, then the outcome (``converged``,
    ``reason``, ``load_reached``), the cost, the whole load path with the
    quantities ``describe(z)`` gives at every converged step, and those
    quantities at full load, or ``None`` for each when the ramp failed.
    """
    t1 = time.perf_counter()
    settings = NewtonSettings.from_config(cfg["solver"])
    path = solve_path(problem, problem.z0, settings, describe=describe)
    Pbar = cfg["load"]["Pbar_N_per_mm"]
    keys = list(describe(problem.z0))
    record = {
        **header,
        "converged": path.converged,
        "reason": path.reason,
        "load_reached": path.load,
        "newton_iterations": path.iterations,
        "load_steps": len(path.steps),
        "cutbacks": path.cutbacks,
        "unknowns": problem.n,
        "triangles": int(problem.sm.mesh.t.shape[1]),
        "linear_solver": linsolve.resolve(settings.linear_solver),
        "setup_s": setup_s,
        "solve_s": time.perf_counter() - t1,
        "timing": path.timing,
        "path": [{"Pbar_N_per_mm": s["load"] * Pbar, **{k: s[k] for k in keys}} for s in path.steps],
    }
    record.update(describe(path.z) if path.converged else dict.fromkeys(keys))
    if not path.converged:
        log.info("%s FAILED: %s", header, path.reason)
    if vtu_path is not None:
        problem.write_vtu(path.z, vtu_path)
    return record


def solve_cell(cfg: dict, H_over_L: float, d1_over_L: float, sheet_mesh=None, vtu_path=None) -> dict:
    """Inflate one cell to ``Pbar``; the result record of the database (strains, path, cost)."""
    t0 = time.perf_counter()
    if sheet_mesh is None:
        sheet_mesh = build_mesh(cfg, H_over_L, d1_over_L)
    problem = cell_problem(cfg, sheet_mesh)
    log.info("cell H/L=%.3f delta1/L=%.3f: %d unknowns, %d triangles", H_over_L, d1_over_L, problem.n, sheet_mesh.mesh.t.shape[1])
    header = {"H_over_L": H_over_L, "delta1_over_L": d1_over_L}
    return inflate(cfg, problem, lambda z: strains(problem, z), header, time.perf_counter() - t0, vtu_path)


def run_point(cfg: dict, H_over_L: float, d1_over_L: float, mesh_path, out_json, vtu_path=None, k_factor=None) -> dict:
    """Workflow entry: solve one grid point on its saved mesh and write its record atomically.

    ``k_factor`` (if given) replaces ``interface.k_factor`` (the calibrated database).
    A point that does not converge is written with ``converged = false`` and null
    strains, never as a number.
    """
    from kirigami.geometry.mesh import load_mesh

    if k_factor is not None:
        cfg = {**cfg, "interface": {**cfg["interface"], "k_factor": float(k_factor)}}
    record = solve_cell(cfg, H_over_L, d1_over_L, sheet_mesh=load_mesh(mesh_path), vtu_path=vtu_path)
    record["k_factor"] = cfg["interface"]["k_factor"]
    record["interface_law"] = cfg["interface"]["law"]
    record["elastomer_model"] = cfg["elastomer"]["model"]
    write_json(out_json, record)
    return record


def gather_table(records: list[dict], out_csv):
    """The cell database: one line per grid point, sorted by ``(H/L, delta1/L)``."""
    import pandas as pd

    from kirigami.files import write_csv

    cols = ["H_over_L", "delta1_over_L", "eps_z", "eps_phi", "gamma", "converged", "reason", "load_reached",
            "newton_iterations", "load_steps", "cutbacks", "unknowns", "k_factor", "interface_law", "elastomer_model"]
    frame = pd.DataFrame([{c: r.get(c) for c in cols} for r in records]).sort_values(["H_over_L", "delta1_over_L"])
    write_csv(out_csv, frame)
    return frame
