"""Mesh-convergence study of the cell model: strains against a uniform scaling of the mesh sizes.

Every element size (slit, hinge, panel) is multiplied by a factor ``f``; the
relative change of ``eps_phi`` and ``eps_z`` against the finest mesh tells
which default is converged (DESIGN.md: under 1 % on refinement).
"""

from __future__ import annotations

import logging

import pandas as pd

from kirigami.geometry.mesh import MeshSizes
from kirigami.models import cell

log = logging.getLogger("kirigami")


def study(cfg: dict, cells: list[tuple[float, float]], factors: list[float]) -> pd.DataFrame:
    """One line per (cell, factor): strains, unknowns, time; ``rel_*`` against the finest factor."""
    rows = []
    for H, d in cells:
        for f in sorted(factors, reverse=True):
            log.info("mesh factor %.3g on cell H/L=%.3f delta1/L=%.3f", f, H, d)
            sm = cell.build_mesh(cfg, H, d, MeshSizes.from_config(cfg["mesh"], f))
            rec = cell.solve_cell(cfg, H, d, sheet_mesh=sm)
            rows.append({"H_over_L": H, "delta1_over_L": d, "size_factor": f, "eps_phi": rec["eps_phi"], "eps_z": rec["eps_z"],
                         "converged": rec["converged"], "unknowns": rec["unknowns"], "triangles": rec["triangles"],
                         "newton_iterations": rec["newton_iterations"], "solve_s": rec["solve_s"]})
    frame = pd.DataFrame(rows)
    for key in ("eps_phi", "eps_z"):
        finest = frame.loc[frame.groupby(["H_over_L", "delta1_over_L"]).size_factor.transform("min") == frame.size_factor]
        ref = finest.set_index(["H_over_L", "delta1_over_L"])[key]
        frame[f"rel_{key}"] = [(getattr(r, key) - ref[(r.H_over_L, r.delta1_over_L)]) / ref[(r.H_over_L, r.delta1_over_L)]
                               if r.converged else float("nan") for r in frame.itertuples()]
    return frame
