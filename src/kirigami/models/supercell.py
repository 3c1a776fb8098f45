r"""FE check of strip removal (the paper's Fig. S15): periodic supercells with a bare-elastomer strip.

The unit-cell FE of :mod:`kirigami.models.cell` on a periodic sheet of ``n`` cells
around and one row, ``[0, n L] x [0, H]``, with a vertical strip of plastic cut
away (``mesh_sheet(..., removed=[rect])``: the strip is ``"void"``, elastomer
only).  Same fields, energies and pressure potential as the cell,

.. math::

    \Pi_\mathrm{ext} = -\tfrac12 \bar P\, (n L) H\, \lambda_\varphi^2 \lambda_z ,

so the supercell's macro stretches are the averages the balloon sees.  Three
cases per ``(H/L, delta1/L)``:

* ``intact``: the plain cell (``n = 1``), the kirigami's ``eps_phi``, ``eps_z``;
* ``cell`` (S15a): ``n = 1`` with a strip of width ``w_e`` inside the cell,
  centred at ``x = L/4`` (midway between the two hinge columns);
* ``pair`` (S15b, the design's layout): ``n = 2``, a strip of width ``2 w_e``
  in the first cell only, centred at ``x = L/4``.  Its strains over a grid of
  ``(H/L, delta1/L)`` are the strip table (:func:`strip_record`, rules
  ``strip_point``, ``strip_table``), which the designs can read in place of Eq. 8.

Both remove the fraction ``w_e / L`` of the circumference, the same as Eq. 8,

.. math::

    \varepsilon_\mathrm{tot} = \frac{(L - w_e)\,\varepsilon_\varphi + w_e\,\varepsilon_\varphi^e(\varepsilon_z)}{L},

with ``eps_phi``, ``eps_z`` of the intact cell and ``eps_phi_e`` the strip
model's (Eq. 7 at the row's ``eps_z``).  ``2 w_e`` follows the per-row rule of
:func:`kirigami.geometry.strips.strip_width`.  This module returns records; the pipeline writes them,
:mod:`kirigami.checks.supercell` compares them with Eq. 8.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.geometry import sheet as geometry
from kirigami.geometry.mesh import MeshSizes, SheetMesh, mesh_sheet
from kirigami.geometry.strips import strip_rect, strip_width
from kirigami.inputs.sections import cell_params_mm
from kirigami.models.cell import cylinder_pressure, strains
from kirigami.models.sheet import Materials, SheetProblem, affine_kinematics

log = logging.getLogger("kirigami")

CASES = ("intact", "cell", "pair")


def case_geometry(cfg: dict, H_over_L: float, d1_over_L: float, case: str, two_w_e: float | None = None):
    """``(sheet, removed rectangles, w_e)`` of a supercell case (mm); ``w_e`` is the Eq. 8 width per cell.

    ``two_w_e`` (mm), if given, replaces the rule's strip width ``2 w_e`` (:func:`strip_width`, the
    ``removal.strip_rule``); ``0`` removes nothing (a check: the supercell is then the intact cell).
    """
    if case not in CASES:
        raise ValueError(f"supercell case {case!r} is not one of {', '.join(CASES)}")
    p = cell_params_mm(cfg, H_over_L, d1_over_L)
    L, H, d1 = p["L"], p["H"], p["delta1"]
    n = 2 if case == "pair" else 1
    sheet = geometry.Sheet(L=L, b=p["b"], delta2=p["delta2"], H=np.array([H]), delta1=np.full((1, n), d1))
    if two_w_e is None:
        two_w_e = float(strip_width(d1, L, p["b"], cfg["removal"]["strip_rule"]))
    two_w_e = float(two_w_e)
    if case == "intact" or two_w_e == 0.0:
        return sheet, [], two_w_e / 2
    width = two_w_e if case == "pair" else two_w_e / 2
    return sheet, [strip_rect(0, 0.0, H, L, width, d1, p["b"])], two_w_e / 2


def build_mesh(cfg: dict, H_over_L: float, d1_over_L: float, case: str, two_w_e: float | None = None) -> SheetMesh:
    """The periodic gmsh mesh of a supercell case, the strip ``"void"`` (elastomer only)."""
    sheet, removed, _ = case_geometry(cfg, H_over_L, d1_over_L, case, two_w_e)
    return mesh_sheet(sheet, periodic_y=True, removed=removed, **MeshSizes.from_config(cfg["mesh"]).as_kwargs())


def removed_area(sheet_mesh: SheetMesh) -> float:
    """Area of the ``"void"`` triangles (slits and removed strips), mm^2."""
    m = sheet_mesh.mesh
    x, y = m.p[:, m.t]
    area = 0.5 * ((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]))
    return float(area[~sheet_mesh.plastic].sum())


def solve_case(cfg: dict, H_over_L: float, d1_over_L: float, case: str, sheet_mesh: SheetMesh | None = None,
               two_w_e: float | None = None) -> dict:
    """Inflate one supercell case to ``Pbar``: strains, cost, the removed width (``two_w_e``: :func:`case_geometry`)."""
    t0 = time.perf_counter()
    _, removed, w_e = case_geometry(cfg, H_over_L, d1_over_L, case, two_w_e)
    if sheet_mesh is None:
        sheet_mesh = build_mesh(cfg, H_over_L, d1_over_L, case, two_w_e)
    ext = cylinder_pressure(cfg["load"]["Pbar_N_per_mm"], sheet_mesh.width, sheet_mesh.height)
    problem = SheetProblem(sheet_mesh, Materials.from_config(cfg), affine_kinematics(), ext, order=cfg["mesh"]["order"])
    log.info("supercell %s H/L=%.3f delta1/L=%.3f: %d unknowns, %d triangles, removed %s", case, H_over_L, d1_over_L,
             problem.n, sheet_mesh.mesh.t.shape[1], removed)
    path = solve_path(problem, problem.z0, NewtonSettings.from_config(cfg["solver"]),
                      describe=lambda z: strains(problem, z))
    rec = {"H_over_L": H_over_L, "delta1_over_L": d1_over_L, "case": case, "n_cells": int(round(sheet_mesh.width /
           cfg["geometry"]["L_mm"])), "w_e_mm": w_e, "removed": [list(r) for r in removed],
           "void_area_mm2": removed_area(sheet_mesh), "converged": path.converged, "reason": path.reason,
           "load_reached": path.load, "newton_iterations": path.iterations, "unknowns": problem.n,
           "triangles": int(sheet_mesh.mesh.t.shape[1]), "wall_time_s": time.perf_counter() - t0}
    if path.converged:
        rec.update(strains(problem, path.z))
    else:
        rec.update({"eps_phi": None, "eps_z": None, "gamma": None})
        log.warning("supercell %s H/L=%.3f delta1/L=%.3f FAILED: %s", case, H_over_L, d1_over_L, path.reason)
    return rec


#: the strip table's columns (``tables/strip_strains.csv``, read by :func:`kirigami.inputs.tables.load_strip_table`)
STRIP_FIELDS = ("H_over_L", "delta1_over_L", "strip_width_mm", "eps_z", "eps_phi", "converged")


def strip_record(cfg: dict, H_over_L: float, d1_over_L: float, two_w_e: float | None = None) -> dict:
    r"""One point of the strip table: the S15b supercell (``pair``) at ``(H/L, delta1/L)``.

    Two cells around, a strip of ``2 w_e`` (the ``removal.strip_rule``, or ``two_w_e``) in the first, inflated
    by :math:`\Pi_\mathrm{ext} = -\tfrac12 \bar P (2L) H \lambda_\varphi^2 \lambda_z`: its macro
    ``eps_phi``, ``eps_z`` are a strip row's, what Eq. 8 estimates.  The record of :func:`solve_case` with
    ``strip_width_mm = 2 w_e``.
    """
    rec = solve_case(cfg, H_over_L, d1_over_L, "pair", two_w_e=two_w_e)
    rec["strip_width_mm"] = 2 * rec["w_e_mm"]
    return rec
