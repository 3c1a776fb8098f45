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
from dataclasses import dataclass

import numpy as np

from kirigami.fem import linsolve
from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.geometry.mesh import MeshSizes, mesh_sheet
from kirigami.geometry.sheet import unit_cell
from kirigami.inputs.sections import cell_params_mm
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


def build_mesh(cfg: dict, H_over_L: float, d1_over_L: float, sizes: MeshSizes | None = None):
    """The periodic gmsh mesh of the cell ``(H/L, delta1/L)``, by default with the sizes of ``cfg["mesh"]``."""
    p = cell_params_mm(cfg, H_over_L, d1_over_L)
    sheet = unit_cell(p["L"], p["H"], p["delta1"], p["delta2"], p["b"])
    sizes = sizes or MeshSizes.from_config(cfg["mesh"])
    return mesh_sheet(sheet, periodic_y=True, **sizes.as_kwargs())


def with_interface(cfg: dict, law: str | None = None, k_factor: float | None = None) -> dict:
    """``cfg`` with the interface law and/or k factor replaced."""
    iface = dict(cfg["interface"])
    if law is not None:
        iface["law"] = law
    if k_factor is not None:
        iface["k_factor"] = float(k_factor)
    return {**cfg, "interface": iface}


def path_fractions(cfg: dict) -> tuple[float, ...]:
    """The fractions of ``Pbar`` at which a load path records its state (``load.path_fractions``; 1 is always one)."""
    return tuple(cfg["load"].get("path_fractions", (1.0,)))


def cell_problem(cfg: dict, sheet_mesh) -> SheetProblem:
    """The cell's total potential on ``sheet_mesh`` with the config's materials and pressure."""
    ext = cylinder_pressure(cfg["load"]["Pbar_N_per_mm"], sheet_mesh.width, sheet_mesh.height)
    return SheetProblem(sheet_mesh, Materials.from_config(cfg), affine_kinematics(), ext, order=cfg["mesh"]["order"])


def strains(problem: SheetProblem, z: np.ndarray) -> dict[str, float]:
    """``eps_phi = lam_phi - 1``, ``gamma`` and ``eps_z = lam_z - 1`` of the state ``z``."""
    m = problem.m(z)
    return {"eps_phi": float(m[0] - 1.0), "gamma": float(m[1]), "eps_z": float(m[2] - 1.0)}


@dataclass(frozen=True)
class Solved:
    """A sweep point's ``record``, its ``problem`` and final state ``z`` (for the nodal fields of a VTU)."""

    record: dict
    problem: SheetProblem
    z: np.ndarray

    def nodal_fields(self) -> dict[str, np.ndarray]:
        """Displacements of the plastic and the elastomer at the mesh vertices (:meth:`SheetProblem.nodal_fields`)."""
        return self.problem.nodal_fields(self.z)


def inflate_state(cfg: dict, problem: SheetProblem, describe, header: dict, setup_s: float, stops=()) -> Solved:
    """Ramp the load to ``Pbar`` on ``problem`` through the load factors ``stops``: the record a sweep point
    writes, with the final state.

    ``header`` (the point's parameters) first, then the outcome (``converged``,
    ``reason``, ``load_reached``), the cost, the whole load path with the
    quantities ``describe(z)`` gives at every converged step, and those
    quantities at full load, or ``None`` for each when the ramp failed.
    """
    t1 = time.perf_counter()
    settings = NewtonSettings.from_config(cfg["solver"])
    path = solve_path(problem, problem.z0, settings, describe=describe, stops=stops)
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
        "path": [{"Pbar_N_per_mm": s["load"] * Pbar, "stop": s["stop"], **{k: s[k] for k in keys}} for s in path.steps],
    }
    record.update(describe(path.z) if path.converged else dict.fromkeys(keys))
    if not path.converged:
        log.info("%s FAILED: %s", header, path.reason)
    return Solved(record, problem, path.z)


def inflate(cfg: dict, problem: SheetProblem, describe, header: dict, setup_s: float) -> dict:
    """The record of :func:`inflate_state` (the state dropped)."""
    return inflate_state(cfg, problem, describe, header, setup_s).record


def solve_cell_state(cfg: dict, H_over_L: float, d1_over_L: float, sheet_mesh=None, stops=()) -> Solved:
    """Inflate one cell to ``Pbar`` (through the load factors ``stops``): the record of the database (strains,
    path, cost) and the final state."""
    t0 = time.perf_counter()
    if sheet_mesh is None:
        sheet_mesh = build_mesh(cfg, H_over_L, d1_over_L)
    problem = cell_problem(cfg, sheet_mesh)
    log.info("cell H/L=%.3f delta1/L=%.3f: %d unknowns, %d triangles", H_over_L, d1_over_L, problem.n, sheet_mesh.mesh.t.shape[1])
    header = {"H_over_L": H_over_L, "delta1_over_L": d1_over_L}
    return inflate_state(cfg, problem, lambda z: strains(problem, z), header, time.perf_counter() - t0, stops)


def solve_cell(cfg: dict, H_over_L: float, d1_over_L: float, sheet_mesh=None) -> dict:
    """Inflate one cell to ``Pbar``; the result record of the database (strains, path, cost)."""
    return solve_cell_state(cfg, H_over_L, d1_over_L, sheet_mesh).record


def point_state(cfg: dict, H_over_L: float, d1_over_L: float, sheet_mesh=None, stops=()) -> Solved:
    """One grid point of a sweep on its mesh (made here when ``sheet_mesh`` is None): :func:`solve_cell_state`
    with the interface and elastomer named.

    A point that does not converge has ``converged = false`` and null strains, never a number.
    """
    solved = solve_cell_state(cfg, H_over_L, d1_over_L, sheet_mesh=sheet_mesh, stops=stops)
    solved.record["k_factor"] = cfg["interface"]["k_factor"]
    solved.record["interface_law"] = cfg["interface"]["law"]
    solved.record["elastomer_model"] = cfg["elastomer"]["model"]
    return solved
