"""Mesh-convergence study of the cell model: strains against a uniform scaling of the mesh sizes.

Every element size (slit, hinge, panel) is multiplied by a factor ``f``; the
relative change of ``eps_phi`` and ``eps_z`` against the finest mesh tells
which default is converged (DESIGN.md: under 1 % on refinement).
"""

from __future__ import annotations

import copy
import logging

import pandas as pd

from kirigami.models import cell
from kirigami.files import write_csv

log = logging.getLogger("kirigami")


def scaled(cfg: dict, factor: float) -> dict:
    """``cfg`` with every mesh size times ``factor``."""
    out = copy.deepcopy(cfg)
    for k in ("size_slit_mm", "size_panel_mm", "size_hinge_mm"):
        out["mesh"][k] = cfg["mesh"][k] * factor
    return out


def study(cfg: dict, cells: list[tuple[float, float]], factors: list[float]) -> pd.DataFrame:
    """One line per (cell, factor): strains, unknowns, time; ``rel_*`` against the finest factor."""
    rows = []
    for H, d in cells:
        for f in sorted(factors, reverse=True):
            log.info("mesh factor %.3g on cell H/L=%.3f delta1/L=%.3f", f, H, d)
            rec = cell.solve_cell(scaled(cfg, f), H, d)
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


def run(cfg: dict, cells, factors, out_csv) -> pd.DataFrame:
    frame = study(cfg, [tuple(c) for c in cells], list(factors))
    write_csv(out_csv, frame)
    return frame
