"""Rules of the ring stage (Fig. 3b): one ring solve per ``delta1/L`` of the soft cells (and one with its
fields) and the ring table beside the cell database (its figure, ``fig3b_ring``, is in
:mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

import pandas as pd

from kirigami.files import write_csv
from kirigami.models.cell import Solved, path_fractions
from kirigami.models.load_path import path_table
from kirigami.models.ring import gather_table, solve_ring_state
from kirigami.pipeline.cells import write_solved
from kirigami.pipeline.step import records


def sweep_ring(cfg: dict, wildcards) -> Solved:
    """A ring of the ring sweep, its load path recorded at ``load.path_fractions``."""
    return solve_ring_state(cfg, float(wildcards.d), stops=path_fractions(cfg))


def ring_point(smk) -> None:
    write_solved(sweep_ring(smk.params.cfg, smk.wildcards), smk.output[0])


def ring_field(smk) -> None:
    write_solved(sweep_ring(smk.params.cfg, smk.wildcards), smk.output.json, smk.output.vtu)


def ring_table(smk) -> None:
    recs = records(smk.input.rings)
    cfg = smk.params.cfg
    write_csv(smk.output.path, path_table(recs, ("delta1_over_L",), ("eps_z", "eps_phi", "gamma", "dtheta_rad"),
                                          path_fractions(cfg), cfg["load"]["Pbar_N_per_mm"]))
    write_csv(smk.output.csv, gather_table(recs, pd.read_csv(smk.input.cells), smk.params.H_over_L))
