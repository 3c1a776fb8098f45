"""The two-shape stage (issue 17): one balloon, target A at ``P_A`` and target B at ``P_B``.

Rules ``two_shape_design`` (the design on the load-path tables: ``design.csv``, one design table per state
``design_A.csv`` / ``design_B.csv`` in the study's design-table columns, ``cut_pattern.svg``,
``shape_A.vtp`` / ``shape_B.vtp``, ``load_path_spread.csv``, ``design_summary.json``),
``two_shape_check`` (the column FE of the rows at each pressure against that state's superposition and
target; ``summary.json``) and ``two_shape_figure``.  Every file is written atomically.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd

from kirigami.checks.column import ColumnSettings, check_design
from kirigami.design.fe_loop import fe_target_distances
from kirigami.design.forward import polyline_distance
from kirigami.design.optimisers import OptimiserSettings
from kirigami.design.designs import rows_sheet
from kirigami.design.shapes import axisymmetric_shape
from kirigami.design.two_shape import (STATES, design_two_shape, load_path_spread, one_shape_bounds,
                                       two_shape_problem, two_shape_rows)
from kirigami.files import write_csv, write_json
from kirigami.geometry.cut_file import write_svg
from kirigami.inputs.pressure_tables import cell_path_frame, cell_table_at, recorded_pressures
from kirigami.inputs.sections import Geometry
from kirigami.inputs.tables import file_digest
from kirigami.inputs.targets import TargetSettings, load_target
from kirigami.pipeline.design import save_polydata
from kirigami.pipeline.fe_loop import check_fe_rows
from kirigami.pipeline.figure_files import save_figure
from kirigami.plots.two_shape import plot_two_shape
from kirigami.units import KPA



def state_Pbar(spec: dict, state: str, L: float) -> float:
    """``Pbar = P R`` (N/mm) of state ``state``'s pressure, ``R = n_phi L / 2 pi``."""
    return spec[f"pressure_{state}_kPa"] * KPA * spec["n_phi"] * L / (2.0 * math.pi)


def state_design_table(rows: pd.DataFrame, state: str) -> pd.DataFrame:
    """The rows at one state in the columns of a one-shape design table (what the column check reads)."""
    cols = {"index": "index", "H_mm": "H_mm", "H_over_L": "H_over_L", "delta1_over_L": "delta1_over_L"}
    cols.update({f"{c}_{state}": c for c in ("eps_z", "eps_phi", "h_mm", "r_mm", "z_mm")})
    return rows[list(cols)].rename(columns=cols)


def two_shape_design(smk) -> None:
    """Rule ``two_shape_design``: the design of ``f_A + f_B`` and its files."""
    cfg, spec = smk.params.cfg, smk.params.spec
    name, L = spec["name"], cfg["geometry"]["L_mm"]
    frame = cell_path_frame(smk.input.cell_path)
    settings = TargetSettings.from_config(cfg.get("targets"))
    targets = {k: load_target(smk.input[f"target_{k}"], "axisymmetric", settings) for k in STATES}
    Pbar = {k: state_Pbar(spec, k, L) for k in STATES}
    tables = {k: cell_table_at(smk.input.cell_path, Pbar[k], frame=frame) for k in STATES}
    problem = two_shape_problem(targets, tables, spec["rows"], spec["n_phi"], L)
    opt = OptimiserSettings.from_config(cfg["designs"]["optimisers"])
    runs, best = design_two_shape(problem, opt)
    rows = two_shape_rows(problem, best.u)
    out = Path(smk.output.design).parent
    write_csv(smk.output.design, rows)
    for k in STATES:
        state = state_design_table(rows, k)
        write_csv(smk.output[f"design_{k}"], state)
        p = problem.states[k].predict(best.u)
        save_polydata(axisymmetric_shape(p["r_mm"], p["z_mm"], float(p["z_top_mm"])), smk.output[f"shape_{k}"])
    write_csv(smk.output.spread, load_path_spread(tables))
    sheet = rows_sheet(Geometry.from_config(cfg["geometry"]), rows["H_mm"].to_numpy(), rows["delta1_over_L"].to_numpy(),
                       spec["n_phi"])
    n_slits = write_svg(sheet, smk.output.pattern, title=f"kirigami sheet of the two-shape design {name}")
    terms = problem.terms(best.u)
    record = {
        "name": name, "kind": "two_shape", "n_rows": problem.n_rows, "n_phi": problem.n_phi,
        "R_mm": problem.R, "objective": float(best.objective), "best": best.name,
        "objectives": {k: float(r.objective) for k, r in runs.items()},
        "one_shape_objectives": one_shape_bounds(problem, opt),
        "states": {k: {"P_kPa": spec[f"pressure_{k}_kPa"], "Pbar_N_per_mm": Pbar[k],
                       "load_fraction": Pbar[k] / float(recorded_pressures(frame)[-1]),
                       "target": {"path": str(smk.input[f"target_{k}"]), "sha256": file_digest(smk.input[f"target_{k}"]),
                                  "height_mm": targets[k].height},
                       "shape_mismatch_mm": problem.states[k].shape_mismatch(best.u), **terms[k]} for k in STATES},
        "tables": {"cell_path": {"path": str(smk.input.cell_path), "sha256": file_digest(smk.input.cell_path),
                                 "recorded_Pbar_N_per_mm": recorded_pressures(frame).tolist()}},
        "cut_pattern": {"slits": n_slits, "width_mm": sheet.width, "height_mm": sheet.height},
        "outputs": str(out),
    }
    write_json(smk.output.summary, record)


def fe_state(cfg: dict, name: str, design_csv, n_phi: int, Pbar: float, target) -> tuple[pd.DataFrame, dict]:
    """The column FE of the rows at ``Pbar`` against the state's superposition, and its rows' distances to the
    state's target: ``(per-row table, summary)``."""
    at = {**cfg, "load": {**cfg["load"], "Pbar_N_per_mm": Pbar}}
    check = check_design(at, name, design_csv, n_phi, ColumnSettings.from_config(cfg["column"]))
    if not check.converged:
        raise RuntimeError(f"column of the two-shape design {name} at Pbar {Pbar:.5g} did not converge: "
                           f"{check.summary['reason']}")
    frame = check.frame
    d = polyline_distance(frame[["r_fe_mm", "z_fe_mm"]].to_numpy(), target.points)
    return frame.assign(fe_target_distance_mm=d), {**check.summary, **fe_target_distances(
        check_fe_rows(frame, check.summary), target)}


def two_shape_check(smk) -> None:
    """Rule ``two_shape_check``: the column FE at both pressures; ``summary.json`` (the design's summary with
    each state's FE distances)."""
    cfg, spec = smk.params.cfg, smk.params.spec
    record = json.loads(Path(smk.input.summary).read_text())
    settings = TargetSettings.from_config(cfg.get("targets"))
    for k in STATES:
        target = load_target(smk.input[f"target_{k}"], "axisymmetric", settings)
        Pbar = record["states"][k]["Pbar_N_per_mm"]
        frame, summary = fe_state(cfg, spec["name"], smk.input[f"design_{k}"], spec["n_phi"], Pbar, target)
        write_csv(smk.output[f"check_{k}"], frame)
        record["states"][k]["column_check"] = summary
    write_json(smk.output.summary, record)


def two_shape_figure(smk) -> None:
    """Rule ``two_shape_figure``: both states against both targets, with the column FE, and the load-path spread."""
    record = json.loads(Path(smk.input.summary).read_text())
    settings = TargetSettings.from_config(smk.params.cfg.get("targets"))
    targets = {k: load_target(record["states"][k]["target"]["path"], "axisymmetric", settings) for k in STATES}
    checks = {k: pd.read_csv(smk.input[f"check_{k}"]) for k in STATES}
    fig = plot_two_shape(record, pd.read_csv(smk.input.design), targets, checks, pd.read_csv(smk.input.spread))
    save_figure(fig, smk.output.png, smk.output.pdf)
