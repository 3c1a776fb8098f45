"""Strips cut out of a cell row (the removal strategy of Eq. 8): their width, place and the checks.

A strip row has one vertical strip of width ``2 w_e`` (the full row height) cut out of every second cell,
centred at ``x = L/4`` of the cell, midway between its two columns of ``delta1`` hinges:

    2 w_e = L/2 - 2 delta1          (rule ``paper``: from one hinge column to the next)
    2 w_e = L/2 - 2 delta1 - b      (rule ``tip_to_tip``: stop at the slit tips)

A strip wider than ``L/2 - 2 delta1`` would cut through those hinges, one as wide as the cell would cut the
row apart: both are refused (:func:`check_strip`).
"""

from __future__ import annotations

import numpy as np

STRIP_RULES = ("paper", "tip_to_tip")
TOL = 1e-9
#: how far (mm) a strip may pass the hinge columns before it is refused: the rounding of a design table
#: read back from its CSV (10 significant digits), far below any cutter's resolution
CUT_TOL = 1e-6


class RemovalError(ValueError):
    """An impossible removal (a strip wider than the cell, through the hinges, ...); the message says which."""


def check_strip(two_w_e, L: float, delta1, b: float = 0.0, where: str = "") -> None:
    """Refuse a strip of width ``2 w_e`` that cannot be cut out of a cell of width ``L``.

    Allowed: ``0 < 2 w_e <= L/2 - 2 delta1`` (from one column of ``delta1`` hinges to the next, never through
    them), which also keeps it narrower than the cell.
    """
    at = f" ({where})" if where else ""
    w = np.asarray(two_w_e, dtype=float)
    d = np.broadcast_to(np.asarray(delta1, dtype=float), w.shape)
    if np.any(~np.isfinite(w)) or np.any(w <= 0):
        raise RemovalError(f"removed strip width 2 w_e = {two_w_e} mm{at} must be > 0 and finite")
    if np.any(w >= L):
        raise RemovalError(f"removed strip width 2 w_e = {two_w_e} mm{at} is not narrower than the cell "
                           f"(L = {L:g} mm): it would cut the row apart")
    lim = L / 2 - 2 * d
    if np.any(w > lim + CUT_TOL):
        k = int(np.flatnonzero(w > lim + CUT_TOL)[0]) if w.ndim else 0
        raise RemovalError(f"removed strip width 2 w_e = {float(w.flat[k]):.4g} mm{at} is wider than the space "
                           f"between the cell's hinge columns, L/2 - 2 delta1 = {float(lim.flat[k]):.4g} mm "
                           f"(delta1 = {float(d.flat[k]):.4g} mm): it would cut through the delta1 hinges")


def strip_width(delta1, L: float, b: float, rule: str = "paper"):
    """Per-row strip width ``2 w_e``: ``L/2 - 2 delta1`` (``paper``) or ``L/2 - 2 delta1 - b`` (``tip_to_tip``)."""
    if rule not in STRIP_RULES:
        raise RemovalError(f"strip rule {rule!r} is not one of {', '.join(STRIP_RULES)}")
    d = np.asarray(delta1, dtype=float)
    w = L / 2 - 2 * d - (b if rule == "tip_to_tip" else 0.0)
    check_strip(w, L, d, b)
    return w


def strip_rect(cell: int, y0: float, H: float, L: float, two_w_e: float, delta1: float, b: float = 0.0):
    """The strip cut out of cell ``cell`` of a row ``[y0, y0 + H]``: ``(x0, y0, x1, y1)``, centred at ``x = L/4``."""
    check_strip(two_w_e, L, delta1, b, where=f"cell {cell}")
    xc = cell * L + L / 4
    return (xc - two_w_e / 2, y0, xc + two_w_e / 2, y0 + H)


def strip_cells(n_phi: int) -> list[int]:
    """Cells of a strip row that carry a strip: every second one (``0, 2, ...``), ``w_e`` per cell on average."""
    if n_phi % 2:
        raise RemovalError(f"n_phi = {n_phi}: strips in every second cell need an even number of cells around")
    return list(range(0, n_phi, 2))
