"""Rules of the on-demand 3D check (issue 18, target ``check_3d``): one 3D cell per run, the comparison
table with the 2D model and the paper, its figure, the VTU of the headline cell and its render.

A run is named ``<kind>_H<H/L>_d<delta1/L>`` (:func:`kirigami.checks.cell_3d.run_name`): ``base`` the
config's resolution, ``film`` and ``mesh`` the convergence runs (``cell_3d.convergence``), ``fine`` a
second, finer in-plane mesh (``convergence.fine_size_factor``), ``bulk`` twice the bulk modulus
(``cell_3d.bulk_check``).
"""

from __future__ import annotations

import logging

import meshio
import numpy as np
import pandas as pd
import pyvista as pv
from PIL import Image

from kirigami.checks import cell_3d as check
from kirigami.files import atomic_path, write_csv, write_json
from kirigami.models import cell
from kirigami.models.cell3d import Cell3DProblem, solve_cell_3d, variant_of
from kirigami.pipeline.figure_files import save_figure
from kirigami.pipeline.step import records
from kirigami.plots.cell_3d import plot_cell_3d_check, render_cell_3d

log = logging.getLogger("kirigami")


def run_variant(section: dict, kind: str):
    """The :class:`SolidVariant` of a run kind (``base``, ``film``, ``mesh``, ``fine``, ``bulk``)."""
    conv = section["convergence"]
    changes = {"base": {}, "film": {"n_film": conv.get("layers_film")}, "mesh": {"size_factor": conv.get("size_factor")},
               "fine": {"size_factor": conv.get("fine_size_factor")},
               "bulk": {"bulk_ratio": 2.0 * section["bulk_ratio"]}}
    if kind not in changes:
        raise ValueError(f"3D run kind {kind!r}: allowed are {sorted(changes)}")
    return variant_of(section, **{k: v for k, v in changes[kind].items() if v is not None})


def solve_run(cfg: dict, kind: str, H_over_L: float, d1_over_L: float):
    """The 3D cell of one run: the point and the run's kind."""
    section = cfg["cell_3d"]
    solved = solve_cell_3d(cfg, H_over_L, d1_over_L, run_variant(section, kind),
                           solver={"load_steps": section["load_steps"]}, start_ratio=section["start_bulk_ratio"])
    solved.record["kind"] = kind
    return solved


def write_solid_vtu(problem: Cell3DProblem, z: np.ndarray, path) -> None:
    """The half cell's reference tet mesh (its vertices) with the displacement ``u``, atomically.

    Cell data ``plastic`` (1 on the plastic, 0 on the elastomer) and ``dilatation``
    (the element's ``theta - 1``; 0 on the plastic).
    """
    mesh = problem.sm.mesh
    plastic = np.zeros(mesh.t.shape[1], dtype=np.int32)
    plastic[np.asarray(mesh.subdomains["plastic"])] = 1
    dil = np.zeros(mesh.t.shape[1])
    dil[np.asarray(mesh.subdomains["elastomer"])] = problem.dilatation(z) - 1.0
    with atomic_path(path) as tmp:
        meshio.write(str(tmp), meshio.Mesh(mesh.p.T, [("tetra", mesh.t.T)], point_data=problem.nodal_fields(z),
                                           cell_data={"plastic": [plastic], "dilatation": [dil]}), file_format="vtu")


def cell_3d_point(smk) -> None:
    w = smk.wildcards
    write_json(smk.output.json, solve_run(smk.params.cfg, w.kind, float(w.H), float(w.d)).record)


def cell_3d_field(smk) -> None:
    """The first point's base run, with its deformed cell as VTU (``params.point``)."""
    solved = solve_run(smk.params.cfg, "base", *map(float, smk.params.point))
    write_solid_vtu(solved.problem, solved.z, smk.output.vtu)
    write_json(smk.output.json, solved.record)


def cell_3d_check(smk) -> None:
    """The table: per point its 3D runs, the 2D cell at ``k = 1`` and the matching ``k`` (2D solves here)."""
    cfg = smk.params.cfg
    section = cfg["cell_3d"]
    by_name = {}
    for rec in records(smk.input.runs):
        by_name[(rec["H_over_L"], rec["delta1_over_L"], rec["kind"])] = rec
    rows, matches = [], {}
    for H, d in section["points"]:
        runs = {kind: rec for (h, dd, kind), rec in by_name.items() if np.isclose(h, H) and np.isclose(dd, d)}
        sheet_mesh = cell.build_mesh(cfg, H, d)
        two_d = cell.solve_cell(cell.with_interface(cfg, k_factor=1.0), H, d, sheet_mesh=sheet_mesh)
        eps_phi = check.run_strains(runs["base"]).get("eps_phi")
        match = (check.match_k_factor(cfg, H, d, eps_phi, section["k_bounds"], sheet_mesh) if eps_phi is not None
                 else {"matched": False, "k_factor": None, "side": "", "evaluations": []})
        matches[check.run_name("base", H, d)] = match
        rows.append(check.point_row((H, d), runs, two_d, match, check.paper_value(section, (H, d))))
    write_csv(smk.output.csv, check.comparison_table(rows))
    write_json(smk.output.json, {"k_match": matches})


def cell_3d_figure(smk) -> None:
    save_figure(plot_cell_3d_check(pd.read_csv(smk.input.table)), smk.output.png, smk.output.pdf)


def cell_3d_render(smk) -> None:
    with atomic_path(smk.output.png) as tmp:
        Image.fromarray(render_cell_3d(pv.read(smk.input.vtu))).save(tmp, format="png")
