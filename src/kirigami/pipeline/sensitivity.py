"""Rules of the interface-stiffness stage: the cells against the factor on ``k`` (both laws), each on its own
mesh; the optional calibration of ``k`` and the cells at the fitted ``k`` (their tables are
:mod:`kirigami.pipeline.tables`, their figures :mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

import json
from pathlib import Path

from kirigami.files import write_json
from kirigami.models import cell
from kirigami.models.sensitivity import fit_k_factor
from kirigami.pipeline import cells


def k_sensitivity_point(smk) -> None:
    cfg = cell.with_interface(smk.params.cfg, smk.wildcards.law, float(smk.wildcards.k))
    solved = cell.point_state(cfg, *cells.grid_point(smk.wildcards))
    cells.write_solved(solved, smk.output[0])


def k_calibration(smk) -> None:
    write_json(smk.output[0], fit_k_factor(smk.params.cfg))


def cell_point_fitted(smk) -> None:
    fit = json.loads(Path(smk.input.fit).read_text())
    if not fit.get("fitted"):
        raise ValueError(f"{smk.input.fit}: the k calibration did not fit ({fit.get('reason')}); no fitted database")
    cfg = cell.with_interface(smk.params.cfg, k_factor=fit["k_factor"])
    cells.write_solved(cell.point_state(cfg, *cells.grid_point(smk.wildcards)), smk.output[0])
