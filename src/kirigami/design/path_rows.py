r"""The rows of a path design besides the paper's ring: the uniform (straight) row, the row heights a path
design can take, and a start that follows the target.

* :class:`UniformRow`: a row with no stiff cell, every cell at one ``delta1/L``, the cell table's strains,
  no turning (:class:`kirigami.design.problems.PathProblem` holds one).
* :func:`path_row_heights`: the shortest and the longest row (the reach of ``n_z`` rows in length).
* :class:`TargetMarch`: rows laid along the target one by one (the path designs' start, and how many rows
  the target's curves and straights take).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kirigami.inputs.tables import CellTable, RingTable, TableError

#: the share of a path row's variable ``|s| <= c`` that is a uniform (straight) row, when a cell table is given
STRAIGHT_SPAN = 0.5


@dataclass(frozen=True)
class UniformRow:
    r"""A uniform row of a path design: ``H/L = ring.H_over_L``, every cell at one ``delta1/L`` in
    ``[d_soft, d_stiff]`` (the cell table's softest, the ring's stiff value), no turning.

    Its strains are the cell table's at ``(H/L, delta1/L)``: at a fixed ``H/L`` the bilinear table is
    linear in ``delta1/L`` between grid values, so the table evaluated at the ``knots`` (grid values in the
    range, and its ends) and interpolated linearly between them is the table itself.
    """

    cells: CellTable
    H_over_L: float
    knots: np.ndarray   # delta1/L, ascending
    eps_z_knots: np.ndarray

    @classmethod
    def of(cls, cells: CellTable, ring: RingTable) -> UniformRow:
        (h0, h1), (d0, d1) = cells.bounds
        if not h0 - 1e-12 <= ring.H_over_L <= h1 + 1e-12:
            raise TableError(f"ring.H_over_L = {ring.H_over_L:g} is outside the cell table's H/L range "
                              f"[{h0:g}, {h1:g}] ({cells.source}): no uniform row of that height")
        top = min(float(ring.delta1_over_L[ring.converged].max()), d1)
        d = cells.delta1_over_L
        knots = np.unique(np.r_[d0, d[(d > d0) & (d < top)], top])
        return cls(cells, float(ring.H_over_L), knots, cells.strains(np.full_like(knots, ring.H_over_L), knots)[0])

    def delta1_over_L(self, position) -> np.ndarray:
        """``delta1/L`` at ``position`` in ``[0, 1]`` (0 the softest, 1 the stiff value)."""
        return self.knots[0] + (self.knots[-1] - self.knots[0]) * np.asarray(position, dtype=float)

    def position(self, delta1_over_L) -> np.ndarray:
        return (np.asarray(delta1_over_L, dtype=float) - self.knots[0]) / (self.knots[-1] - self.knots[0])

    def eps_z(self, delta1_over_L) -> np.ndarray:
        """The cell table's ``eps_z(H/L, delta1/L)`` (NaN next to a failed point, as the table)."""
        if np.all(np.isfinite(self.eps_z_knots)):
            return np.interp(delta1_over_L, self.knots, self.eps_z_knots)
        return self.cells.strains(np.full(np.shape(delta1_over_L), self.H_over_L), delta1_over_L)[0]

    def delta1_of_eps_z(self, eps_z: float) -> float:
        """The ``delta1/L`` of the uniform row of ``eps_z`` (``eps_z`` falls with ``delta1``); clipped to the range."""
        ok = np.isfinite(self.eps_z_knots)
        e, d = self.eps_z_knots[ok], self.knots[ok]
        if e.size < 2 or np.any(np.diff(e) >= 0):
            fine = np.linspace(self.knots[0], self.knots[-1], 4001)
            return float(fine[np.nanargmin(np.abs(self.eps_z(fine) - eps_z))])
        return float(np.interp(eps_z, e[::-1], d[::-1]))


def path_row_heights(ring: RingTable, cells: CellTable | None, L: float) -> tuple[float, float]:
    """The shortest and the longest row of a path design, mm: ``H (1 + eps_z)`` over the converged ring rows
    and (with a cell table) the uniform rows, from all-stiff to the softest straight row."""
    ez = ring.eps_z[ring.converged]
    if cells is not None:
        ez = np.r_[ez, UniformRow.of(cells, ring).eps_z_knots]
    h = ring.H_over_L * L * (1.0 + ez[np.isfinite(ez)])
    return float(h.min()), float(h.max())


def _tangent(polyline: np.ndarray):
    """``theta_P(s)``: the target's direction (from ``+z`` towards ``+x``) at arc length ``s``, linear between
    the segments' midpoints; and the target's length."""
    seg = np.diff(polyline, axis=0)
    ds = np.hypot(*seg.T)
    mid = np.cumsum(ds) - ds / 2.0
    ang = np.unwrap(np.arctan2(seg[:, 0], seg[:, 1]))
    return (lambda s: np.interp(s, mid, ang)), float(ds.sum())


def _march(theta_p, n_rows: int, h_straight: float, ring: RingTable, H: float, straight_below: float):
    """Rows one by one: each turns by what the target turns over it, ``beta^i = theta_P(s^i + h^i) - theta^{i-1}``
    (clipped to ``dtheta_max``; a ring's ``h = H (1 + eps_z)`` depends on its ``beta``: a few fixed-point
    passes), or is a straight row of ``h_straight`` where that turning is below ``straight_below``.
    ``(beta, straight, s)``: ``s^i`` the arc length reached after row ``i``."""
    beta, straight, reached = np.zeros(n_rows), np.zeros(n_rows, dtype=bool), np.zeros(n_rows)
    s = theta = 0.0
    for i in range(n_rows):
        b = float(theta_p(s + h_straight)) - theta
        h = h_straight
        if abs(b) < straight_below:
            straight[i] = True
            b = 0.0
        else:
            b = float(np.clip(b, -ring.dtheta_max, ring.dtheta_max))
            for _ in range(4):
                h = H * (1.0 + float(ring.row(abs(b))[1]))
                b = float(np.clip(theta_p(s + h) - theta, -ring.dtheta_max, ring.dtheta_max))
        beta[i] = b
        s, theta = s + h, theta + b
        reached[i] = s
    return beta, straight, reached


class TargetMarch:
    """Rows laid along a target (:func:`_march`) with straight rows of any height the uniform rows allow.

    A row is straight where the target turns over it by less than ``straight_fraction`` of ``dtheta_max``.
    """

    def __init__(self, polyline: np.ndarray, H: float, ring: RingTable, uniform: UniformRow,
                 straight_fraction: float = 0.05):
        self.theta_p, self.length = _tangent(polyline)
        self.H, self.ring, self.uniform = H, ring, uniform
        self.straight_below = straight_fraction * ring.dtheta_max
        ok = np.isfinite(uniform.eps_z_knots)
        self.h_lo, self.h_hi = (H * (1.0 + f(uniform.eps_z_knots[ok])) for f in (np.min, np.max))

    def __call__(self, n_rows: int, h_straight: float):
        return _march(self.theta_p, n_rows, h_straight, self.ring, self.H, self.straight_below)

    def reach(self, n_rows: int) -> tuple[np.ndarray, np.ndarray]:
        """The arc length ``k = 1..n_rows`` rows reach along the target with the shortest and with the longest
        straight rows (the first ``k`` rows of a march are the march of ``k`` rows)."""
        return self(n_rows, self.h_lo)[2], self(n_rows, self.h_hi)[2]

    def fit(self, n_rows: int):
        """``(beta, straight, delta1/L of the straight rows)``: the straight rows' height chosen (bisection) so
        that ``n_rows`` rows end where the target does, or as near as the straight rows' range allows."""
        lo, hi = self.h_lo, self.h_hi
        if self(n_rows, hi)[2][-1] <= self.length:
            lo = hi
        elif self(n_rows, lo)[2][-1] >= self.length:
            hi = lo
        for _ in range(40):
            if hi - lo < 1e-9:
                break
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self(n_rows, mid)[2][-1] < self.length else (lo, mid)
        h = 0.5 * (lo + hi)
        beta, straight, _ = self(n_rows, h)
        return beta, straight, self.uniform.delta1_of_eps_z(h / self.H - 1.0)
