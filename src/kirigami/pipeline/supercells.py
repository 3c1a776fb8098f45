"""Rules of the supercell stage (Fig. S15, the strip table): periodic supercells with a strip removed, inflated by
FE; and the points of the strip table, the S15b supercell over the cell grid.  Each function is the rule of
its name (their tables, against Eq. 8, are :mod:`kirigami.pipeline.tables`; the figure, ``supercell_figure``,
:mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

from kirigami.files import write_json
from kirigami.models.supercell import solve_case, strip_record


def supercell_point(smk) -> None:
    """One supercell case ``(H, d, case)`` inflated by FE: its record."""
    w = smk.wildcards
    write_json(smk.output[0], solve_case(smk.params.cfg, float(w.H), float(w.d), w.case))


def strip_point(smk) -> None:
    """One point ``(H, d)`` of the strip table: the S15b supercell (two cells, a strip ``2 w_e`` in one) by FE."""
    w = smk.wildcards
    write_json(smk.output[0], strip_record(smk.params.cfg, float(w.H), float(w.d)))
