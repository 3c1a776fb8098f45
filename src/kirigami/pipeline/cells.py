"""Rules of the unit-cell stage (Fig. 2a): cell meshes, one FE solve per grid point, the cell database and
the mesh-convergence study.  Each function is the rule of its name (the figures, ``fig2a`` and
``geometry_figure``, are in :mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

import pandas as pd

from kirigami.fem.vtu import write_sheet_vtu
from kirigami.files import write_csv, write_json
from kirigami.geometry.mesh import load_mesh, save_mesh
from kirigami.models import cell, convergence
from kirigami.models.cell import Solved
from kirigami.models.load_path import path_table
from kirigami.pipeline.step import records

def grid_point(wildcards) -> tuple[float, float]:
    """``(H/L, delta1/L)`` of a rule's ``H`` and ``d`` wildcards."""
    return float(wildcards.H), float(wildcards.d)


def write_solved(solved: Solved, json_path, vtu_path=None) -> None:
    """A sweep point's record as JSON and (with ``vtu_path``) its mesh with the nodal fields as VTU, atomically."""
    if vtu_path is not None:
        write_sheet_vtu(solved.problem.sm.mesh, solved.nodal_fields(), vtu_path)
    write_json(json_path, solved.record)


def cell_mesh(smk) -> None:
    save_mesh(smk.output[0], cell.build_mesh(smk.params.cfg, *grid_point(smk.wildcards)))


def sweep_point(cfg: dict, wildcards, mesh_file) -> Solved:
    """A grid point of the cell sweep on its mesh, its load path recorded at ``load.path_fractions``."""
    return cell.point_state(cfg, *grid_point(wildcards), load_mesh(mesh_file), stops=cell.path_fractions(cfg))


def cell_point(smk) -> None:
    write_solved(sweep_point(smk.params.cfg, smk.wildcards, smk.input[0]), smk.output[0])


def cell_field(smk) -> None:
    solved = sweep_point(smk.params.cfg, smk.wildcards, smk.input[0])
    write_solved(solved, smk.output.json, smk.output.vtu)


def cell_table(smk) -> None:
    recs = records(smk.input)
    load = smk.params.cfg["load"]
    write_csv(smk.output.path, path_table(recs, ("H_over_L", "delta1_over_L"), ("eps_z", "eps_phi", "gamma"),
                                          cell.path_fractions(smk.params.cfg), load["Pbar_N_per_mm"]))
    write_csv(smk.output.csv, cell.gather_table(recs))


def mesh_convergence(smk) -> None:
    cfg = smk.params.cfg
    mc = cfg["mesh_convergence"]
    write_csv(smk.output.csv, convergence.study(cfg, [tuple(c) for c in mc["cells"]], list(mc["factors"])))
