r"""The FE check of a path design (issue 19): segments of its rows as ring columns against the ring table.

A path design predicts its centre line by Eqs. 5-6 from each row's turning ``beta^i`` and length
``h^i = H (1 + eps_z^i)``, both read off the tables as if the row's neighbours were the same as itself.
:func:`check_segment` stacks the rows ``[first, stop)`` in one ring column
(:mod:`kirigami.models.ring_column`) and gives, per row, the FE turning and ``eps_z`` beside the table's,
and the end-position error of the segment's centre line,

.. math::

    e = |P_\mathrm{FE} - P_\mathrm{table}|,\quad P = \sum_i h^i (\sin\theta^i, \cos\theta^i),

``theta^i`` of Eqs. 5-6 started at the design's direction at the segment's base.  The columns are solved
on a coarsened mesh; :func:`mesh_reference` solves the ring model on the same mesh at one ``d`` of the
ring table, and ``*_fe_mesh`` divides the coarsening's error out (the FE value times the ring table's
over the coarse ring's).  :func:`whole_path` carries the segments over the whole design: rows in a
segment take its FE values, the other ring rows the mean FE-to-table ratio of the ``bulk`` segment's
rows, uniform rows their table values (no stiff cell: no turn).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from kirigami.design.forward import path_rows
from kirigami.models.ring import solve_ring
from kirigami.models.ring_column import solve_ring_column

log = logging.getLogger("kirigami")

PATH_COLUMNS = ("index", "H_mm", "H_over_L", "delta1_over_L", "row", "stiff_column", "beta_rad", "eps_z", "h_mm",
                "theta_rad")


class PathCheckError(ValueError):
    """A segment the path check cannot take (rows outside the path, removed cells)."""


@dataclass(frozen=True)
class PathCheckSettings:
    """The config's ``path_check`` section: segments per design, the bulk segment, mesh factor, load steps."""

    segments: dict = field(default_factory=dict)   # design -> {segment: [first, stop)}
    bulk: dict = field(default_factory=dict)       # design -> the segment whose ratio the uncovered ring rows take
    mesh_factor: float = 2.0
    load_steps: int | None = None
    reference_delta1_over_L: float = 0.02
    correct: dict = field(default_factory=dict)    # design -> the segment whose junction is corrected
    correct_above_mm: float = 2.0

    @classmethod
    def from_config(cls, section: dict) -> "PathCheckSettings":
        return cls(segments={k: dict(v) for k, v in section.get("segments", {}).items()},
                   bulk=dict(section.get("bulk", {})), mesh_factor=float(section.get("mesh_factor", 2.0)),
                   load_steps=section.get("load_steps"),
                   reference_delta1_over_L=float(section.get("reference_delta1_over_L", 0.02)),
                   correct=dict(section.get("correct", {})),
                   correct_above_mm=float(section.get("correct_above_mm", 2.0)))


def path_design_rows(design_csv) -> pd.DataFrame:
    """The path rows of a design (``row`` is ``ring`` or ``uniform``: the hook's all, the squash's neck), by index."""
    d = pd.read_csv(design_csv).sort_values("index").reset_index(drop=True)
    missing = [c for c in PATH_COLUMNS if c not in d]
    if missing:
        raise PathCheckError(f"{design_csv}: no column {missing}; the path check needs a path design's table")
    return d[d["row"].isin(["ring", "uniform"])].reset_index(drop=True)


def segment_rows(rows: pd.DataFrame, first: int, stop: int, where: str) -> pd.DataFrame:
    """Rows ``first <= index < stop``, all path rows without removed cells."""
    seg = rows[(rows["index"] >= first) & (rows["index"] < stop)]
    if len(seg) != stop - first or stop - first < 1:
        raise PathCheckError(f"{where} = [{first}, {stop}): rows outside the design's path rows "
                             f"{int(rows['index'].min())}..{int(rows['index'].max())}")
    if "n_removed_cells" in seg and (seg["n_removed_cells"].fillna(0) > 0).any():
        raise PathCheckError(f"{where} = [{first}, {stop}): rows with removed cells; the ring column holds whole rings")
    return seg


def mesh_reference(cfg: dict, settings: PathCheckSettings, ring_table: pd.DataFrame) -> dict:
    """The ring model at ``reference_delta1_over_L`` on the check's mesh against the ring table's: the
    coarsening's convergence check, and the ratios ``*_fe_mesh`` use."""
    d = settings.reference_delta1_over_L
    row = ring_table[np.isclose(ring_table.delta1_over_L, d)]
    if row.empty:
        raise PathCheckError(f"path_check.reference_delta1_over_L = {d:g} is not a point of the ring table "
                             f"({sorted(ring_table.delta1_over_L.tolist())})")
    coarse = {**cfg, "mesh": {**cfg["mesh"], **{k: cfg["mesh"][k] * settings.mesh_factor
                                                 for k in ("size_slit_mm", "size_panel_mm", "size_hinge_mm")}}}
    rec = solve_ring(coarse, d)
    if not rec["converged"]:
        raise RuntimeError(f"the reference ring d = {d:g} on the path check's mesh did not converge: {rec['reason']}")
    t = row.iloc[0]
    return {"delta1_over_L": d, "mesh_factor": settings.mesh_factor, "unknowns": rec["unknowns"],
            "dtheta_coarse_rad": rec["dtheta_rad"], "dtheta_table_rad": float(t.dtheta_rad),
            "eps_z_coarse": rec["eps_z"], "eps_z_table": float(t.eps_z),
            "dtheta_ratio": float(t.dtheta_rad) / rec["dtheta_rad"], "eps_z_ratio": float(t.eps_z) / rec["eps_z"],
            "solve_s": rec["solve_s"]}


def end_point(h, beta, theta0: float) -> np.ndarray:
    """The end of a centre line of rows ``(h, beta)`` by Eqs. 5-6, started in the direction ``theta0``."""
    x, z, _ = path_rows(h, beta)
    c, s = np.cos(theta0), np.sin(theta0)
    return np.array([c * x[-1] + s * z[-1], -s * x[-1] + c * z[-1]])


def check_segment(cfg: dict, name: str, segment: str, rows: pd.DataFrame, span, n_phi: int,
                  settings: PathCheckSettings, mesh: dict) -> tuple[pd.DataFrame | None, dict]:
    """The ring column of rows ``span = [first, stop)`` of design ``name``: ``(per-row table, summary)``."""
    seg = segment_rows(rows, int(span[0]), int(span[1]), f"path_check.segments.{name}.{segment}")
    stiff = np.where(seg["row"] == "ring", seg["stiff_column"].fillna(-1), -1).astype(int)
    res = solve_ring_column(cfg, seg["H_over_L"], seg["delta1_over_L"], stiff, n_phi, settings.mesh_factor,
                            settings.load_steps)
    rec = res.record
    summary = {"design": name, "segment": segment, "rows": [int(span[0]), int(span[1])], "n_phi": int(n_phi),
               **{k: rec[k] for k in ("converged", "reason", "unknowns", "triangles", "newton_iterations",
                                      "mesh_factor", "setup_s", "solve_s")}}
    if not rec["converged"]:
        return None, summary
    fe = rec["rows"]
    f = pd.DataFrame({"design": name, "segment": segment, "index": seg["index"].to_numpy(), "row": seg["row"].to_numpy(),
                      "delta1_over_L": seg["delta1_over_L"].to_numpy(), "stiff_column": stiff,
                      "dtheta_table_rad": seg["beta_rad"].to_numpy(), "dtheta_fe_rad": fe["dtheta_rad"],
                      "eps_z_table": seg["eps_z"].to_numpy(), "eps_z_fe": fe["eps_z"], "eps_phi_fe": fe["eps_phi"]})
    f["dtheta_fe_mesh_rad"] = f.dtheta_fe_rad * mesh["dtheta_ratio"]
    f["eps_z_fe_mesh"] = f.eps_z_fe * mesh["eps_z_ratio"]
    f["dtheta_error_rad"] = f.dtheta_fe_mesh_rad - f.dtheta_table_rad
    f["eps_z_error"] = f.eps_z_fe_mesh - f.eps_z_table
    H = seg["H_mm"].to_numpy()
    theta0 = float(seg["theta_rad"].iloc[0] - seg["beta_rad"].iloc[0] / 2.0)
    p_table = end_point(H * (1 + f.eps_z_table), f.dtheta_table_rad, theta0)
    p_raw = end_point(H * (1 + f.eps_z_fe), f.dtheta_fe_rad, theta0)
    p_fe = end_point(H * (1 + f.eps_z_fe_mesh), f.dtheta_fe_mesh_rad, theta0)
    summary.update({"end_table_mm": p_table.tolist(), "end_fe_mm": p_fe.tolist(),
                    "end_error_mm": float(np.hypot(*(p_fe - p_table))),
                    "end_error_unscaled_mm": float(np.hypot(*(p_raw - p_table))),
                    "turn_table_rad": float(f.dtheta_table_rad.sum()), "turn_fe_rad": float(f.dtheta_fe_mesh_rad.sum())})
    log.info("path check %s %s rows [%d, %d): end error %.3g mm (turn %.4g rad FE, %.4g table)", name, segment,
             span[0], span[1], summary["end_error_mm"], summary["turn_fe_rad"], summary["turn_table_rad"])
    return f, summary


def whole_path(rows: pd.DataFrame, frame: pd.DataFrame, bulk: str | None) -> dict:
    """The design's end point with the segments' FE rows (module docstring) against the tables'."""
    beta, eps = rows["beta_rad"].to_numpy(float).copy(), rows["eps_z"].to_numpy(float).copy()
    ring = (rows["row"] == "ring").to_numpy()
    out = {"bulk_segment": bulk}
    if bulk is not None:
        b = frame[(frame.segment == bulk) & (frame.row == "ring")]
        rb, re = float(np.mean(b.dtheta_fe_mesh_rad / b.dtheta_table_rad)), float(np.mean(b.eps_z_fe_mesh / b.eps_z_table))
        beta[ring], eps[ring] = beta[ring] * rb, eps[ring] * re
        out.update({"bulk_dtheta_ratio": rb, "bulk_eps_z_ratio": re})
    pos = rows["index"].searchsorted(frame["index"].to_numpy())
    beta[pos], eps[pos] = frame.dtheta_fe_mesh_rad.to_numpy(), frame.eps_z_fe_mesh.to_numpy()
    H = rows["H_mm"].to_numpy(float)
    theta0 = float(rows["theta_rad"].iloc[0] - rows["beta_rad"].iloc[0] / 2.0)
    p_table = end_point(H * (1 + rows["eps_z"].to_numpy(float)), rows["beta_rad"].to_numpy(float), theta0)
    p_fe = end_point(H * (1 + eps), beta, theta0)
    out.update({"end_table_mm": p_table.tolist(), "end_fe_mm": p_fe.tolist(),
                "end_error_mm": float(np.hypot(*(p_fe - p_table)))})
    return out


def check_path(cfg: dict, name: str, design_csv, n_phi: int, settings: PathCheckSettings, mesh: dict) -> dict:
    """Every segment of design ``name``: ``{"frame": per-row table or None, "record": path_check.json, "rows": the
    design's path rows}``."""
    rows = path_design_rows(design_csv)
    for segment, span in settings.segments.get(name, {}).items():  # every segment valid before any solve
        segment_rows(rows, int(span[0]), int(span[1]), f"path_check.segments.{name}.{segment}")
    bulk = settings.bulk.get(name)
    for key, value in (("bulk", bulk), ("correct", settings.correct.get(name))):
        if value is not None and value not in settings.segments.get(name, {}):
            raise PathCheckError(f"path_check.{key}.{name} = {value!r} is not one of its segments "
                                 f"{sorted(settings.segments.get(name, {}))}")
    frames, segments = [], []
    for segment, span in settings.segments.get(name, {}).items():
        f, s = check_segment(cfg, name, segment, rows, span, n_phi, settings, mesh)
        segments.append(s)
        if f is not None:
            frames.append(f)
    ok = len(frames) == len(segments) and bool(frames)
    frame = pd.concat(frames, ignore_index=True) if frames else None
    record = {"design": name, "n_phi": int(n_phi), "converged": ok, "mesh_reference": mesh, "segments": segments,
              "turning": "dtheta = -(a(Y_top) - a(Y_bottom)) / (R lam_phi) per row (the ring model's); *_fe_mesh: "
                         "times the ring table's over the ring on the check's mesh (mesh_reference)"}
    record["whole_path"] = whole_path(rows, frame, bulk) if ok else None
    record["path_check_end_error_mm"] = record["whole_path"]["end_error_mm"] if ok else None
    return {"frame": frame, "record": record, "rows": rows}


def path_summary(record: dict) -> dict:
    """What a path-checked design's ``summary.json`` carries: ``path_check_end_error_mm`` (the whole design's
    end point from the segments' FE rows against the tables', mm) and each segment's end error and turns."""
    c = record.get("correction") or {}
    return {"path_check_end_error_mm": record["path_check_end_error_mm"],
            "path_check_end_error_corrected_mm": c.get("end_error_after_mm"),
            "path_check": {"whole_path": record["whole_path"],
                           "correction": {k: v for k, v in c.items() if k != "segment_after"} or None,
                           "segments": [{k: s.get(k) for k in ("segment", "rows", "end_error_mm", "turn_fe_rad",
                                                               "turn_table_rad")} for s in record["segments"]]}}
