"""Rules of the unit-cell stage (Fig. 2a): one FE solve per grid point on its own mesh, made in the same job
(gmsh takes about 0.25 s of a cell; a job of its own cost 1.3 s).  Each function is the rule of its name (the
cell database and the mesh-convergence study are :mod:`kirigami.pipeline.tables`, the figures, ``fig2a``
and ``geometry_figure``, :mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

from kirigami.fem.vtu import write_sheet_vtu
from kirigami.files import write_json
from kirigami.models import cell
from kirigami.models.cell import Solved


def grid_point(wildcards) -> tuple[float, float]:
    """``(H/L, delta1/L)`` of a rule's ``H`` and ``d`` wildcards."""
    return float(wildcards.H), float(wildcards.d)


def write_solved(solved: Solved, json_path, vtu_path=None) -> None:
    """A sweep point's record as JSON and (with ``vtu_path``) its mesh with the nodal fields as VTU, atomically."""
    if vtu_path is not None:
        write_sheet_vtu(solved.problem.sm.mesh, solved.nodal_fields(), vtu_path)
    write_json(json_path, solved.record)


def sweep_point(cfg: dict, wildcards) -> Solved:
    """A grid point of the cell sweep on its mesh, its load path recorded at ``load.path_fractions``."""
    return cell.point_state(cfg, *grid_point(wildcards), stops=cell.path_fractions(cfg))


def cell_point(smk) -> None:
    write_solved(sweep_point(smk.params.cfg, smk.wildcards), smk.output[0])


def cell_field(smk) -> None:
    solved = sweep_point(smk.params.cfg, smk.wildcards)
    write_solved(solved, smk.output.json, smk.output.vtu)
