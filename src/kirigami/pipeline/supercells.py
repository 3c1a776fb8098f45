"""Rules of the supercell stage (Fig. S15, the strip table): periodic supercells with a strip removed, inflated by
FE, against Eq. 8; and the strip table of the S15b supercell over the cell grid.  Each function is the rule of
its name (the figure, ``supercell_figure``, is in :mod:`kirigami.pipeline.figures`)."""

from __future__ import annotations

import logging

import pandas as pd

from kirigami.checks.supercell import compare
from kirigami.files import write_csv, write_json
from kirigami.models.supercell import STRIP_FIELDS, solve_case, strip_record
from kirigami.pipeline.step import records

log = logging.getLogger("kirigami")


def supercell_point(smk) -> None:
    """One supercell case ``(H, d, case)`` inflated by FE: its record."""
    w = smk.wildcards
    write_json(smk.output[0], solve_case(smk.params.cfg, float(w.H), float(w.d), w.case))


def supercell_table(smk) -> None:
    """The supercell records against Eq. 8, one line per ``(H/L, delta1/L)``."""
    frame = compare(records(smk.input), smk.params.cfg)
    write_csv(smk.output.csv, frame)
    for _, r in frame.iterrows():
        log.info("supercell H/L=%.3f d=%.3f: eps_phi intact %s, S15a %s, S15b %s, Eq. 8 %s", r["H_over_L"],
                 r["delta1_over_L"], r.get("eps_phi_intact"), r.get("eps_phi_cell"), r.get("eps_phi_pair"),
                 r.get("eps_tot_eq8"))


def strip_point(smk) -> None:
    """One point ``(H, d)`` of the strip table: the S15b supercell (two cells, a strip ``2 w_e`` in one) by FE."""
    w = smk.wildcards
    write_json(smk.output[0], strip_record(smk.params.cfg, float(w.H), float(w.d)))


def strip_table(smk) -> None:
    """tables/strip_strains.csv: the strip points, one line per ``(H/L, delta1/L)`` (strains NaN where failed)."""
    frame = pd.DataFrame(records(smk.input))[list(STRIP_FIELDS)].sort_values(["H_over_L", "delta1_over_L"])
    write_csv(smk.output.csv, frame)
    failed = frame[~frame["converged"].astype(bool)]
    if len(failed):
        log.warning("strip table: %d point(s) did not converge: %s", len(failed),
                    ", ".join(f"({h:g}, {d:g})" for h, d in zip(failed["H_over_L"], failed["delta1_over_L"])))
    log.info("strip table: %d points, eps_phi %.3f to %.3f", len(frame), frame["eps_phi"].min(), frame["eps_phi"].max())
