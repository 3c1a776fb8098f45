"""Rules of the ring stage (Fig. 3b): one ring solve per ``delta1/L`` of the soft cells (and one with its
fields); the ring table is :mod:`kirigami.pipeline.tables`, the figure, ``fig3b_ring``,
:mod:`kirigami.pipeline.figures`."""

from __future__ import annotations

from kirigami.models.cell import Solved, path_fractions
from kirigami.models.ring import solve_ring_state
from kirigami.pipeline.cells import write_solved


def sweep_ring(cfg: dict, wildcards) -> Solved:
    """A ring of the ring sweep, its load path recorded at ``load.path_fractions``."""
    return solve_ring_state(cfg, float(wildcards.d), stops=path_fractions(cfg))


def ring_point(smk) -> None:
    write_solved(sweep_ring(smk.params.cfg, smk.wildcards), smk.output[0])


def ring_field(smk) -> None:
    write_solved(sweep_ring(smk.params.cfg, smk.wildcards), smk.output.json, smk.output.vtu)
