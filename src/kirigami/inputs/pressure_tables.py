"""The strain tables at any pressure of the recorded load path, read off the load-path tables.

The cell and ring sweeps record their converged states at ``Pbar_k = f_k Pbar``
(``tables/cell_strains_path.csv``, ``tables/ring_path.csv``;
:mod:`kirigami.models.load_path`).  At a pressure ``Pbar`` between two recorded
ones every quantity of every point is linear in ``Pbar``,

    q(Pbar) = (1 - w) q(Pbar_k) + w q(Pbar_k+1),   w = (Pbar - Pbar_k) / (Pbar_k+1 - Pbar_k),

as the paper interpolates in ``H/L`` and ``delta1/L``; a point counts as
converged there only when it converged at both ends.  The result is an
ordinary one-pressure table (:class:`~kirigami.inputs.tables.CellTable`,
:class:`~kirigami.inputs.tables.RingTable`), so every design reads it unchanged.
A pressure outside the recorded range is refused: nothing is extrapolated.

``from_zero = True`` adds the deflated state (every strain 0 at ``Pbar = 0``) as
the first recorded pressure, for the frames of an inflation between zero and the
lowest recorded pressure; a design never reads below the lowest recorded one.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from kirigami.inputs.tables import (CELL_COLUMNS, RING_COLUMNS, CellTable, RingTable, TableError, grid_table,
                                    read_table, ring_table_from_frame)

#: a pressure within this relative distance of a recorded one is that one
SAME_PRESSURE = 1e-9
CELL_KEYS = ("H_over_L", "delta1_over_L")
RING_KEYS = ("delta1_over_L",)


class PressureError(TableError):
    """A pressure outside the range a load-path table records."""


def path_table_of(table: str | Path) -> Path:
    """The load-path table written beside a one-pressure table: ``cell_strains.csv`` -> ``cell_strains_path.csv``."""
    table = Path(table)
    return table.with_name(f"{table.stem}_path{table.suffix}")


def read_path_table(path: str | Path, columns: tuple[str, ...], keys: tuple[str, ...], what: str) -> pd.DataFrame:
    """The lines of a load-path table (``columns`` and ``Pbar_N_per_mm``), checked as a one-pressure table is."""
    df = read_table(path, (*columns, "Pbar_N_per_mm"), (*keys, "Pbar_N_per_mm"), what)
    if (df["Pbar_N_per_mm"] <= 0).any():
        raise TableError(f"{what} {path}: Pbar_N_per_mm must be > 0 (the deflated state is not a line of the table)")
    counts = df.groupby(list(keys)).size()
    if counts.nunique() != 1:
        raise TableError(f"{what} {path}: every point needs a line at every recorded pressure "
                         f"(lines per point range from {counts.min()} to {counts.max()})")
    return df


def recorded_pressures(df: pd.DataFrame) -> np.ndarray:
    """The recorded ``Pbar`` of a load-path table, ascending."""
    return np.unique(df["Pbar_N_per_mm"].to_numpy())


def with_deflated_state(df: pd.DataFrame, keys: tuple[str, ...]) -> pd.DataFrame:
    """``df`` with a line per point at ``Pbar = 0``, every strain 0, converged."""
    zero = df.drop_duplicates(list(keys)).copy()
    for c in zero.columns:
        if c not in keys and c != "converged":
            zero[c] = 0.0
    zero["converged"] = True
    return pd.concat([zero, df], ignore_index=True)


def frame_at(df: pd.DataFrame, keys: tuple[str, ...], Pbar: float, source: str, from_zero: bool = False) -> pd.DataFrame:
    """The lines of the load-path table ``df`` at ``Pbar``, linear in ``Pbar`` between the recorded pressures."""
    if from_zero:
        df = with_deflated_state(df, keys)
    P = recorded_pressures(df)
    tol = SAME_PRESSURE * P[-1]
    if not P[0] - tol <= Pbar <= P[-1] + tol:
        raise PressureError(f"Pbar = {Pbar:.6g} N/mm is outside the load path recorded in {source}: "
                            f"{P[0]:.6g} to {P[-1]:.6g} N/mm (nothing is extrapolated)")
    k = int(np.clip(np.searchsorted(P, Pbar, side="right") - 1, 0, P.size - 2)) if P.size > 1 else 0
    lo = df[df["Pbar_N_per_mm"] == P[k]].sort_values(list(keys)).reset_index(drop=True)
    if P.size == 1 or abs(Pbar - P[k]) <= tol:
        return lo
    hi = df[df["Pbar_N_per_mm"] == P[k + 1]].sort_values(list(keys)).reset_index(drop=True)
    if abs(Pbar - P[k + 1]) <= tol:
        return hi
    w = (Pbar - P[k]) / (P[k + 1] - P[k])
    out = lo.copy()
    for c in df.columns:
        if c not in keys and c != "converged":
            out[c] = (1.0 - w) * lo[c] + w * hi[c]
    out["converged"] = lo["converged"].to_numpy() & hi["converged"].to_numpy()
    out.loc[~out["converged"], [c for c in df.columns if c not in (*keys, "converged", "Pbar_N_per_mm")]] = np.nan
    return out


def cell_path_frame(path: str | Path) -> pd.DataFrame:
    """The lines of a cell load-path table (``cell_strains_path.csv``)."""
    return read_path_table(path, CELL_COLUMNS, CELL_KEYS, "cell load-path table")


def ring_path_frame(path: str | Path) -> pd.DataFrame:
    """The lines of a ring load-path table (``ring_path.csv``)."""
    return read_path_table(path, RING_COLUMNS, RING_KEYS, "ring load-path table")


def cell_table_at(path: str | Path, Pbar: float, from_zero: bool = False, frame: pd.DataFrame | None = None) -> CellTable:
    """The cell table at ``Pbar`` (see the module); ``frame``: the lines of ``path`` already read."""
    df = cell_path_frame(path) if frame is None else frame
    return grid_table(frame_at(df, CELL_KEYS, Pbar, str(path), from_zero), path, f"cell table at Pbar {Pbar:.6g}")


def ring_table_at(path: str | Path, Pbar: float, H_over_L: float, stiff_delta1_over_L: float | None = None,
                  from_zero: bool = False, frame: pd.DataFrame | None = None) -> RingTable:
    """The ring table at ``Pbar`` (see the module); ``frame``: the lines of ``path`` already read."""
    df = ring_path_frame(path) if frame is None else frame
    lines = frame_at(df, RING_KEYS, Pbar, str(path), from_zero)
    if from_zero and Pbar <= SAME_PRESSURE * recorded_pressures(df)[-1]:
        raise PressureError(f"a ring table at Pbar = 0 bends nowhere: every row is straight ({path})")
    return ring_table_from_frame(lines, path, H_over_L, stiff_delta1_over_L)
