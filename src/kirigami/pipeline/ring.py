"""Rules of the ring stage (Fig. 3b): one ring solve per ``delta1/L`` of the soft cells (and one with its
fields) and the ring table beside the cell database (its figure, ``fig3b_ring``, is in
:mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

import pandas as pd

from kirigami.files import write_csv
from kirigami.models.ring import gather_table, solve_ring_state
from kirigami.pipeline.cells import write_solved
from kirigami.pipeline.step import records


def ring_point(smk) -> None:
    write_solved(solve_ring_state(smk.params.cfg, float(smk.wildcards.d)), smk.output[0])


def ring_field(smk) -> None:
    write_solved(solve_ring_state(smk.params.cfg, float(smk.wildcards.d)), smk.output.json, smk.output.vtu)


def ring_table(smk) -> None:
    frame = gather_table(records(smk.input.rings), pd.read_csv(smk.input.cells), smk.params.H_over_L)
    write_csv(smk.output.csv, frame)
