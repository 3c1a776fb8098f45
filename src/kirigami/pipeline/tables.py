"""The table rules: each gathers a sweep's point records into its tables (and ``mesh_convergence`` runs its
study into one).  They are a stage of their own so that the point rules' stages (:mod:`cells`, :mod:`ring`,
:mod:`sensitivity`, :mod:`supercells`), one FE solve per job, do not import pandas.  Each function is the
rule of its name."""

from __future__ import annotations

import logging

import pandas as pd

from kirigami.checks.supercell import compare
from kirigami.files import write_csv
from kirigami.models import convergence, sweep_tables
from kirigami.models.cell import path_fractions
from kirigami.models.load_path import path_table
from kirigami.pipeline.step import records

log = logging.getLogger("kirigami")


def cell_table(smk) -> None:
    """The cell database and its load-path table (one line per point and recorded pressure)."""
    recs = records(smk.input)
    load = smk.params.cfg["load"]
    write_csv(smk.output.path, path_table(recs, ("H_over_L", "delta1_over_L"), ("eps_z", "eps_phi", "gamma"),
                                          path_fractions(smk.params.cfg), load["Pbar_N_per_mm"]))
    write_csv(smk.output.csv, sweep_tables.cell_table(recs))


def cell_table_fitted(smk) -> None:
    """The cell database at the fitted interface stiffness: :func:`cell_table` of the fitted points."""
    cell_table(smk)


def mesh_convergence(smk) -> None:
    cfg = smk.params.cfg
    mc = cfg["mesh_convergence"]
    write_csv(smk.output.csv, convergence.study(cfg, [tuple(c) for c in mc["cells"]], list(mc["factors"])))


def ring_table(smk) -> None:
    """The ring table beside the cell database, and its load-path table."""
    recs = records(smk.input.rings)
    cfg = smk.params.cfg
    write_csv(smk.output.path, path_table(recs, ("delta1_over_L",), ("eps_z", "eps_phi", "gamma", "dtheta_rad"),
                                          path_fractions(cfg), cfg["load"]["Pbar_N_per_mm"]))
    write_csv(smk.output.csv, sweep_tables.ring_table(recs, pd.read_csv(smk.input.cells), smk.params.H_over_L))


def k_sensitivity(smk) -> None:
    write_csv(smk.output.csv, sweep_tables.sensitivity_table(records(smk.input)))


def supercell_table(smk) -> None:
    """The supercell records against Eq. 8, one line per ``(H/L, delta1/L)``."""
    frame = compare(records(smk.input), smk.params.cfg)
    write_csv(smk.output.csv, frame)
    for _, r in frame.iterrows():
        log.info("supercell H/L=%.3f d=%.3f: eps_phi intact %s, S15a %s, S15b %s, Eq. 8 %s", r["H_over_L"],
                 r["delta1_over_L"], r.get("eps_phi_intact"), r.get("eps_phi_cell"), r.get("eps_phi_pair"),
                 r.get("eps_tot_eq8"))


def strip_table(smk) -> None:
    """tables/strip_strains.csv: the strip points, one line per ``(H/L, delta1/L)`` (strains NaN where failed)."""
    frame = sweep_tables.strip_table(records(smk.input))
    write_csv(smk.output.csv, frame)
    failed = frame[~frame["converged"].astype(bool)]
    if len(failed):
        log.warning("strip table: %d point(s) did not converge: %s", len(failed),
                    ", ".join(f"({h:g}, {d:g})" for h, d in zip(failed["H_over_L"], failed["delta1_over_L"])))
    log.info("strip table: %d points, eps_phi %.3f to %.3f", len(frame), frame["eps_phi"].min(), frame["eps_phi"].max())
