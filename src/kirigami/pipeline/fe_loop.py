"""The FE-true stage (rule ``fe_loop``): close a column-checked design against its column FE.

Reads the design's rows (``design.csv``, the squash's bulb slice), its column check (the FE of the table
design: iteration 0 of the loop), the target and the cell table; runs
:func:`kirigami.design.fe_loop.fe_true_loop` and writes, atomically, ``fe_design.csv`` (the kept rows,
with the table's strains and the corrections), ``fe_cut_pattern.svg`` (their cut file), ``fe_column_check.csv`` (the kept iterate's FE rows
against the target) and ``fe_loop.json`` (settings, distances before and after, every iteration).
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np
import pandas as pd

from kirigami.checks.column import ColumnSettings, design_rows, summary_with_check
from kirigami.design.fe_loop import FeRows, LoopResult, LoopSettings, fe_target_distances, fe_true_loop
from kirigami.design.forward import polyline_distance
from kirigami.design.optimisers import OptimiserSettings
from kirigami.design.problems import AxisymmetricProblem
from kirigami.design.strip_rows import RemovalSettings, StripAxisymmetricProblem, bulb_frame, strip_rects
from kirigami.models.strip_removal import strip_hoop
from kirigami.files import write_csv, write_json
from kirigami.geometry.cut_file import write_svg
from kirigami.geometry.sheet import Sheet
from kirigami.inputs.tables import StripTable, load_cell_table, load_strip_table
from kirigami.inputs.targets import Target, TargetError, TargetSettings, load_squash_target, load_target
from kirigami.models.column import solve_column, strip_rectangles
from kirigami.pipeline.column import column_check_files

log = logging.getLogger("kirigami")


def loop_target(path, settings: TargetSettings | None = None) -> Target:
    """The profile the FE rows are measured against: an axisymmetric target (read by ``settings``), or a
    squash target's bulb."""
    try:
        return load_target(path, "axisymmetric", settings)
    except TargetError:
        return load_squash_target(path).bulb


def loop_problem(cfg: dict, rows: pd.DataFrame, target: Target, cells, n_phi: int,
                 strip_table: StripTable | None = None) -> AxisymmetricProblem:
    """The Eq. 1 problem that made ``rows``: with strips in the rows flagged ``strip_removed`` (Eq. 8, or the
    supercell FE's strip table when ``removal.strip_model`` is ``supercell``)."""
    L, b = cfg["geometry"]["L_mm"], cfg["geometry"]["slit_width_mm"]
    n = len(rows)
    flags = rows["strip_removed"].astype(bool).to_numpy() if "strip_removed" in rows else np.zeros(n, bool)
    if not flags.any():
        return AxisymmetricProblem(target, cells, n, n_phi, L)
    removal = RemovalSettings.from_config(cfg["removal"])
    R = n_phi * L / (2 * np.pi)
    return StripAxisymmetricProblem(target, cells, n, n_phi, L, flags, strip_hoop(cfg, R), b, removal.strip_rule,
                                     strip_table=strip_table)


def fe_rows_of(record: dict, z_top: float | None = None) -> FeRows:
    """:class:`FeRows` of a column solve's record (``rows`` with ``z_bottom_mm`` and ``z_top_mm``)."""
    rows = record["rows"]
    zb = np.r_[np.asarray(rows["z_bottom_mm"], float), rows["z_top_mm"] if z_top is None else z_top]
    return FeRows(np.asarray(rows["r_mm"], float), np.asarray(rows["z_mm"], float), zb, record)


def check_fe_rows(frame: pd.DataFrame, check: dict) -> FeRows:
    """The column check's FE rows (iteration 0): ``r``, ``z`` per row, the row boundaries from the middles
    (``z_b^{i+1} = 2 z^i - z_b^i``, ``z_b^0 = 0``; the last is the FE's top to rounding)."""
    z_mid = frame["z_fe_mm"].to_numpy(float)
    zb = np.zeros(z_mid.size + 1)
    for i, z in enumerate(z_mid):
        zb[i + 1] = 2.0 * z - zb[i]
    if abs(zb[-1] - check["z_top_fe_mm"]) > 1e-6 * max(1.0, check["z_top_fe_mm"]):
        raise ValueError(f"column check: row middles give a top of {zb[-1]:.6f} mm, the check says "
                         f"{check['z_top_fe_mm']:.6f} mm")
    record = {k: check.get(k) for k in ("converged", "newton_iterations", "solve_s", "reason")}
    return FeRows(frame["r_fe_mm"].to_numpy(float), z_mid, zb, record)


def column_solver(cfg: dict, name: str, n_phi: int, settings: ColumnSettings):
    """``solve(prediction) -> FeRows``: the column FE of a design's predicted rows (strips as predicted).

    A trial column cuts back at most ``fe_loop.trial_max_cutbacks`` times (default 0: at its first failed load
    step): a redesign whose column cannot take the ramp's steps is given up and the loop keeps the iterate
    before it (docs/model.md sections 8 and 10)."""
    trial_cutbacks = LoopSettings.from_config(cfg["fe_loop"], name).trial_max_cutbacks

    def solve(pred: dict) -> FeRows:
        Hl, dl = np.asarray(pred["H_over_L"], float), np.asarray(pred["delta1_over_L"], float)
        strips = np.where(np.asarray(pred.get("strip", np.zeros(Hl.size, bool)), bool),
                          2 * np.asarray(pred.get("w_e_mm", np.zeros(Hl.size)), float), 0.0)
        res = solve_column(cfg, Hl, dl, n_phi, mesh_factor=settings.mesh_factor_of(name),
                           removed=strip_rectangles(cfg, Hl, dl, strips), top=settings.top,
                           load_steps=settings.load_steps, max_cutbacks=trial_cutbacks)
        return fe_rows_of(res.record) if res.record["converged"] else FeRows(
            np.full(Hl.size, np.nan), np.full(Hl.size, np.nan), np.full(Hl.size + 1, np.nan), res.record)
    return solve


def kept_rows(result: LoopResult, part: str) -> pd.DataFrame:
    """The kept iterate's rows as a design table, with the table's strains and the corrections."""
    p = result.problem.predict(result.u)
    frame = bulb_frame(p, name=part, n_phi=result.problem.n_phi)
    if "eps_z_table" in p:
        frame["eps_z_table"], frame["eps_phi_table"] = p["eps_z_table"], p["eps_phi_table"]
        frame["correction_eps_z"] = result.problem.correction.eps_z
        frame["correction_eps_phi"] = result.problem.correction.eps_phi
    return frame


def write_fe_cut_file(cfg: dict, rows: pd.DataFrame, n_phi: int, path, title: str) -> int:
    """The cut file of the FE-true rows: ``n_phi`` cells around, each row its ``H`` and ``delta1``, strips cut
    out of every second cell of a strip row; the number of slit paths."""
    g = cfg["geometry"]
    L, b = g["L_mm"], g["slit_width_mm"]
    H, d1 = rows["H_mm"].to_numpy(float), rows["delta1_over_L"].to_numpy(float) * L
    sheet = Sheet(L=L, b=b, delta2=g["delta2_over_L"] * L, H=H, delta1=np.repeat(d1[:, None], n_phi, axis=1))
    rects = strip_rects(H, d1, rows["w_e_mm"].to_numpy(float), rows["strip_removed"].astype(bool).to_numpy(),
                        n_phi, L, b)
    return write_svg(sheet, path, removed=rects, title=title)


def fe_check_frame(result: LoopResult, target: Target) -> pd.DataFrame:
    """Per row of the kept iterate: the corrected superposition, the FE and the FE's distance to the target."""
    p = result.problem.predict(result.u)
    fe = result.fe
    return pd.DataFrame({
        "index": np.arange(len(fe.r_mm)), "r_pred_mm": p["r_mm"], "z_pred_mm": p["z_mm"],
        "r_fe_mm": fe.r_mm, "z_fe_mm": fe.z_mm, "z_bottom_fe_mm": fe.z_bounds_mm[:-1],
        "distance_to_target_mm": polyline_distance(np.column_stack([fe.r_mm, fe.z_mm]), target.points)})


def loop_record(name: str, result: LoopResult, settings: LoopSettings, target: Target) -> dict:
    """``fe_loop.json``: distances before (the table design's FE) and after (the kept iterate's), the history."""
    before = {k: result.history[0].get(k) for k in ("fe_target_max_mm", "fe_target_rms_mm", "fe_height_error_mm")}
    after = fe_target_distances(result.fe, target)
    return {"name": name, "target": target.source, "settings": settings.__dict__,
            "kept_iteration": result.kept_iteration, "iterations": len(result.history) - 1,
            "before": before, **after, "fe_loop_s": result.wall_s, "history": result.history,
            "method": "fixed point on per-row strain corrections c = eps_FE - eps_table (docs/model.md section 8)"}


def fe_loop_files(cfg: dict, name: str, design_csv, check_csv, check_json, target_path, cell_table, n_phi: int,
                  rows, out: dict, strip_table=None) -> dict:
    """The FE-true loop of design ``name`` (its table design ``design_csv`` and column check), written to
    ``out["design"|"csv"|"json"]``; the ``fe_loop.json`` record."""
    design_frame = design_rows(design_csv, rows)
    target = loop_target(target_path, TargetSettings.from_config(cfg.get("targets")))
    strips = load_strip_table(strip_table) if strip_table else None
    problem = loop_problem(cfg, design_frame, target, load_cell_table(cell_table), n_phi, strips)
    u0 = problem.encode(design_frame["H_over_L"].to_numpy(float), design_frame["delta1_over_L"].to_numpy(float))
    miss = float(np.nanmax(np.abs(problem.predict(u0)["eps_phi"] - design_frame["eps_phi"].to_numpy(float))))
    if miss > 1e-6:
        raise ValueError(f"design {name}: the rebuilt Eq. 1 problem misses the design's eps_phi by {miss:.3g}")
    fe0 = check_fe_rows(pd.read_csv(check_csv), json.loads(Path(check_json).read_text()))
    settings = LoopSettings.from_config(cfg["fe_loop"], name)
    optimiser = OptimiserSettings.from_config(cfg["designs"]["optimisers"])
    solve = column_solver(cfg, name, n_phi, ColumnSettings.from_config(cfg["column"]))
    result = fe_true_loop(problem, u0, fe0, solve, target, settings, optimiser, name=name)
    part = str(design_frame["part"].iloc[0]) if "part" in design_frame else "body"
    kept = kept_rows(result, part)
    write_csv(out["design"], kept)
    rng = design_frame.attrs.get("rows")
    write_fe_cut_file(cfg, kept, n_phi, out["pattern"], f"kirigami sheet of the FE-true design {name}"
                      + (f" (rows [{rng[0]}, {rng[1]}) only)" if rng else ""))
    write_csv(out["csv"], fe_check_frame(result, target))
    record = loop_record(name, result, settings, target)
    write_json(out["json"], record)
    log.info("FE loop %s: kept iteration %d; FE to target max %.3f mm, rms %.3f mm (before: %s)", name,
             result.kept_iteration, record["fe_target_max_mm"], record["fe_target_rms_mm"], record["before"])
    return record


def fe_loop(smk) -> None:
    """Rule ``fe_loop``: the FE-true design of ``wildcards.name`` from its table design and column check."""
    i = smk.input
    fe_loop_files(smk.params.cfg, smk.wildcards.name, i.design, i.check_csv, i.check_json, i.target, i.cell_table,
                  smk.params.n_phi, smk.params.rows, {k: smk.output[k] for k in ("design", "csv", "json", "pattern")},
                  strip_table=i.strip_table[0] if i.get("strip_table") else None)


def fe_check_design(cfg: dict, name: str, design_dir, target_path, cell_table, n_phi: int) -> dict:
    """``kirigami design --fe-check``: the column check and the FE-true loop of a design in ``design_dir``
    (its ``design.csv``, ``summary.json``); the loop's files beside them and the FE distances added to the
    summary (as the study's ``summary.json``)."""
    d = Path(design_dir)
    check = column_check_files(cfg, name, d / "design.csv", n_phi, None,
                               {"csv": d / "column_check.csv", "json": d / "column_check.json",
                                "vtu": d / "column.vtu", "profile": d / "column_profile.vtu"})
    loop = fe_loop_files(cfg, name, d / "design.csv", d / "column_check.csv", d / "column_check.json", target_path,
                         cell_table, n_phi, None, {"design": d / "fe_design.csv", "csv": d / "fe_column_check.csv",
                                                   "json": d / "fe_loop.json", "pattern": d / "fe_cut_pattern.svg"})
    summary = summary_with_check(json.loads((d / "summary.json").read_text()), check, loop)
    write_json(d / "summary.json", summary)
    return summary
