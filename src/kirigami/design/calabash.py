"""The calabash (Fig. S19): Eq. 1 (``removal.calabash.rows`` x ``n_phi``), then strips where the radius requires it.

:func:`design_calabash` runs the two designs and returns them; :func:`calabash_layout` gives the improved
design's flat sheet with its strips cut out, :func:`calabash_summary` and :func:`figure_record` the records
the pipeline writes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import pyvista as pv

from kirigami.design import shapes
from kirigami.design.designs import Design
from kirigami.design.optimisers import OptimiserSettings
from kirigami.inputs.sections import Geometry
from kirigami.design.strip_rows import (RemovalSettings, bulb_frame, eps_phi_e_range, profile_record, reach_eps,
                                        runs_record, strip_design, strip_rects)
from kirigami.models.strip_removal import strip_hoop
from kirigami.design.summary import table_record
from kirigami.geometry.sheet import Sheet
from kirigami.inputs.tables import CellTable, StripTable, file_digest
from kirigami.inputs.targets import Target
from kirigami.units import KPA


@dataclass
class CalabashDesigns:
    """The calabash without removal (``first``) and with strips (``improved``), the strip flags per round."""

    target: Target
    first: Design
    improved: Design
    history: list
    R: float
    n_phi: int

    def improved_rows(self) -> pd.DataFrame:
        """design.csv: the improved design's rows, strips marked with the cells they are cut from."""
        return bulb_frame(self.improved.prediction, "body", n_phi=self.n_phi)

    def first_rows(self) -> pd.DataFrame:
        """design_first.csv: the rows of the design without removal."""
        return bulb_frame(self.first.prediction, "body")


def design_calabash(cfg: dict, target: Target, cells: CellTable, strip_table: StripTable | None = None,
                    name: str = "calabash") -> CalabashDesigns:
    """Eq. 1 without removal, then with strips in the rows the kirigami cannot reach alone (their strains Eq. 8's,
    or with ``strip_table``, ``removal.strip_model: supercell``, the supercell FE's); ``name`` names the designs."""
    spec = cfg["removal"]["calabash"]
    n_rows, n_phi = spec["rows"], spec["n_phi"]
    geometry, removal = Geometry.from_config(cfg["geometry"]), RemovalSettings.from_config(cfg["removal"])
    R = n_phi * geometry.L_mm / (2 * np.pi)
    settings = OptimiserSettings.from_config(cfg.get("designs", {}).get("optimisers", {}), removal.optimisers)
    first, improved, history = strip_design(name, target, cells, n_rows, n_phi, geometry, removal,
                                            strip_hoop(cfg, R), settings, strip_table=strip_table)
    return CalabashDesigns(target, first, improved, history, R, n_phi)


Rect = tuple[float, float, float, float]


def calabash_layout(d: CalabashDesigns, geometry: Geometry) -> tuple[Sheet, list[Rect]]:
    """The improved design's flat sheet and the strips cut out of it."""
    L, b = geometry.L_mm, geometry.slit_width_mm
    p = d.improved.prediction
    sheet = Sheet(L=L, b=b, delta2=geometry.delta2_over_L * L, H=p["H_mm"],
                  delta1=np.repeat(p["delta1_over_L"][:, None] * L, d.n_phi, axis=1))
    rects = strip_rects(p["H_mm"], p["delta1_over_L"] * L, p["w_e_mm"], p["strip"], d.n_phi, L, b)
    return sheet, rects


def calabash_mesh(d: CalabashDesigns) -> pv.PolyData:
    """The improved design's surface of revolution."""
    p = d.improved.prediction
    return shapes.axisymmetric_shape(p["r_mm"], p["z_mm"], float(p["z_top_mm"]))


def cut_record(sheet: Sheet, rects: list[Rect], n_slits: int) -> dict:
    """The cut pattern's counts and sizes: slits, removed regions and their area, the sheet's size."""
    return {"slits": n_slits, "removed_regions": len(rects),
            "removed_area_mm2": float(sum((x1 - x0) * (y1 - y0) for x0, y0, x1, y1 in rects)),
            "width_mm": sheet.width, "height_mm": sheet.height}


def _design_record(d: Design) -> dict:
    return {**runs_record(d), "shape_mismatch_mm": d.problem.shape_mismatch(d.u), "terms": d.problem.terms(d.u)}


def calabash_summary(d: CalabashDesigns, cfg: dict, paths: dict[str, str], cut: dict) -> dict:
    """The calabash's design_summary.json; ``paths``: the files read (``target``, ``cell_table``, and
    ``strip_table`` with ``removal.strip_model: supercell``), ``cut``: :func:`cut_record`."""
    target_path = paths["target"]
    p = d.improved.prediction
    R, target = d.R, d.target
    return {"name": d.improved.name, "kind": "axisymmetric + strips", "n_rows": d.improved.problem.n_rows,
            "n_phi": d.n_phi, "R_mm": R, "P_kPa": cfg["load"]["Pbar_N_per_mm"] / R / KPA,
            "target": {"path": str(target_path), "sha256": file_digest(target_path), "height_mm": target.height,
                       "r_max_over_R": float(target.points[:, 0].max() / R)},
            "strip_rule": cfg["removal"]["strip_rule"], "strip_model": cfg["removal"].get("strip_model", "eq8"),
            "reach_eps_phi": reach_eps(d.improved.problem.cells, cfg["removal"]["reach_fraction"]),
            "strip_rows": np.flatnonzero(p["strip"]).tolist(), "strip_flag_rounds": d.history,
            "eps_phi_e_range": eps_phi_e_range(p),
            "first": _design_record(d.first), "improved": _design_record(d.improved),
            "cut_pattern": cut, "tables": {k: table_record(paths[f"{k}_table"]) for k in ("cell", "strip")
                                           if f"{k}_table" in paths}}


def figure_record(d: CalabashDesigns) -> dict:
    """What the calabash figure draws: both designs' rows and mismatch, ``R``, rows and cells around."""
    return {"R_mm": d.R, "n_rows": d.improved.problem.n_rows, "n_phi": d.n_phi,
            "designs": {"first": profile_record(d.first), "improved": profile_record(d.improved)}}
