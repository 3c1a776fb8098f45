"""Rules of the interface-stiffness stage: the cells against the factor on ``k`` (both laws) and their table;
the optional calibration of ``k`` and the cell database at the fitted ``k`` (their figures are in
:mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

import json
from pathlib import Path

from kirigami.files import write_csv, write_json
from kirigami.geometry.mesh import load_mesh
from kirigami.models import cell
from kirigami.models.sensitivity import fit_k_factor, sensitivity_table
from kirigami.pipeline import cells
from kirigami.pipeline.step import records


def k_sensitivity_point(smk) -> None:
    cfg = cell.with_interface(smk.params.cfg, smk.wildcards.law, float(smk.wildcards.k))
    solved = cell.point_state(cfg, *cells.grid_point(smk.wildcards), load_mesh(smk.input[0]))
    cells.write_solved(solved, smk.output[0])


def k_sensitivity(smk) -> None:
    write_csv(smk.output.csv, sensitivity_table(records(smk.input)))


def k_calibration(smk) -> None:
    write_json(smk.output[0], fit_k_factor(smk.params.cfg, load_mesh(smk.input[0])))


def cell_point_fitted(smk) -> None:
    fit = json.loads(Path(smk.input.fit).read_text())
    if not fit.get("fitted"):
        raise ValueError(f"{smk.input.fit}: the k calibration did not fit ({fit.get('reason')}); no fitted database")
    cfg = cell.with_interface(smk.params.cfg, k_factor=fit["k_factor"])
    cells.write_solved(cell.point_state(cfg, *cells.grid_point(smk.wildcards), load_mesh(smk.input.mesh)), smk.output[0])


def cell_table_fitted(smk) -> None:
    cells.cell_table(smk)
