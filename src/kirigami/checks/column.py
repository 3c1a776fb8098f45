"""The column check of an axisymmetric design (DESIGN.md section 8): its rows stacked in one column FE
against the superposition of single rows the design assumes.

:func:`check_design` solves the column of a design's rows (:func:`design_rows`) and returns, with the
solve, the per-row table of :func:`compare` and the summary numbers: ``column_check_max_mm`` and
``column_check_rms_mm`` are the largest and the root-mean-square distance

    d^i = |(r^i, z^i)_FE - (r^i, z^i)_superposition|

over the rows.  Nothing is written here (the pipeline writes the tables and the VTU files).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from kirigami.design.forward import axisymmetric_rows, polyline_distance
from kirigami.geometry.mesh import MeshSizes, mesh_sheet
from kirigami.models import cell
from kirigami.models.column import ColumnResult, column_sheet, solve_column, strip_rectangles

log = logging.getLogger("kirigami")

DESIGN_COLUMNS = ("index", "H_mm", "H_over_L", "delta1_over_L", "eps_z", "eps_phi", "r_mm", "z_mm")


@dataclass(frozen=True)
class ColumnSettings:
    """The config's ``column`` section: designs checked, row slices, mesh factors, top, reference cells, steps."""

    designs: tuple[str, ...] = ()
    row_ranges: dict = field(default_factory=dict)
    mesh_factor: float = 1.0
    top: str = "flat"
    reference_cells: bool = False
    load_steps: int | None = None
    mesh_factors: dict = field(default_factory=dict)

    @classmethod
    def from_config(cls, column: dict) -> "ColumnSettings":
        """From the (validated) ``column`` section; absent optional keys take the defaults above."""
        return cls(designs=tuple(column.get("designs", ())), row_ranges=dict(column.get("row_ranges", {})),
                   mesh_factor=column.get("mesh_factor", 1.0), top=column.get("top", "flat"),
                   reference_cells=column.get("reference_cells", False), load_steps=column.get("load_steps"),
                   mesh_factors=dict(column.get("mesh_factors", {})))

    def mesh_factor_of(self, name: str) -> float:
        """Design ``name``'s mesh factor: ``mesh_factors[name]``, else ``mesh_factor``."""
        return float(self.mesh_factors.get(name, self.mesh_factor))


@dataclass
class ColumnCheck:
    """A design's column check: its summary (``column_check.json``), the per-row table (``column_check.csv``,
    ``None`` when the column did not converge) and the solve (for the VTU files)."""

    summary: dict
    frame: pd.DataFrame | None
    result: ColumnResult

    @property
    def converged(self) -> bool:
        return bool(self.summary["converged"])


def reference_cells(cfg: dict, H_over_L, delta1_over_L, mesh_factor: float, strip_width_mm=None) -> list[dict]:
    """Each distinct row as a periodic cell on the column's mesh sizes (superposition without table
    interpolation); a strip row as a periodic pair of cells, the strip in the first."""
    H_over_L, delta1_over_L = np.atleast_1d(H_over_L), np.atleast_1d(delta1_over_L)
    strips = np.zeros(H_over_L.size) if strip_width_mm is None else np.atleast_1d(strip_width_mm)
    sizes = MeshSizes.from_config(cfg["mesh"], mesh_factor)
    out, seen = [], {}
    for H, d, w in zip(H_over_L, delta1_over_L, strips):
        key = (round(float(H), 9), round(float(d), 9), round(float(w), 9))
        if key not in seen:
            removed = strip_rectangles(cfg, [H], [d], [w])
            sheet = column_sheet(cfg, [H], [d], n_cols=2 if removed else 1)
            sm = mesh_sheet(sheet, periodic_y=True, removed=removed, **sizes.as_kwargs())
            rec = cell.solve_cell(cfg, float(H), float(d), sheet_mesh=sm)
            seen[key] = {"eps_z": rec["eps_z"], "eps_phi": rec["eps_phi"], "converged": rec["converged"]}
        out.append(seen[key])
    return out


def compare(sup, fe_rows: dict, R: float, ref: list[dict] | None = None) -> pd.DataFrame:
    """Per-row table: superposition ``r, z`` (the design's rows ``sup``) against the column FE's, and their
    difference; with ``ref`` (cells solved on the column's mesh) also that superposition."""
    d = sup
    frame = pd.DataFrame({
        "index": d["index"].to_numpy(), "H_over_L": d["H_over_L"].to_numpy(),
        "delta1_over_L": d["delta1_over_L"].to_numpy(),
        "eps_phi_sup": d["eps_phi"].to_numpy(), "eps_z_sup": d["eps_z"].to_numpy(),
        "eps_phi_fe": fe_rows["eps_phi"], "eps_z_fe": fe_rows["eps_z"],
        "r_sup_mm": d["r_mm"].to_numpy(), "z_sup_mm": d["z_mm"].to_numpy(),
        "r_fe_mm": fe_rows["r_mm"], "z_fe_mm": fe_rows["z_mm"],
    })
    frame["dr_mm"] = frame.r_fe_mm - frame.r_sup_mm
    frame["dz_mm"] = frame.z_fe_mm - frame.z_sup_mm
    frame["distance_mm"] = np.hypot(frame.dr_mm, frame.dz_mm)
    sup_line = np.column_stack([np.r_[frame.r_sup_mm.iloc[0], frame.r_sup_mm, frame.r_sup_mm.iloc[-1]],
                                np.r_[0.0, frame.z_sup_mm, _z_top(d)]])
    frame["distance_to_profile_mm"] = polyline_distance(frame[["r_fe_mm", "z_fe_mm"]].to_numpy(), sup_line)
    if ref is not None:
        ez = np.array([np.nan if c["eps_z"] is None else c["eps_z"] for c in ref])
        ep = np.array([np.nan if c["eps_phi"] is None else c["eps_phi"] for c in ref])
        r, z, _ = axisymmetric_rows(d["H_mm"].to_numpy(), ez, ep, R)
        frame["eps_phi_ref"], frame["eps_z_ref"] = ep, ez
        frame["r_ref_mm"], frame["z_ref_mm"] = r, z
        frame["distance_ref_mm"] = np.hypot(frame.r_fe_mm - r, frame.z_fe_mm - z)
    return frame


def _z_top(sup) -> float:
    """The superposition's top: ``sum H^i (1 + eps_z^i)``."""
    h = sup["H_mm"].to_numpy() * (1 + sup["eps_z"].to_numpy())
    return float(h.sum())


def _rms(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x**2)))


def design_rows(design_csv, rows=None) -> pd.DataFrame:
    """The design's rows (``design.csv``), optionally the slice ``rows = [first, stop)`` with its ``z``
    counted from the slice's base (recorded in ``attrs["rows"]``); a design with a ``part`` column
    (the squash) defaults to its ``bulb`` rows."""
    d = pd.read_csv(design_csv).sort_values("index").reset_index(drop=True)
    for col in DESIGN_COLUMNS:
        if col not in d:
            raise ValueError(f"{design_csv}: no column {col!r}; the column check needs an axisymmetric design table")
    if rows is None and "part" in d and (d["part"] == "bulb").any() and (d["part"] != "bulb").any():
        bulb = np.flatnonzero(d["part"] == "bulb")  # a squash: its axisymmetric bulb
        rows = (int(bulb[0]), int(bulb[-1]) + 1)
    if rows is not None:
        a, b = int(rows[0]), int(rows[1])
        if not 0 <= a < b <= len(d):
            raise ValueError(f"rows [{a}, {b}) are not inside the {len(d)} rows of {design_csv}")
        base = float((d["H_mm"] * (1 + d["eps_z"])).iloc[:a].sum())
        d = d.iloc[a:b].copy()
        d["z_mm"] -= base
        d.attrs["rows"] = [a, b]
    return d


def strip_widths(d: pd.DataFrame) -> np.ndarray:
    """Per row the width ``2 w_e`` of its removed strip, 0 for a row without (or a design without strips)."""
    if "strip_removed" in d and "strip_width_mm" in d:
        return np.where(d["strip_removed"].astype(bool), d["strip_width_mm"], 0.0)
    return np.zeros(len(d))


def check_design(cfg: dict, name: str, design_csv, n_phi: int, settings: ColumnSettings, rows=None) -> ColumnCheck:
    """The column FE of design ``name`` held against its superposition; writes nothing.

    ``settings`` is the config's ``column`` section (:class:`ColumnSettings`); ``rows`` an optional slice
    ``[first, stop)`` of the design's rows.  The summary's headline numbers ``column_check_max_mm`` and
    ``column_check_rms_mm`` are the largest and the root-mean-square distance between each row's point
    ``(r^i, z^i)`` from the column FE and from superposition (the design's).  A column that does not
    converge has them ``None`` and no table.
    """
    d = design_rows(design_csv, rows)
    Hl, dl = d["H_over_L"].to_numpy(), d["delta1_over_L"].to_numpy()
    strips = strip_widths(d)
    removed = strip_rectangles(cfg, Hl, dl, strips)
    factor = settings.mesh_factor_of(name)
    res = solve_column(cfg, Hl, dl, n_phi, mesh_factor=factor, removed=removed, top=settings.top,
                       load_steps=settings.load_steps)
    rec = res.record
    summary = {"name": name, "n_rows": int(len(d)), "n_phi": int(n_phi), "R_mm": res.problem.R,
               "converged": rec["converged"], "reason": rec["reason"], "unknowns": rec["unknowns"],
               "newton_iterations": rec["newton_iterations"], "mesh_factor": factor, "top": rec["top"],
               "rows": d.attrs.get("rows"),
               "strip_rows": int(np.count_nonzero(strips)),
               "design": str(design_csv),
               "solve_s": rec["solve_s"], "setup_s": rec["setup_s"], "path": rec["path"],
               "distance": "per row, |(r, z)_FE - (r, z)_superposition|; r = R mean(lam_phi) over the row, "
                           "z = middle of the row's extent"}
    if not rec["converged"]:
        summary.update({"column_check_max_mm": None, "column_check_rms_mm": None})
        return ColumnCheck(summary, None, res)
    ref = reference_cells(cfg, Hl, dl, factor, strips) if settings.reference_cells else None
    fe = res.problem.rows(res.z)
    frame = compare(d, fe, res.problem.R, ref)
    summary.update(distances(frame, res, d))
    log.info("column check %s: max %.3g mm, rms %.3g mm", name, summary["column_check_max_mm"],
             summary["column_check_rms_mm"])
    return ColumnCheck(summary, frame, res)


def distances(frame: pd.DataFrame, res: ColumnResult, sup: pd.DataFrame) -> dict:
    """The check's summary numbers from the per-row table: max and rms distances (to the rows' points, to the
    superposition's profile, to the cells on the column's mesh), the tops, the volume and the FE meridian."""
    fe, e = res.record["rows"], res.problem.edge_state(res.z)
    out = {
        "column_check_max_mm": float(frame.distance_mm.max()),
        "column_check_rms_mm": _rms(frame.distance_mm),
        "column_check_profile_max_mm": float(frame.distance_to_profile_mm.max()),
        "column_check_profile_rms_mm": _rms(frame.distance_to_profile_mm),
        "dr_max_mm": float(frame.dr_mm.abs().max()), "dz_max_mm": float(frame.dz_mm.abs().max()),
        "z_top_fe_mm": fe["z_top_mm"], "z_top_sup_mm": _z_top(sup),
        "volume_fe_mm3": res.record["volume_mm3"],
        "profile": {"Y_mm": e["Y"].tolist(), "r_mm": e["r"].tolist(),
                    "z_mm": res.problem.integrals(res.z, e["Y"])["z"].tolist()},
    }
    if "distance_ref_mm" in frame:
        out["column_check_ref_max_mm"] = float(frame.distance_ref_mm.max())
        out["column_check_ref_rms_mm"] = _rms(frame.distance_ref_mm)
    return out


def summary_with_check(design_summary: dict, check: dict | None, loop: dict | None = None) -> dict:
    """A design's ``summary.json``: its own summary, plus the column check's distances when it has one,
    plus the FE-true loop's (``fe_loop.json``) when it ran.

    ``column_check_max_mm`` / ``column_check_rms_mm``: max and rms over the rows of
    ``|(r, z)_FE - (r, z)_superposition|``; ``column_check`` the rest of the check's scalars (``None`` for
    a design that is not column-checked).  ``fe_target_max_mm`` / ``fe_target_rms_mm``: the kept FE-true
    iterate's FE rows (and top) against the target, ``fe_target_before`` the table design's, ``fe_loop``
    every iteration, ``fe_loop_s`` its cost.
    """
    out = dict(design_summary)
    if check is None:
        out["column_check"] = None
        return out
    out["column_check_max_mm"] = check["column_check_max_mm"]
    out["column_check_rms_mm"] = check["column_check_rms_mm"]
    out["column_check"] = {k: v for k, v in check.items() if not isinstance(v, (list, dict))}
    if loop is not None:
        out["fe_target_max_mm"], out["fe_target_rms_mm"] = loop["fe_target_max_mm"], loop["fe_target_rms_mm"]
        out["fe_target_before"] = loop["before"]
        out["fe_loop"] = {k: loop[k] for k in ("kept_iteration", "iterations", "settings", "method", "history")}
        out["fe_loop_s"] = loop["fe_loop_s"]
    return out
