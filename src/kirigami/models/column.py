r"""The column model (DESIGN.md section 8): the FE of an axisymmetric design's rows stacked in one strip.

A strip one cell wide, ``[0, L] x [0, sum H^i]``, holds a design's rows in
order (row ``i`` with its own ``H^i`` and ``delta1^i``, optionally removed
rectangles), with the plastic and elastomer fields and energies of the cell
model (:mod:`kirigami.models.sheet`).  It is periodic around with a jump that
varies with height,

.. math::

    u_x(L, Y) - u_x(0, Y) = (\lambda_\varphi(Y) - 1) L,

for both fields, ``lam_phi(Y)`` a field along the edge: one unknown
``lam_k`` per boundary DOF pair (P2: the vertices and mid-side nodes of the
edge), and ``lam_phi(Y)`` their 1D P2 interpolation along the edge.  Axially
nothing is periodic: ``u_y`` is the field itself, held at ``Y = 0`` (the
bottom cap) and, by default, one unknown along the top edge (the top cap,
free to move: a free top edge cuts the top row through its row-boundary
hinges, and its half panels rotate held only by the coating, ``eps_z = 0.24``
against the cell's 0.057).  With strips removed from every second cell the
strip is two cells wide (``L`` below stands for its width ``W``).

**Kinematics.** ``F = I + grad u`` with ``u`` the P2 field whose DOFs are the
periodic fluctuation ``w`` (one master per DOF pair across ``x = 0, L``) plus,
at the DOFs on ``x = L``, the jump ``(lam_k - 1) L`` in ``x``.  This is the
same discrete space as ``u = (lam_phi(Y) - 1) x e_x + w`` with the kinematic
field interpolated on the mesh (the two differ by a linear change of
unknowns, to which Newton with a line search is invariant), but only the
elements touching ``x = L`` couple to ``lam_k``, and each only to the
``lam_k`` of its own nodes: the tangent stays as sparse as the cell's.
The slip ``u_e - u_p`` does not see the jump (both fields carry it).

**Pressure through the volume** (:mod:`kirigami.models.column_volume`).  The
meridian's arc length ``s(Y)`` is the width-mean axial position of the coating
(every vertical line of the coating is a meridian), so the pressure's axial
load is spread over the sheet, and the cap's force over the top edge, instead
of landing on one line (reading ``s`` off the edge ``x = 0`` alone put the
whole cap force on one coating node in the half-slit at the top and tore the
top row open: ``eps_z = 0.77`` against the cell's 0.057 in a first try).  The
cap: a uniform axial shift ``delta`` of the coating's top edge
(``u_{e,y} = delta Y/H_t``) changes ``Pi_ext`` by ``-(Pbar L/2) lam_phi^2 delta``
for a cylinder: the axial force ``P pi r^2 / n_phi`` on the cap, the cell
model's; the hoop force per height is ``Pbar L lam_phi z'`` (the cell's
``Pbar H lam_phi lam_z`` over a row).  A column of identical rows with
``lam_phi, F_22`` constant gives the cell's ``-(Pbar L H_t/2) lam_phi^2 lam_z``.

**Rows from the FE.**  Row ``i`` spans ``[Y_i, Y_{i+1}]``: its radius is
``R`` times the mean of ``lam_phi`` over the span, its height
``z^i = (z(Y_i) + z(Y_{i+1}))/2`` with ``z(Y) = int_0^Y z' dY`` (the
superposition's ``z^i`` is likewise the middle of the row's extent), its axial
strain ``(s(Y_{i+1}) - s(Y_i))/H^i - 1`` (``s(Y)``: the coating's ``u_y``
integrated exactly along the line ``Y``; ``z - s`` from the volume term's
quadrature points below ``Y``).  Requires the ``two_field`` elastomer (``s`` is
read off the elastomer field).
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
from kirigami.geometry.strips import strip_rect
from kirigami.models.column_problem import ColumnProblem
from kirigami.models.sheet import Materials

log = logging.getLogger("kirigami")

def column_sheet(cfg: dict, H_over_L, delta1_over_L, n_cols: int = 1) -> geometry.Sheet:
    """The ``n_z x n_cols`` sheet of the rows ``(H/L, delta1/L)``, bottom row first (one cell wide unless
    strips in every second cell need two)."""
    g = cfg["geometry"]
    L = g["L_mm"]
    H = np.atleast_1d(np.asarray(H_over_L, dtype=float)) * L
    d1 = np.atleast_1d(np.asarray(delta1_over_L, dtype=float)) * L
    return geometry.Sheet(L=L, b=g["slit_width_mm"], delta2=g["delta2_over_L"] * L, H=H,
                          delta1=np.repeat(d1[:, None], n_cols, axis=1))


def strip_rectangles(cfg: dict, H_over_L, delta1_over_L, strip_width_mm) -> list[tuple]:
    """The strips a design removes (``strip_width_mm = 2 w_e`` per row, 0 for none), in a two-cell column:
    one in cell 0 of each strip row, as :func:`kirigami.geometry.strips.strip_rect` places them (every second cell)."""
    L, b = cfg["geometry"]["L_mm"], cfg["geometry"]["slit_width_mm"]
    H = np.atleast_1d(np.asarray(H_over_L, dtype=float)) * L
    Y = np.r_[0.0, np.cumsum(H)]
    return [strip_rect(0, float(Y[i]), float(H[i]), L, float(w), float(d) * L, b)
            for i, (w, d) in enumerate(zip(np.atleast_1d(strip_width_mm), np.atleast_1d(delta1_over_L))) if w > 0]


def build_mesh(cfg: dict, sheet: geometry.Sheet, factor: float = 1.0, removed=()):
    """The mesh of the column: periodic around only (``periodic_y = False``), the cell's sizes times ``factor``."""
    return mesh_sheet(sheet, periodic_y=False, removed=list(removed),
                      **MeshSizes.from_config(cfg["mesh"], factor).as_kwargs())


def column_problem(cfg: dict, sheet: geometry.Sheet, n_phi: int, sheet_mesh, top: str = "flat") -> ColumnProblem:
    """The column problem of ``sheet`` on ``sheet_mesh`` with the config's materials, load and element order."""
    return ColumnProblem(sheet_mesh, sheet, Materials.from_config(cfg), cfg["load"]["Pbar_N_per_mm"], n_phi,
                         order=cfg["mesh"]["order"], top=top)


@dataclass
class ColumnResult:
    """A column solve: its record (strains per row, path, cost), the problem and the final unknowns."""

    record: dict
    problem: ColumnProblem
    z: np.ndarray


def solve_column(cfg: dict, H_over_L, delta1_over_L, n_phi: int, mesh_factor: float = 1.0, removed=(),
                 sheet_mesh=None, top: str = "flat", load_steps: int | None = None,
                 max_cutbacks: int | None = None) -> ColumnResult:
    """Inflate the column of rows ``(H/L, delta1/L)`` (bottom first) to ``Pbar``; rows, path and cost.

    ``removed``: rectangles cut out of the plastic (:func:`strip_rectangles`); with any, the column
    is two cells wide (a strip in every second cell).  ``max_cutbacks`` caps the solver section's.
    Writes nothing.
    """
    t0 = time.perf_counter()
    sheet = column_sheet(cfg, H_over_L, delta1_over_L, n_cols=2 if len(removed) else 1)
    if sheet_mesh is None:
        sheet_mesh = build_mesh(cfg, sheet, mesh_factor, removed)
    problem = column_problem(cfg, sheet, n_phi, sheet_mesh, top)
    t1 = time.perf_counter()
    log.info("column of %d rows, n_phi = %d: %d unknowns (%d lam_phi), %d triangles", sheet.n_rows, n_phi, problem.n,
             problem.n_lam, sheet_mesh.mesh.t.shape[1])
    settings = NewtonSettings.from_config(cfg["solver"])
    if load_steps is not None:  # the column follows the load path (docs/model.md section 8)
        settings = replace(settings, load_steps=int(load_steps))
    if max_cutbacks is not None:  # a trial column (the FE-true loop's) gives up sooner than the solver section says
        settings = replace(settings, max_cutbacks=min(settings.max_cutbacks, int(max_cutbacks)))
    path = solve_path(problem, problem.z0, settings, describe=problem.summary)
    record = {
        "n_rows": sheet.n_rows, "n_phi": int(n_phi), "R_mm": problem.R,
        "H_over_L": np.atleast_1d(H_over_L).astype(float).tolist(),
        "delta1_over_L": np.atleast_1d(delta1_over_L).astype(float).tolist(),
        "converged": path.converged, "reason": path.reason, "load_reached": path.load,
        "newton_iterations": path.iterations, "load_steps": len(path.steps), "cutbacks": path.cutbacks,
        "unknowns": problem.n, "lam_phi_unknowns": problem.n_lam, "cells_around": sheet.n_cols,
        "removed": [list(map(float, r)) for r in removed], "triangles": int(sheet_mesh.mesh.t.shape[1]),
        "mesh_factor": mesh_factor, "top": top, "linear_solver": linsolve.resolve(settings.linear_solver),
        "setup_s": t1 - t0, "solve_s": time.perf_counter() - t1, "timing": path.timing,
        "path": [{"Pbar_N_per_mm": s["load"] * cfg["load"]["Pbar_N_per_mm"],
                  **{k: s[k] for k in ("eps_phi_min", "eps_phi_max", "z_top_mm")}} for s in path.steps],
    }
    if path.converged:
        rows = problem.rows(path.z)
        record["rows"] = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in rows.items()}
        record["volume_mm3"] = problem.volume(path.z)
    else:
        log.info("column FAILED: %s", path.reason)
    return ColumnResult(record, problem, path.z)
