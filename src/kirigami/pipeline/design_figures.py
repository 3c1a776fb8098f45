"""The inverse-design stage's figures (rules ``design_figure``, ``jar_resolution_figure``), drawn from the files
the design rules wrote (:mod:`kirigami.pipeline.design`), and :func:`run_design`, which does both for one
design (the ``kirigami design`` command's library call).
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from kirigami.design.designs import Design
from kirigami.design.settings import DesignSpec
from kirigami.inputs.targets import TargetSettings, load_target
from kirigami.pipeline.design import design_files
from kirigami.pipeline.figure_files import save_figure
from kirigami.plots import design as fig_design


def fe_records(paths) -> dict | None:
    """The column check and FE-true loop a design figure overlays, from ``[column_check.csv,
    fe_column_check.csv, fe_design.csv, fe_loop.json]`` (None when not given)."""
    if not paths:
        return None
    before, after, rows, loop = paths
    return {"before": pd.read_csv(before), "after": pd.read_csv(after), "design": pd.read_csv(rows),
            "loop": json.loads(Path(loop).read_text())}


def design_figure_files(name: str, design_csv, summary_json, png, pdf, fe_paths=None) -> None:
    """The figure of a design (:func:`kirigami.plots.design.plot_design`) from its table and summary, with
    its column FE before and after the FE-true loop when ``fe_paths`` (:func:`fe_records`) are given."""
    record = json.loads(Path(summary_json).read_text())
    settings = TargetSettings.from_config(record["target"].get("preparation", {}).get("settings"))
    target = load_target(record["target"]["path"], record["kind"], settings)
    fig = fig_design.plot_design(name, pd.read_csv(design_csv), record, target, fe_records(fe_paths))
    save_figure(fig, png, pdf)


def run_design(name: str, target_path, kind: str, n_rows: int, n_phi: int, cfg: dict, design_dir, figure_stem,
               cell_table=None, ring_table=None, summary_name: str = "summary.json") -> Design:
    """Design ``name`` and write ``design.csv``, ``summary.json``, ``cut_pattern.svg``, ``shape.vtp``
    into ``design_dir`` and the figure ``figure_stem.png/.pdf`` (the ``kirigami design`` command)."""
    spec = DesignSpec.from_config(name, kind, n_rows, n_phi, cfg)
    design = design_files(spec, target_path, cell_table, ring_table, design_dir, summary_name)
    stem = Path(figure_stem)
    design_figure_files(name, Path(design_dir) / "design.csv", Path(design_dir) / summary_name,
                        stem.with_name(stem.name + ".png"), stem.with_name(stem.name + ".pdf"))
    return design


# --------------------------------------------------------------------------- the rules


def design_figure(smk) -> None:
    """Rule ``design_figure``: ``<name>.png/.pdf`` from the design's table and summary."""
    design_figure_files(smk.wildcards.name, smk.input.design, smk.input.summary, smk.output.png, smk.output.pdf,
                        list(smk.input.fe) or None)


def jar_resolution_figure(smk) -> None:
    """Rule ``jar_resolution_figure``: Fig. S12 from ``jar_resolution.csv``."""
    save_figure(fig_design.plot_resolution(pd.read_csv(smk.input.csv)), smk.output.png, smk.output.pdf)
