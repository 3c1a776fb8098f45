"""The ring model (DESIGN.md section 4, the paper's Fig. 3a-b): bending from one stiff cell.

A full ring of ``n`` cells of height ``H``, unrolled to ``[0, n L] x [0, H]``,
periodic around.  One cell is stiff (``delta1/L = 0.18``), the others have
``delta1/L = d``.  Between the bottom and top edges the axial jump is

    u_z(x, H) - u_z(x, 0) = (lam_z - 1) H + a cos(2 pi (x - x_s) / (n L)),

``x_s`` the reference cell's centre, so the top plane of the ring tilts by
``dtheta = a / (R lam_phi)`` relative to its bottom (``R = n L / 2 pi``).  The
amplitude ``a`` is a macro unknown next to ``lam_phi, gamma, lam_z``; its
kinematic field is ``phi_a = a c(x) y / H e_z`` with ``c = cos(2 pi (x - x_s)/(n L))``,
whose gradient ``a e_z (x) (c'(x) y/H, c(x)/H)`` enters ``F`` linearly.  The
pressure's potential is the cell's, ``-(Pbar n L H / 2) lam_phi^2 lam_z``: the
tilt changes the enclosed volume only through the cosine, which averages out.

Reported: the mean ``eps_z = lam_z - 1`` and ``eps_phi``, and the bending angle
``dtheta_rad = -a / (R lam_phi)`` with the sign chosen so that a ring that
turns towards its stiff cell (the stiff side is shorter) bends positively.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from kirigami.geometry import sheet as geometry
from kirigami.geometry.mesh import MeshSizes, mesh_sheet
from kirigami.models.cell import Solved, cylinder_pressure, inflate_state
from kirigami.inputs.sections import RingSettings
from kirigami.models.sheet import Materials, SheetProblem, affine_kinematics

log = logging.getLogger("kirigami")


def ring_sheet(cfg: dict, d1_over_L: float, stiff_at: int = 0, n_cells: int | None = None,
               stiff_d1_over_L: float | None = None, H_over_L: float | None = None) -> geometry.Sheet:
    """The unrolled ring: cell ``stiff_at`` stiff, the rest with ``delta1/L = d``; the keywords replace
    the ``ring`` section's ``n_cells``, ``stiff_delta1_over_L`` and ``H_over_L``."""
    r, g = RingSettings.from_config(cfg["ring"]), cfg["geometry"]
    L = g["L_mm"]
    n = n_cells or r.n_cells
    d1 = np.full(n, d1_over_L * L)
    d1[stiff_at % n] = (stiff_d1_over_L if stiff_d1_over_L is not None else r.stiff_delta1_over_L) * L
    H = (H_over_L or r.H_over_L) * L
    return geometry.Sheet(L=L, b=g["slit_width_mm"], delta2=g["delta2_over_L"] * L, H=np.array([H]), delta1=d1[None, :])


def bending_kinematics(width: float, height: float, x_s: float):
    """Affine kinematics plus the tilt amplitude ``a``: ``phi_a = c(x) y / H e_z``."""
    k = 2.0 * np.pi / width

    def E_extra(X):
        c, dc = np.cos(k * (X[0] - x_s)), -k * np.sin(k * (X[0] - x_s))
        E = np.zeros((1, 2, 2, *X.shape[1:]))
        E[0, 1, 0] = dc * X[1] / height
        E[0, 1, 1] = c / height
        return E

    def Phi_extra(X):
        P = np.zeros((1, 2, *X.shape[1:]))
        P[0, 1] = np.cos(k * (X[0] - x_s)) * X[1] / height
        return P

    return affine_kinematics(("a",), E_extra, Phi_extra)


def ring_problem(cfg: dict, sheet_mesh, sheet: geometry.Sheet) -> SheetProblem:
    """Total potential of the ring; the cosine is centred on cell 0."""
    kin = bending_kinematics(sheet_mesh.width, sheet_mesh.height, x_s=0.5 * sheet.L)
    ext = cylinder_pressure(cfg["load"]["Pbar_N_per_mm"], sheet_mesh.width, sheet_mesh.height)
    return SheetProblem(sheet_mesh, Materials.from_config(cfg), kin, ext, order=cfg["mesh"]["order"])


def ring_strains(problem: SheetProblem, sheet: geometry.Sheet, z: np.ndarray) -> dict[str, float]:
    """Mean ``eps_phi``, ``eps_z``, ``gamma`` and the bending ``dtheta = -a / (R lam_phi)``, ``R = n L / 2 pi``."""
    lam_phi, gamma, lam_z, a = problem.m(z)
    R = sheet.width / (2.0 * np.pi)
    return {"eps_phi": float(lam_phi - 1), "eps_z": float(lam_z - 1), "gamma": float(gamma), "dtheta_rad": float(-a / (R * lam_phi))}


def solve_ring_state(cfg: dict, d1_over_L: float, stiff_at: int = 0, stops=(), **sheet_kw) -> Solved:
    """Inflate the ring to ``Pbar`` (through the load factors ``stops``): the record of the ring table (strains,
    bending, path, cost) and the final state."""
    t0 = time.perf_counter()
    sheet = ring_sheet(cfg, d1_over_L, stiff_at=stiff_at, **sheet_kw)
    sm = mesh_sheet(sheet, periodic_y=True, **MeshSizes.from_config(cfg["mesh"]).as_kwargs())
    problem = ring_problem(cfg, sm, sheet)
    log.info("ring d=%.3f stiff cell %d: %d unknowns, %d triangles", d1_over_L, stiff_at, problem.n, sm.mesh.t.shape[1])
    header = {"delta1_over_L": d1_over_L, "stiff_cell": stiff_at}
    return inflate_state(cfg, problem, lambda z: ring_strains(problem, sheet, z), header, time.perf_counter() - t0,
                         stops)


def solve_ring(cfg: dict, d1_over_L: float, stiff_at: int = 0, **sheet_kw) -> dict:
    """Inflate the ring to ``Pbar``; the record of the ring table (strains, bending, path, cost)."""
    return solve_ring_state(cfg, d1_over_L, stiff_at, **sheet_kw).record
