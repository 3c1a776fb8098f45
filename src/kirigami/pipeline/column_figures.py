"""The column stage's figure (rule ``superposition_figure``): superposition against the column FE, drawn from
the files the column checks and FE-true loops wrote (:mod:`kirigami.pipeline.column`,
:mod:`kirigami.pipeline.fe_loop`).
"""

from __future__ import annotations

import pandas as pd

from kirigami.inputs.targets import profile_points
from kirigami.pipeline.figure_files import save_figure
from kirigami.pipeline.step import records
from kirigami.plots.column import plot_superposition


def superposition_figure(smk) -> None:
    """Superposition against the column FE, one column of panels per checked design."""
    frames = [pd.read_csv(p) for p in smk.input.csvs]
    targets = [profile_points(p) for p in smk.input.targets]
    loops = list(zip([pd.read_csv(p) for p in smk.input.fe_csvs], records(smk.input.fe_jsons))) or None
    fig = plot_superposition(smk.params.names, frames, records(smk.input.jsons), targets, loops)
    save_figure(fig, smk.output.png, smk.output.pdf)
