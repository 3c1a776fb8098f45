"""Figure rules of the sweep stages: each reads its stage's tables and records and saves a figure.

Apart from the stages' data rules (:mod:`~kirigami.pipeline.cells`, :mod:`~kirigami.pipeline.ring`,
:mod:`~kirigami.pipeline.strip`, :mod:`~kirigami.pipeline.sensitivity`, :mod:`~kirigami.pipeline.supercells`)
so that their many FE jobs do not import matplotlib and the plots.  Each function is the rule of its name.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from kirigami.inputs.sections import cell_params_mm
from kirigami.models import cell
from kirigami.models.strip_calibration import figure_curves
from kirigami.pipeline.figure_files import save_figure
from kirigami.plots.cell import plot_cell_strains
from kirigami.plots.geometry import plot_geometry
from kirigami.plots.removal import plot_supercell
from kirigami.plots.ring import plot_ring
from kirigami.plots.sensitivity import plot_k_sensitivity
from kirigami.plots.strip import plot_gent

GEOMETRY_CELL = (1.0, 0.10)  # (H/L, delta1/L) of the geometry figure: delta1 well apart from delta2


def fig2a(smk) -> None:
    fig = plot_cell_strains(pd.read_csv(smk.input.table), title_suffix=smk.params.get("title_suffix", ""))
    save_figure(fig, smk.output.png, smk.output.pdf)


def geometry_figure(smk) -> None:
    cfg = smk.params.cfg
    p = cell_params_mm(cfg, *GEOMETRY_CELL)
    fig = plot_geometry(p["L"], p["H"], p["delta1"], p["delta2"], p["b"], cell.build_mesh(cfg, *GEOMETRY_CELL))
    save_figure(fig, smk.output.png, smk.output.pdf)


def fig3b_ring(smk) -> None:
    save_figure(plot_ring(pd.read_csv(smk.input.table)), smk.output.png, smk.output.pdf)


def strip_gent(smk) -> None:
    s = json.loads(Path(smk.input.json).read_text())
    save_figure(plot_gent(s, figure_curves(s)), smk.output.png, smk.output.pdf)


def k_sensitivity_figure(smk) -> None:
    save_figure(plot_k_sensitivity(pd.read_csv(smk.input.table)), smk.output.png, smk.output.pdf)


def fig2a_fitted(smk) -> None:
    fig2a(smk)


def supercell_figure(smk) -> None:
    """FE supercells against Eq. 8 (Fig. S15), from the supercell table."""
    save_figure(plot_supercell(pd.read_csv(smk.input.csv)), smk.output.png, smk.output.pdf)
