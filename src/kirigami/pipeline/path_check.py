"""The path check stage (issue 19): segments of the path designs as ring columns against the ring table.

Rules ``path_check_mesh`` (the ring on the check's mesh against the ring table: the coarsening's
convergence check, ``tables/path_check_mesh.json``), ``path_check`` (``path_check.csv``/``.json`` of a
design, with the junction correction when its end error is over ``path_check.correct_above_mm``, and the
design after it: ``path_design.csv`` and its cut file ``path_cut_pattern.svg``) and ``path_check_figure``.
Every file is written atomically.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from kirigami.checks.path import PathCheckSettings, mesh_reference
from kirigami.checks.path_correction import check_and_correct
from kirigami.design.designs import rows_sheet
from kirigami.files import write_csv, write_json
from kirigami.geometry.cut_file import write_svg
from kirigami.inputs.sections import Geometry
from kirigami.inputs.tables import load_ring_table
from kirigami.pipeline.figure_files import save_figure
from kirigami.pipeline.step import records
from kirigami.plots.path_check import plot_path_check


def path_check_mesh(smk) -> None:
    """Rule ``path_check_mesh``: the reference ring on the path check's mesh."""
    cfg = smk.params.cfg
    write_json(smk.output[0], mesh_reference(cfg, PathCheckSettings.from_config(cfg["path_check"]),
                                             pd.read_csv(smk.input.ring_table)))


def path_check(smk) -> None:
    """Rule ``path_check``: the segments of design ``wildcards.name``; a segment that does not converge
    still writes the record (its numbers ``None``) and raises."""
    cfg = smk.params.cfg
    mesh = json.loads(Path(smk.input.mesh).read_text())
    ring = load_ring_table(smk.input.ring_table, cfg["ring"]["H_over_L"], cfg["ring"]["stiff_delta1_over_L"])
    out = check_and_correct(cfg, smk.wildcards.name, smk.input.design, smk.params.n_phi,
                            PathCheckSettings.from_config(cfg["path_check"]), mesh, ring)
    if out["frame"] is None or not out["record"]["converged"]:
        write_json(smk.output.json, out["record"])
        raise RuntimeError(f"a ring column of design {smk.wildcards.name} did not converge: "
                           f"{[s['reason'] for s in out['record']['segments'] if not s['converged']]}")
    write_csv(smk.output.csv, out["frame"])
    write_path_design(cfg, smk.wildcards.name, out["design"], smk.params.n_phi, smk.output.design, smk.output.pattern,
                      corrected=out["record"]["correction"] is not None)
    write_json(smk.output.json, out["record"])


def write_path_design(cfg: dict, name: str, rows: pd.DataFrame, n_phi: int, csv, svg, corrected: bool) -> None:
    """The design after the path check (its rows, and the sheet of ``n_phi`` cells around as a cut file)."""
    write_csv(csv, rows)
    sheet = rows_sheet(Geometry.from_config(cfg["geometry"]), rows["H_mm"], rows["delta1_over_L"], n_phi,
                       rows["stiff_column"], cfg["ring"]["stiff_delta1_over_L"])
    what = "corrected by its ring-column check" if corrected else "unchanged by its ring-column check"
    write_svg(sheet, svg, title=f"kirigami sheet of design {name}, {what}")


def path_check_figure(smk) -> None:
    """Per row, FE turning and eps_z against the ring table's, one column of panels per checked design."""
    fig = plot_path_check(smk.params.names, [pd.read_csv(p) for p in smk.input.csvs], records(smk.input.jsons))
    save_figure(fig, smk.output.png, smk.output.pdf)
