r"""How many rows, and how many cells around, can reach a target: the ranges and a suggestion.

A row of height :math:`H` inflates to :math:`H (1 + \varepsilon_z)` and a ring of ``n_phi`` cells of
width ``L`` (radius :math:`R = n_\phi L / 2\pi`) to :math:`r = R (1 + \varepsilon_\varphi)`, both over the
converged cells of the table.  So an axisymmetric target with radii in :math:`[r_{min}, r_{max}]` is
covered by every ``n_phi`` with

.. math::  \frac{2\pi\, r_{max}}{L (1 + \varepsilon_{\varphi,max})} \le n_\phi \le
           \frac{2\pi\, r_{min}}{L (1 + \varepsilon_{\varphi,min})},

and a target of height (or a path of length) :math:`Z` by every ``n_z`` with
:math:`Z / h_{max} \le n_z \le Z / h_{min}`, :math:`h = H (1 + \varepsilon_z)` over the table (a
path's rows: the ring's and the uniform rows', :func:`~kirigami.design.summary.length_reach`; with a
cell table, the tighter range of the rows laid along the target, whose curves fix their rings' heights).
The suggestion takes the middle of each range: the ``n_phi`` whose :math:`R` puts the target's mean
radius at the middle of the reachable hoop strains, and the ``n_z`` whose mean row height is the middle
of :math:`[h_{min}, h_{max}]`, so that the optimiser has room on both sides.  These are the reach checks of :func:`kirigami.design.summary.reach_warnings`, turned
into the values that pass them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kirigami.design.summary import length_reach
from kirigami.inputs.tables import CellTable, RingTable, cells_around_range
from kirigami.inputs.targets import Target


@dataclass(frozen=True)
class Sizing:
    """The reachable ranges (``None``: no value reaches the whole target) and the suggested values."""

    rows_range: tuple[int, int] | None
    rows: int
    n_phi_range: tuple[int, int] | None
    n_phi: int

    def describe(self, kind: str) -> str:
        """``rows 9 to 17 reach the height; n_phi 22 to 28 cover the radii``."""
        what = "height" if kind == "axisymmetric" else "length"
        out = [f"rows {self.rows_range[0]} to {self.rows_range[1]} reach the target's {what}" if self.rows_range
               else f"no row count reaches the target's {what} exactly"]
        if kind == "axisymmetric":
            out.append(f"n_phi {self.n_phi_range[0]} to {self.n_phi_range[1]} cover its radii" if self.n_phi_range
                       else "no n_phi covers all its radii")
        return "; ".join(out)


def _count_range(size: float, h_min: float, h_max: float) -> tuple[tuple[int, int] | None, int]:
    """Row counts ``n`` with ``n h_min <= size <= n h_max``, and the one whose mean row is mid-range."""
    lo, hi = max(1, math.ceil(size / h_max - 1e-9)), math.floor(size / h_min + 1e-9)
    mid = max(1, round(size / (0.5 * (h_min + h_max))))
    if lo > hi:
        return None, mid
    return (lo, hi), min(max(mid, lo), hi)


def suggest_sizing(target: Target, L: float, cells: CellTable | None = None, ring: RingTable | None = None,
                   ring_cells: int = 8) -> Sizing:
    """The ranges and the suggestion for ``target`` (axisymmetric: ``cells``; path: ``ring``, whose ``n_phi``
    is the ring's ``ring_cells``)."""
    if target.kind == "axisymmetric":
        ok = cells.converged
        ep = cells.eps_phi[ok]
        h = (cells.H_over_L[:, None] * L * (1 + cells.eps_z))[ok]
        r = target.points[:, 0]
        n_lo, n_hi = cells_around_range(float(r.min()), float(r.max()), float(ep.min()), float(ep.max()), L)
        e_mid = 0.5 * (ep.min() + ep.max())
        n_mid = max(3, round(2 * math.pi * float(np.mean(r)) / (L * (1 + e_mid))))
        n_range = (max(3, n_lo), n_hi) if max(3, n_lo) <= n_hi else None
        n_phi = min(max(n_mid, n_range[0]), n_range[1]) if n_range else n_mid
        rows_range, rows = _count_range(target.height, float(h.min()), float(h.max()))
        return Sizing(rows_range, rows, n_range, n_phi)
    reach = length_reach(target, 1, ring, cells, L)
    h_lo, h_hi = reach["row_height_range_mm"]
    rows_range, rows = _count_range(target.length, h_lo, h_hi)
    along = (reach.get("along_target") or {}).get("rows_that_fit")
    if along:   # laid along the target, its curves fixing their rings' heights: the tighter range
        rows_range, rows = tuple(along), round(0.5 * (along[0] + along[1]))
    return Sizing(rows_range, rows, (ring_cells, ring_cells), ring_cells)
