"""Kirigami geometry: cell parameters, their validation, and the slit layout.

A unit cell is the rectangle ``[0, L] x [0, H]`` (``x`` circumferential, ``y``
axial).  Slits are centred at the grid vertices ``(i L/2, j H/2)``: horizontal
where ``i + j`` is even, vertical where it is odd.  Every slit is a slot of
width ``b`` with rounded tips (radius ``b/2``).  A horizontal slit leaves a
ligament ``delta1`` between its tip and the side of the vertical slit next to
it, so its tip-to-tip length is ``L - b - 2 delta1``; a vertical slit leaves
``delta2`` (length ``H - b - 2 delta2``).  The slits leave four panels per cell
joined by the hinges (rotating-rectangles kirigami).

A *sheet* is a grid of such cells: ``n_rows`` rows, each with its own height
``H[j]``, and ``n_cols`` cells around, each with its own ``delta1[j, i]``.  The
unit cell is the 1 x 1 sheet, the ring of section 4 of DESIGN.md a 1 x 8 sheet,
the column model of section 8 an ``n_z`` x 1 sheet.

A slit shared by two cells takes half its length from each: a horizontal slit
on a column boundary leaves ``delta1`` of the cell on each side; on a row
boundary (where two rows of different ``delta1`` meet) it uses the mean of the
two rows' ``delta1`` for that column; a vertical slit on a row boundary takes
``H/2 - b/2 - delta2`` from each row.  All lengths are in mm.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


class GeometryError(ValueError):
    """A geometrically impossible or out-of-range kirigami parameter."""


@dataclass(frozen=True)
class Slit:
    """A slot of width ``b`` whose tip-circle centres are ``(x0, y0)`` and ``(x1, y1)``.

    The tip-to-tip length is ``|p1 - p0| + b``.  ``kind`` is ``"h"`` or ``"v"``.
    """

    x0: float
    y0: float
    x1: float
    y1: float
    b: float
    kind: str

    @property
    def length(self) -> float:
        """Tip-to-tip length ``|p1 - p0| + b``."""
        return float(np.hypot(self.x1 - self.x0, self.y1 - self.y0) + self.b)

    @property
    def centre(self) -> tuple[float, float]:
        return (0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))

    def area(self) -> float:
        """Slot area ``(length - b) b + pi b^2 / 4``."""
        return (self.length - self.b) * self.b + np.pi * self.b**2 / 4.0

    def shifted(self, dx: float, dy: float) -> "Slit":
        return Slit(self.x0 + dx, self.y0 + dy, self.x1 + dx, self.y1 + dy, self.b, self.kind)


def _require(ok: bool, name: str, value: float, allowed: str) -> None:
    if not ok:
        raise GeometryError(f"{name} = {value:g} is not allowed: {allowed}")


def check_cell(L: float, H: float, delta1: float, delta2: float, b: float, where: str = "") -> None:
    """Refuse a cell that cannot be cut, naming the offending parameter.

    Conditions: every size positive; each slit longer than its own width,
    ``L - b - 2 delta1 > b`` and ``H - b - 2 delta2 > b`` (equivalently the
    ligament is narrower than the panel it joins, ``delta1 < L/2 - b`` and
    ``delta2 < H/2 - b``).
    """
    at = f" ({where})" if where else ""
    for name, value in (("L", L), ("H", H), ("delta1", delta1), ("delta2", delta2), ("b", b)):
        _require(np.isfinite(value) and value > 0, f"{name}{at}", value, "it must be a positive finite length in mm")
    _require(
        delta1 < L / 2 - b,
        f"delta1{at}",
        delta1,
        f"the horizontal slit (tip-to-tip L - b - 2 delta1) must be longer than its width b, "
        f"i.e. 0 < delta1 < L/2 - b = {L / 2 - b:g} mm (delta1/L < {(L / 2 - b) / L:.4f})",
    )
    _require(
        delta2 < H / 2 - b,
        f"delta2{at}",
        delta2,
        f"the vertical slit (tip-to-tip H - b - 2 delta2) must be longer than its width b, "
        f"i.e. 0 < delta2 < H/2 - b = {H / 2 - b:g} mm (needs H > 2 (b + delta2) = {2 * (b + delta2):g} mm)",
    )


@dataclass(frozen=True)
class Sheet:
    """A grid of kirigami cells: ``H[j]`` per row, ``delta1[j, i]`` per cell (mm)."""

    L: float
    b: float
    delta2: float
    H: np.ndarray
    delta1: np.ndarray
    _validated: bool = field(default=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        H = np.atleast_1d(np.asarray(self.H, dtype=float))
        d1 = np.asarray(self.delta1, dtype=float)
        if d1.ndim == 0:
            d1 = np.full((H.size, 1), float(d1))
        elif d1.ndim == 1:
            d1 = d1.reshape(H.size, -1) if d1.size != H.size else d1[:, None]
        if d1.shape[0] != H.size:
            raise GeometryError(f"delta1 has {d1.shape[0]} rows but H has {H.size}")
        object.__setattr__(self, "H", H)
        object.__setattr__(self, "delta1", d1)
        for j in range(H.size):
            for i in range(d1.shape[1]):
                check_cell(self.L, H[j], d1[j, i], self.delta2, self.b, where=f"row {j}, cell {i}")

    @property
    def n_rows(self) -> int:
        return int(self.H.size)

    @property
    def n_cols(self) -> int:
        return int(self.delta1.shape[1])

    @property
    def width(self) -> float:
        return self.n_cols * self.L

    @property
    def height(self) -> float:
        return float(self.H.sum())

    @property
    def row_bottoms(self) -> np.ndarray:
        """``Y_j``: the bottom of row ``j`` (and ``Y_n`` the top of the sheet)."""
        return np.concatenate([[0.0], np.cumsum(self.H)])


def unit_cell(L: float, H: float, delta1: float, delta2: float, b: float) -> Sheet:
    """The single periodic cell ``[0, L] x [0, H]``."""
    return Sheet(L=L, b=b, delta2=delta2, H=np.array([H]), delta1=np.array([[delta1]]))


def sheet_slits(sheet: Sheet, periodic_y: bool = True) -> list[Slit]:
    """All slits that reach into the sheet ``[0, W] x [0, sum H]``.

    The sheet is periodic around (``x``); with ``periodic_y`` also axially
    (rows wrap), otherwise the bottom and top edges cut through the slits on
    them, and those edge slits take the parameters of their only row.  Slits
    crossing the boundary are returned as every periodic image that overlaps
    the domain, so a mesher can clip them to it.
    """
    L, b, d2 = sheet.L, sheet.b, sheet.delta2
    H, D1 = sheet.H, sheet.delta1
    nr, nc = sheet.n_rows, sheet.n_cols
    Y = sheet.row_bottoms
    W = sheet.width

    def d1(j: int, i: int) -> float:
        return float(D1[j % nr, i % nc])

    def row_boundary_d1(j: int, i: int) -> float:
        """delta1 of a horizontal slit on the boundary below row j, column i."""
        if periodic_y:
            return 0.5 * (d1(j - 1, i) + d1(j, i))
        return d1(min(max(j, 0), nr - 1), i)

    def row_height(j: int) -> float:
        if periodic_y:
            return float(H[j % nr])
        return float(H[min(max(j, 0), nr - 1)])

    slits: list[Slit] = []
    for j in range(nr + 1):
        y = float(Y[j])
        for i in range(nc):
            x = i * L
            # horizontal slit on vertex (x, y): left half in cell i-1, right half in cell i
            left = x - L / 2 + b + row_boundary_d1(j, i - 1)
            right = x + L / 2 - b - row_boundary_d1(j, i)
            slits.append(Slit(left, y, right, y, b, "h"))
            # vertical slit on vertex (x + L/2, y): lower half in row j-1, upper half in row j
            below = y - row_height(j - 1) / 2 + b + d2
            above = y + row_height(j) / 2 - b - d2
            slits.append(Slit(x + L / 2, below, x + L / 2, above, b, "v"))
        if j == nr:
            break
        h = float(H[j])
        for i in range(nc):
            x = i * L
            # interior horizontal slit of cell (j, i)
            slits.append(Slit(x + b + d1(j, i), y + h / 2, x + L - b - d1(j, i), y + h / 2, b, "h"))
            # vertical slit on the column boundary x, middle of row j
            slits.append(Slit(x, y + b + d2, x, y + h - b - d2, b, "v"))
    # periodic images around: the slits on x = 0 also stand at x = W
    images = [s.shifted(W, 0.0) for s in slits if min(s.x0, s.x1) - b / 2 < 0.0]
    images += [s.shifted(-W, 0.0) for s in slits if max(s.x0, s.x1) + b / 2 > W]
    slits += images
    if periodic_y:
        Ht = sheet.height
        # rows wrap: the slits on y = 0 already stand at y = Ht (j = nr above)
        slits = [s for s in slits if max(s.y0, s.y1) + b / 2 > 0 and min(s.y0, s.y1) - b / 2 < Ht]
    return _unique(slits)


def _unique(slits: list[Slit]) -> list[Slit]:
    seen: set[tuple] = set()
    out = []
    for s in slits:
        key = tuple(np.round([s.x0, s.y0, s.x1, s.y1], 9)) + (s.kind,)
        if key not in seen:
            seen.add(key)
            out.append(s)
    return out
