"""The squash (Fig. 4c-d, S16): first design (Eq. 1 bulb + Eq. 4 neck), improved (strips in the bulb, cells
removed at the neck's tip), bulb and neck optimised jointly, and the bulb with one constant ``w_e``.

:func:`design_squash` runs the designs and returns them; :func:`squash_layout` gives a design's flat sheet,
removed rectangles and rows; :func:`squash_summary` and :func:`figure_record` the records the pipeline writes.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd
import pyvista as pv

from kirigami.design import shapes
from kirigami.design.designs import Design
from kirigami.design.joint_squash import JointSquashProblem
from kirigami.design.neck import SquashShape, removed_columns, squash_shape
from kirigami.design.optimisers import OptimiserSettings, optimise
from kirigami.design.problems import PathProblem
from kirigami.inputs.sections import Geometry, RingSettings
from kirigami.design.silhouettes import mismatch_record
from kirigami.design.strip_rows import (RemovalSettings, bulb_frame, checked_design, eps_phi_e_range, profile_record,
                                        reach_eps, runs_record, strip_design, strip_rects)
from kirigami.models.strip_removal import strip_hoop
from kirigami.design.summary import table_record
from kirigami.design.turning import path_measures, straighten
from kirigami.geometry.sheet import Sheet
from kirigami.inputs.tables import CellTable, RingTable, StripTable, file_digest
from kirigami.inputs.targets import SquashTarget
from kirigami.units import KPA

log = logging.getLogger("kirigami")

#: the squash shapes compared (keys of ``mismatch_mm``), in the order of the log line
SHAPES = ("first", "strips_only", "improved", "joint_strips_only", "joint", "constant_w_e")
MISMATCH_MEASURE = ("silhouette_mm: outline of the balloon in its bending plane (bulb profile mirrored, union the "
                    "neck's tube), mean of the two mean distances between the outlines sampled every 0.5 mm; the "
                    "neck starts at the bulb's predicted top")


@dataclass
class SquashDesigns:
    """Every design of the squash, the shapes they predict and the shapes' mismatch to the target."""

    target: SquashTarget
    ring: RingTable
    R: float
    n_phi: int
    first_bulb: Design
    bulb: Design
    neck: Design
    joint: Design
    bulb_const: Design
    history: list
    joint_bulb: dict
    joint_neck: dict
    shapes: dict[str, SquashShape]
    mismatch: dict[str, dict]


def _joint(bulb: Design, neck: Design, settings: OptimiserSettings) -> tuple[Design, dict, dict]:
    """Bulb (with the same strip rows) and neck in one objective; the design and its two predictions."""
    prob = JointSquashProblem(bulb.problem, neck.problem, coupled=True)
    joint = Design("squash-joint", prob, optimise(prob, settings))
    ua, up = prob.split(joint.u)
    return joint, bulb.problem.predict(ua), neck.problem.predict(up)


def design_squash(cfg: dict, target: SquashTarget, cells: CellTable, ring: RingTable,
                  strip_table: StripTable | None = None) -> SquashDesigns:
    """The squash's designs: two steps (the paper: bulb by Eq. 1, neck by Eq. 4), joint, constant ``w_e``.

    With ``strip_table`` (``removal.strip_model: supercell``) the bulb's strip rows take the supercell FE's
    strains instead of Eq. 8; the constant-``w_e`` bulb (Fig. S16) keeps Eq. 8 (the table is the per-row rule's).
    """
    spec = cfg["removal"]["squash"]
    nb, nn, n_phi = spec["bulb_rows"], spec["neck_rows"], spec["n_phi"]
    geometry, removal = Geometry.from_config(cfg["geometry"]), RemovalSettings.from_config(cfg["removal"])
    L = geometry.L_mm
    R = n_phi * L / (2 * np.pi)
    hoop = strip_hoop(cfg, R)
    settings = OptimiserSettings.from_config(cfg.get("designs", {}).get("optimisers", {}), removal.optimisers)
    m_max = removal.max_removed_per_side
    if n_phi != cfg["ring"]["n_cells"]:
        log.warning("squash: the neck's rows (%d cells around) turn as the %d-cell ring of the ring table (the "
                    "paper's approximation; not FE-checked here)", n_phi, cfg["ring"]["n_cells"])
    neck = checked_design("squash-neck", PathProblem(target.neck, ring, nn, n_phi, L, cells), settings)
    neck.kept_u, neck.smoothness = straighten(neck.problem, neck.runs[neck.best].u, settings,
                                              neck.runs[neck.best].objective)
    first_b, bulb, history = strip_design("squash-bulb", target.bulb, cells, nb, n_phi, geometry, removal, hoop,
                                          settings, strip_table=strip_table)
    joint, jb, jn = _joint(bulb, neck, settings)
    _, bulb_c, _ = strip_design("squash-bulb-constant-w_e", target.bulb, cells, nb, n_phi, geometry, removal, hoop,
                                settings, first=first_b, w_e_const=removal.constant_w_e_mm)

    def shape(b: dict, n: dict, m: int) -> SquashShape:
        return squash_shape(b, n, R, n_phi, hoop, target, m)

    sq = {"first": shape(first_b.prediction, neck.prediction, 0),
          "strips_only": shape(bulb.prediction, neck.prediction, 0),
          "improved": shape(bulb.prediction, neck.prediction, m_max),
          "joint_strips_only": shape(jb, jn, 0), "joint": shape(jb, jn, m_max),
          "constant_w_e": shape(bulb_c.prediction, neck.prediction, m_max)}
    mm = {k: mismatch_record(sq[k], target) for k in SHAPES}
    return SquashDesigns(target, ring, R, n_phi, first_b, bulb, neck, joint, bulb_c, history, jb, jn, sq, mm)


# --------------------------------------------------------------------------- sheets and rows


@dataclass
class SquashLayout:
    """A squash design's flat sheet (bulb rows, then neck rows), its removed rectangles and its rows."""

    sheet: Sheet
    removed: list[tuple[float, float, float, float]]
    rows: pd.DataFrame
    removed_cells: list[list[int]]


def squash_sheet(bulb_pred: dict, neck_pred: dict, shape: SquashShape, geometry: Geometry, ring: RingSettings,
                 n_phi: int) -> tuple[Sheet, list, np.ndarray, list[list[int]]]:
    """The squash's flat sheet (bulb rows, then neck rows) and its removed rectangles (strips, cells)."""
    L, b = geometry.L_mm, geometry.slit_width_mm
    nb, nn = len(bulb_pred["H_mm"]), len(neck_pred["x_mm"])
    H = np.r_[bulb_pred["H_mm"], np.full(nn, ring.H_over_L * L)]
    d1 = np.vstack([np.repeat(bulb_pred["delta1_over_L"][:, None] * L, n_phi, axis=1),
                    np.repeat(neck_pred["delta1_over_L"][:, None] * L, n_phi, axis=1)])
    stiff = np.asarray(neck_pred["stiff_column"])
    ring_rows = np.flatnonzero(stiff >= 0)
    d1[nb + ring_rows, stiff[ring_rows]] = ring.stiff_delta1_over_L * L
    sheet = Sheet(L=L, b=b, delta2=geometry.delta2_over_L * L, H=H, delta1=d1)
    strips = np.asarray(bulb_pred.get("strip", np.zeros(nb, bool)))
    rects = strip_rects(bulb_pred["H_mm"], bulb_pred["delta1_over_L"] * L,
                        np.asarray(bulb_pred.get("w_e_mm", np.zeros(nb))), strips, n_phi, L, b)
    Y = sheet.row_bottoms
    cells_removed = []
    for i, m in enumerate(shape.removed_per_side):
        cols = removed_columns(max(int(stiff[i]), 0), n_phi, int(m))  # a uniform row: about column 0
        cells_removed.append(cols)
        for c in cols:
            rects.append((c * L, float(Y[nb + i]), (c + 1) * L, float(Y[nb + i + 1])))
    return sheet, rects, stiff, cells_removed


def squash_frame(bulb_pred: dict, neck_pred: dict, shape: SquashShape, stiff: np.ndarray,
                 cells_removed: list[list[int]], n_phi: int, R: float, L: float) -> pd.DataFrame:
    """design.csv of a squash: bulb rows (strips marked) then neck rows (removed cells marked), base to tip."""
    b = bulb_frame(bulb_pred, n_phi=n_phi)
    b["x_mm"] = 0.0
    nn = len(neck_pred["x_mm"])
    line = shape.neck_centre_line()[1:]
    H = neck_pred["h_mm"] / (1 + neck_pred["eps_z"])
    n = pd.DataFrame({
        "index": len(b) + np.arange(nn), "part": "neck", "H_mm": H, "H_over_L": H / L, "delta1_over_L": neck_pred["delta1_over_L"], "phi_rad": neck_pred["phi_rad"],
        "stiff_column": stiff, "row": np.where(neck_pred["straight"], "uniform", "ring"),
        "beta_rad": neck_pred["beta_rad"], "eps_z": neck_pred["eps_z"],
        "eps_phi_kirigami": neck_pred.get("eps_phi", np.full(nn, np.nan)),
        "removed_cells": [" ".join(map(str, c)) for c in cells_removed], "n_removed_cells": [len(c) for c in cells_removed],
        "eps_phi": shape.neck_radius / R - 1, "h_mm": neck_pred["h_mm"],
        "theta_rad": neck_pred["theta_rad"], "r_mm": shape.neck_radius, "x_mm": line[:, 0], "z_mm": line[:, 1]})
    return pd.concat([b, n], ignore_index=True)


def squash_layout(d: SquashDesigns, which: str, geometry: Geometry, ring: RingSettings) -> SquashLayout:
    """The layout of the ``first``, ``improved`` or ``joint`` squash design."""
    bulb, neck = {"first": (d.first_bulb.prediction, d.neck.prediction),
                  "improved": (d.bulb.prediction, d.neck.prediction), "joint": (d.joint_bulb, d.joint_neck)}[which]
    s = d.shapes[which]
    sheet, rects, stiff, removed = squash_sheet(bulb, neck, s, geometry, ring, d.n_phi)
    frame = squash_frame(bulb, neck, s, stiff, removed, d.n_phi, d.R, geometry.L_mm)
    return SquashLayout(sheet, rects, frame, removed)


def squash_mesh(s: SquashShape) -> pv.PolyData:
    """The bulb's surface of revolution and the neck's tube (from the bulb's top), one PolyData."""
    b = s.bulb
    bulb = shapes.axisymmetric_shape(b["r_mm"], b["z_mm"], float(b["z_top_mm"]))
    line = s.neck_centre_line()
    neck = shapes.tube_surface(line[:, 0], line[:, 1], np.r_[s.neck_radius[0], s.neck_radius])
    return bulb.append_polydata(neck)


# --------------------------------------------------------------------------- records


def squash_summary(d: SquashDesigns, cfg: dict, paths: dict[str, str], improved: SquashLayout, n_slits: int) -> dict:
    """The squash's design_summary.json: sizes, strip and removed-cell rows, every design's runs and mismatch.

    ``paths``: the files read (``target``, ``cell_table``, ``ring_table``); ``improved``: the layout of the
    improved design, whose cut pattern has ``n_slits`` slits.
    """
    target_path = paths["target"]
    spec = cfg["removal"]["squash"]
    target, R, bulb, neck, joint = d.target, d.R, d.bulb, d.neck, d.joint
    neck_prob, joint_prob = neck.problem, joint.problem
    turn = target.neck.max_curvature() * neck_prob.H * (1 + float(np.nanmax(d.ring.eps_z[d.ring.converged])))
    two_step_u = np.concatenate([bulb.u, neck.u])
    const = cfg["removal"]["constant_w_e_mm"]
    removed = improved.removed_cells
    return {
        "name": "squash", "kind": "axisymmetric bulb (Eq. 1) + path neck (Eq. 4), then removal",
        "bulb_rows": spec["bulb_rows"], "neck_rows": spec["neck_rows"], "n_phi": d.n_phi, "R_mm": R,
        "P_kPa": cfg["load"]["Pbar_N_per_mm"] / R / KPA,
        "target": {"path": str(target_path), "sha256": file_digest(target_path), "bulb_height_mm": target.bulb.height,
                   "neck_length_mm": target.neck.length, "bulb_r_max_over_R": float(target.bulb.points[:, 0].max() / R),
                   "neck_tip_r_over_R": float(target.neck_radius[-1] / R), "neck_max_turn_per_row_rad": turn},
        "dtheta_max_rad": d.ring.dtheta_max, "ring_n_cells": cfg["ring"]["n_cells"],
        "strip_rule": cfg["removal"]["strip_rule"], "strip_model": cfg["removal"].get("strip_model", "eq8"),
        "reach_eps_phi": reach_eps(bulb.problem.cells,
                                                                               cfg["removal"]["reach_fraction"]),
        "strip_rows": np.flatnonzero(bulb.prediction["strip"]).tolist(), "strip_flag_rounds": d.history,
        "eps_phi_e_range": eps_phi_e_range(bulb.prediction),
        "neck_removed_cells": {int(i): c for i, c in enumerate(removed) if c},
        "neck_removed_rows": [int(i) for i, c in enumerate(removed) if c],
        "mismatch_mm": d.mismatch, "mismatch_measure": MISMATCH_MEASURE,
        "first_bulb": {**runs_record(d.first_bulb),
                       "shape_mismatch_mm": d.first_bulb.problem.shape_mismatch(d.first_bulb.u)},
        "improved_bulb": {**runs_record(bulb), "shape_mismatch_mm": bulb.problem.shape_mismatch(bulb.u)},
        "constant_w_e": {**runs_record(d.bulb_const), "w_e_mm": const,
                         "shape_mismatch_mm": d.bulb_const.problem.shape_mismatch(d.bulb_const.u)},
        "neck": {**runs_record(neck), "terms": neck_prob.terms(neck.u), "path_measures": path_measures(neck_prob, neck.u),
                 "straight_rows": int(neck.prediction["straight"].sum())},
        "joint": {**runs_record(joint), "two_step_objective_mm": float(joint_prob.objective(two_step_u)),
                  "terms": joint_prob.terms(joint.u), "two_step_terms": joint_prob.terms(two_step_u)},
        "cut_pattern": {"slits": n_slits, "removed_regions": len(improved.removed), "width_mm": improved.sheet.width,
                        "height_mm": improved.sheet.height},
        "tables": {k: table_record(paths[f"{k}_table"]) for k in ("cell", "ring", "strip") if f"{k}_table" in paths}}


def figure_record(d: SquashDesigns, constant_w_e_mm: float) -> dict:
    """What the squash figure draws: the first, improved and joint shapes, their mismatch, the S16 bulbs."""
    return {"R_mm": d.R, "n_phi": d.n_phi, "constant_w_e_mm": constant_w_e_mm,
            "shapes": {k: d.shapes[k].record() for k in ("first", "improved", "joint")}, "mismatch_mm": d.mismatch,
            "bulbs": {"per_row": profile_record(d.bulb), "constant": profile_record(d.bulb_const)}}
