"""The sweeps' point records as tables (pandas), one line per point: the cell database, the ring table, the
interface-stiffness table and the strip table.

These are what the table rules write (:mod:`kirigami.pipeline.tables`); the point rules, one FE solve each,
import the models without them, so a point job does not import pandas (about 0.3 s of every job's start).
The load-path tables are :mod:`kirigami.models.load_path`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from kirigami.models.supercell import STRIP_FIELDS


def cell_table(records: list[dict]) -> pd.DataFrame:
    """The cell database: one line per grid point, sorted by ``(H/L, delta1/L)``."""
    cols = ["H_over_L", "delta1_over_L", "eps_z", "eps_phi", "gamma", "converged", "reason", "load_reached",
            "newton_iterations", "load_steps", "cutbacks", "unknowns", "k_factor", "interface_law", "elastomer_model"]
    return pd.DataFrame([{c: r.get(c) for c in cols} for r in records]).sort_values(["H_over_L", "delta1_over_L"])


def ring_table(records: list[dict], cells: pd.DataFrame, H_over_L: float) -> pd.DataFrame:
    """The ring table, with the unit cell's ``eps_z`` at the same ``d`` (H/L of the ring) beside it.

    The cell value is read off the cell database ``cells`` (linear in ``delta1/L`` along
    the ring's ``H/L`` row; NaN where that row is not in the database or the
    cell did not converge), and ``eps_z_ring_over_cell`` shows the coupling.
    """
    row = cells[np.isclose(cells.H_over_L, H_over_L) & cells.converged.astype(bool)].sort_values("delta1_over_L")
    cols = ["delta1_over_L", "eps_z", "eps_phi", "dtheta_rad", "gamma", "converged", "reason", "newton_iterations", "unknowns"]
    frame = pd.DataFrame([{c: r.get(c) for c in cols} for r in records]).sort_values("delta1_over_L")
    if len(row):
        frame["eps_z_cell"] = np.interp(frame.delta1_over_L, row.delta1_over_L, row.eps_z, left=np.nan, right=np.nan)
    else:
        frame["eps_z_cell"] = np.nan
    frame["eps_z_ring_over_cell"] = frame.eps_z / frame.eps_z_cell
    return frame


def sensitivity_table(records: list[dict]) -> pd.DataFrame:
    """One line per ``(cell, interface law, k factor)`` of the sensitivity study, sorted so."""
    cols = ["H_over_L", "delta1_over_L", "interface_law", "k_factor", "eps_phi", "eps_z", "converged", "reason"]
    frame = pd.DataFrame([{c: r.get(c) for c in cols} for r in records])
    return frame.sort_values(["H_over_L", "delta1_over_L", "interface_law", "k_factor"])


def strip_table(records: list[dict]) -> pd.DataFrame:
    """The strip table (``tables/strip_strains.csv``): the strip points' :data:`STRIP_FIELDS`, one line per
    ``(H/L, delta1/L)``, strains NaN where a point failed."""
    return pd.DataFrame(records)[list(STRIP_FIELDS)].sort_values(["H_over_L", "delta1_over_L"])
