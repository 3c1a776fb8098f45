"""Rules of the ring stage (Fig. 3b): one ring solve per ``delta1/L`` of the soft cells (and one with its
fields), the ring table beside the cell database, and its figure."""

from __future__ import annotations

import pandas as pd

from kirigami.files import write_csv
from kirigami.models.ring import gather_table, solve_ring_state
from kirigami.pipeline.cells import write_solved
from kirigami.pipeline.step import records, save_figure
from kirigami.plots.ring import plot_ring


def ring_point(smk) -> None:
    write_solved(solve_ring_state(smk.params.cfg, float(smk.wildcards.d)), smk.output[0])


def ring_field(smk) -> None:
    write_solved(solve_ring_state(smk.params.cfg, float(smk.wildcards.d)), smk.output.json, smk.output.vtu)


def ring_table(smk) -> None:
    frame = gather_table(records(smk.input.rings), pd.read_csv(smk.input.cells), smk.params.H_over_L)
    write_csv(smk.output.csv, frame)


def fig3b_ring(smk) -> None:
    save_figure(plot_ring(pd.read_csv(smk.input.table)), smk.output.png, smk.output.pdf)
