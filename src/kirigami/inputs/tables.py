"""The FE strain tables the inverse design reads, and their interpolation.

* Cell table (Fig. 2a), ``tables/cell_strains.csv``: one line per grid point
  ``(H/L, delta1/L)`` of a full rectangular grid with ``eps_z``, ``eps_phi``
  and ``converged``.  Strains between grid points are bilinear in
  ``(H/L, delta1/L)`` (:class:`kirigami.inputs.bilinear.Bilinear`, the arithmetic
  of scipy's ``RegularGridInterpolator(method='linear')``), as in the paper.
* Ring table (Fig. 3b), ``tables/ring.csv``: one line per ``d = delta1/L`` of
  the seven soft cells of an 8-cell ring with ``eps_z``, ``dtheta_rad`` and
  ``converged``.  The design variable of a bending row is the signed turning
  ``beta``; the row's ``d`` follows from inverting the monotone curve
  ``|dtheta|(d)``, piecewise linear between table points, and its ``eps_z`` is
  linear in ``d`` on the same segment.
* Strip table (the S15b supercell, :func:`kirigami.models.supercell.strip_record`),
  ``tables/strip_strains.csv``: one line per grid point ``(H/L, delta1/L)``
  with ``strip_width_mm`` (``2 w_e``), the strip row's ``eps_z``, ``eps_phi``
  and ``converged``; bilinear as the cell table (:class:`StripTable`).

Points that did not converge are **excluded, and said so**: they are logged
when the table is read, and every query that would interpolate with a
non-zero weight on one of them (inside a grid rectangle, or a ring segment,
that touches a failed point) returns NaN.  The design objective turns NaN into
a large penalty, so an optimiser stays out of those regions, and a design
that still lands there is refused.  Nothing is filled in or extrapolated.
"""

from __future__ import annotations

import hashlib
import logging
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from kirigami.inputs.bilinear import Bilinear

log = logging.getLogger("kirigami")

CELL_COLUMNS = ("H_over_L", "delta1_over_L", "eps_z", "eps_phi", "converged")
RING_COLUMNS = ("delta1_over_L", "eps_z", "dtheta_rad", "converged")
STRIP_COLUMNS = ("H_over_L", "delta1_over_L", "strip_width_mm", "eps_z", "eps_phi", "converged")
#: |dtheta| below this (rad) of the wrong sign is FE noise around a straight ring
DTHETA_NOISE = 1e-6


class TableError(ValueError):
    """A strain table that cannot be used; the message names the file and the problem."""


def read_table(path: str | Path, columns: tuple[str, ...], keys: tuple[str, ...], what: str) -> pd.DataFrame:
    """Columns ``columns`` of the CSV ``path``; ``keys`` must be finite everywhere, the
    other numeric columns wherever ``converged`` is true."""
    path = Path(path)
    if not path.is_file():
        raise TableError(f"{what} {path} does not exist (it is written by the FE rules; or pass one by hand)")
    try:
        df = pd.read_csv(path, comment="#")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
        raise TableError(f"{what} {path} is not a readable CSV: {e}") from None
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise TableError(f"{what} {path} lacks the column(s) {', '.join(missing)} (has: {', '.join(map(str, df.columns))})")
    if df.empty:
        raise TableError(f"{what} {path} has no data lines")
    df = df[list(columns)].copy()
    df["converged"] = _as_bool(df["converged"], path, what)
    for c in columns:
        if c == "converged":
            continue
        num = pd.to_numeric(df[c], errors="coerce")
        bad = num.isna() & df[c].notna()
        if bad.any():
            k = int(np.flatnonzero(bad.to_numpy())[0])
            raise TableError(f"{what} {path}, data line {k + 1}: {c} = {df[c].iloc[k]!r} is not a number")
        df[c] = num.astype(float)
    for c in keys:
        if not np.all(np.isfinite(df[c])):
            raise TableError(f"{what} {path}: column {c} has a missing or non-finite value")
    strains = [c for c in columns if c != "converged" and c not in keys]
    conv = df["converged"].to_numpy()
    for c in strains:
        bad = conv & ~np.isfinite(df[c].to_numpy())
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise TableError(f"{what} {path}, data line {k + 1}: {c} is not finite at a point flagged converged")
    return df


def _as_bool(col: pd.Series, path: Path, what: str) -> np.ndarray:
    if col.dtype == bool:
        return col.to_numpy()
    words = {"true": True, "false": False, "1": True, "0": False, "1.0": True, "0.0": False, "yes": True, "no": False}
    out = []
    for k, v in enumerate(col.astype(str).str.strip().str.lower()):
        if v not in words:
            raise TableError(f"{what} {path}, data line {k + 1}: converged = {col.iloc[k]!r} is not a boolean")
        out.append(words[v])
    return np.array(out, dtype=bool)


def file_digest(path: str | Path) -> str:
    """sha256 of a file (recorded in the design summary)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@dataclass(frozen=True)
class CellTable:
    """Unit-cell strains on the grid ``H_over_L x delta1_over_L`` (NaN where not converged)."""

    H_over_L: np.ndarray
    delta1_over_L: np.ndarray
    eps_z: np.ndarray        # (nH, nd)
    eps_phi: np.ndarray      # (nH, nd)
    converged: np.ndarray    # (nH, nd) bool
    source: str = ""

    def __post_init__(self) -> None:
        failed = (~self.converged).astype(float)
        values = np.stack([np.where(self.converged, self.eps_z, 0.0),
                           np.where(self.converged, self.eps_phi, 0.0), failed], axis=-1)
        object.__setattr__(self, "_interp", Bilinear(np.asarray(self.H_over_L, float),
                                                     np.asarray(self.delta1_over_L, float), values))
        object.__setattr__(self, "_bounds", ((float(self.H_over_L[0]), float(self.H_over_L[-1])),
                                             (float(self.delta1_over_L[0]), float(self.delta1_over_L[-1]))))

    @property
    def bounds(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """``((H/L lo, hi), (delta1/L lo, hi))`` of the grid."""
        return self._bounds

    @property
    def failed_points(self) -> list[tuple[float, float]]:
        i, j = np.nonzero(~self.converged)
        return [(float(self.H_over_L[a]), float(self.delta1_over_L[b])) for a, b in zip(i, j)]

    def strains(self, H_over_L, delta1_over_L) -> tuple[np.ndarray, np.ndarray]:
        """``(eps_z, eps_phi)`` bilinear in ``(H/L, delta1/L)``; NaN next to a failed point or outside the grid."""
        H = np.asarray(H_over_L, dtype=float)
        d = np.asarray(delta1_over_L, dtype=float)
        (h0, h1), (d0, d1) = self.bounds
        tol = 1e-12
        outside = (H < h0 - tol) | (H > h1 + tol) | (d < d0 - tol) | (d > d1 + tol)
        v = self._interp(H.clip(h0, h1), d.clip(d0, d1))
        bad = outside | (v[..., 2] > 1e-12) | ~np.isfinite(v[..., 0])
        ez = np.where(bad, np.nan, v[..., 0])
        ep = np.where(bad, np.nan, v[..., 1])
        return ez, ep


def _grid(df: pd.DataFrame, path: str | Path, what: str) -> tuple[np.ndarray, np.ndarray, pd.DataFrame]:
    """``(H/L values, delta1/L values, the lines sorted by both)`` of a full rectangular grid; else refused."""
    Hs = np.unique(df["H_over_L"].to_numpy())
    ds = np.unique(df["delta1_over_L"].to_numpy())
    if Hs.size < 2 or ds.size < 2:
        raise TableError(f"{what} {path}: needs at least two H/L and two delta1/L values to interpolate "
                         f"(has {Hs.size} and {ds.size})")
    key = df[["H_over_L", "delta1_over_L"]].round(12)
    if key.duplicated().any():
        k = int(np.flatnonzero(key.duplicated().to_numpy())[0])
        raise TableError(f"{what} {path}, data line {k + 1}: grid point "
                         f"({df['H_over_L'].iloc[k]:g}, {df['delta1_over_L'].iloc[k]:g}) appears twice")
    if len(df) != Hs.size * ds.size:
        have = set(map(tuple, key.to_numpy()))
        miss = [(h, d) for h in Hs for d in ds if (round(h, 12), round(d, 12)) not in have]
        raise TableError(f"{what} {path}: the grid {Hs.size} x {ds.size} is not full; missing "
                         + ", ".join(f"(H/L {h:g}, delta1/L {d:g})" for h, d in miss[:6]))
    df = df.sort_values(["H_over_L", "delta1_over_L"])
    if not df["converged"].any():
        raise TableError(f"{what} {path}: no grid point converged; there is nothing to interpolate")
    return Hs, ds, df


def grid_table(df: pd.DataFrame, path: str | Path, what: str) -> CellTable:
    """The strains of a grid file as a :class:`CellTable` (failed points logged and excluded)."""
    Hs, ds, df = _grid(df, path, what)
    shape = (Hs.size, ds.size)
    conv = df["converged"].to_numpy().reshape(shape)
    table = CellTable(Hs, ds, df["eps_z"].to_numpy().reshape(shape), df["eps_phi"].to_numpy().reshape(shape),
                      conv, str(path))
    if not conv.all():
        log.warning("%s %s: %d grid point(s) did not converge and are excluded (no interpolation "
                    "in the grid rectangles around them): %s", what, path, (~conv).sum(),
                    ", ".join(f"(H/L {h:g}, delta1/L {d:g})" for h, d in table.failed_points))
    return table


def load_cell_table(path: str | Path) -> CellTable:
    """Read ``cell_strains.csv``; refuse a grid that is not full and rectangular."""
    return grid_table(read_table(path, CELL_COLUMNS, ("H_over_L", "delta1_over_L"), "cell table"), path, "cell table")


@dataclass(frozen=True)
class StripTable:
    """A strip row's strains (the S15b supercell FE) on a grid of ``(H/L, delta1/L)``, bilinear between.

    ``cells`` holds the supercell's ``eps_z``, ``eps_phi`` as a :class:`CellTable` (same interpolation, NaN
    next to a failed point or outside the grid); ``strip_width_mm`` the ``2 w_e`` of each grid point.
    """

    cells: CellTable
    strip_width_mm: np.ndarray   # (nH, nd)

    @property
    def bounds(self) -> tuple[tuple[float, float], tuple[float, float]]:
        return self.cells.bounds

    @property
    def source(self) -> str:
        return self.cells.source

    def strains(self, H_over_L, delta1_over_L) -> tuple[np.ndarray, np.ndarray]:
        """``(eps_z, eps_phi)`` of a strip row, bilinear in ``(H/L, delta1/L)``."""
        return self.cells.strains(H_over_L, delta1_over_L)


def load_strip_table(path: str | Path) -> StripTable:
    """Read ``strip_strains.csv``; refuse a grid that is not full and rectangular or a width that is not >= 0."""
    what = "strip table"
    df = read_table(path, STRIP_COLUMNS, ("H_over_L", "delta1_over_L", "strip_width_mm"), what)
    if (df["strip_width_mm"] < 0).any():
        k = int(np.flatnonzero((df["strip_width_mm"] < 0).to_numpy())[0])
        raise TableError(f"{what} {path}, data line {k + 1}: strip_width_mm = {df['strip_width_mm'].iloc[k]:g} < 0")
    cells = grid_table(df, path, what)
    width = _grid(df, path, what)[2]["strip_width_mm"].to_numpy().reshape(cells.eps_z.shape)
    return StripTable(cells, width)


@dataclass(frozen=True)
class RingTable:
    """Ring strains against the soft cells' ``d = delta1/L`` (sorted ascending).

    ``dtheta`` is the magnitude of the ring's bending angle (rad), strictly
    decreasing in ``d`` over the converged points; ``H_over_L`` the ring's
    cell height.
    """

    delta1_over_L: np.ndarray
    eps_z: np.ndarray
    dtheta: np.ndarray
    converged: np.ndarray
    H_over_L: float
    source: str = ""

    def __post_init__(self) -> None:
        ok = self.converged
        if ok.sum() < 2:
            raise TableError(f"ring table {self.source}: fewer than two converged points, nothing to interpolate")
        d, th = self.delta1_over_L[ok], self.dtheta[ok]
        if np.any(np.diff(th) >= 0):
            k = int(np.flatnonzero(np.diff(th) >= 0)[0])
            raise TableError(
                f"ring table {self.source}: |dtheta| must fall strictly as delta1/L grows so that a bending angle "
                f"gives one delta1; it does not between delta1/L = {d[k]:g} (|dtheta| = {th[k]:.6g}) and "
                f"{d[k + 1]:g} (|dtheta| = {th[k + 1]:.6g})")
        # gaps: consecutive converged points with a failed point between them
        idx = np.flatnonzero(ok)
        gaps = [(float(self.delta1_over_L[a]), float(self.delta1_over_L[b])) for a, b in zip(idx[:-1], idx[1:]) if b - a > 1]
        object.__setattr__(self, "_gaps", gaps)

    @property
    def dtheta_max(self) -> float:
        """The largest bending angle a row can make (converged points only)."""
        return float(self.dtheta[self.converged].max())

    @property
    def dtheta_min(self) -> float:
        return float(self.dtheta[self.converged].min())

    @property
    def failed_points(self) -> list[float]:
        return [float(d) for d in self.delta1_over_L[~self.converged]]

    def row(self, beta_abs) -> tuple[np.ndarray, np.ndarray]:
        """``(delta1/L, eps_z)`` of the ring row that bends by ``|beta|``; NaN where it cannot."""
        b = np.asarray(beta_abs, dtype=float)
        ok = self.converged
        th, d, ez = self.dtheta[ok][::-1], self.delta1_over_L[ok][::-1], self.eps_z[ok][::-1]
        tol = 1e-12
        bad = (b < th[0] - tol) | (b > th[-1] + tol) | ~np.isfinite(b)
        bc = np.clip(b, th[0], th[-1])
        dd = np.interp(bc, th, d)
        ee = np.interp(bc, th, ez)
        for lo, hi in self._gaps:
            bad |= (dd > lo + tol) & (dd < hi - tol)
        return np.where(bad, np.nan, dd), np.where(bad, np.nan, ee)

    def dtheta_of(self, delta1_over_L) -> np.ndarray:
        """``|dtheta|(d)``, linear between converged points (for figures and checks)."""
        ok = self.converged
        return np.interp(delta1_over_L, self.delta1_over_L[ok], self.dtheta[ok])


def load_ring_table(path: str | Path, H_over_L: float, stiff_delta1_over_L: float | None = None) -> RingTable:
    """Read ``ring.csv``; the bending sign convention is taken from its largest ``|dtheta|``.

    The ring bends towards its stiff cell whatever sign the FE reports, so
    only the magnitude enters the design; a table whose angles change sign
    beyond :data:`DTHETA_NOISE` is refused.  At ``d = stiff_delta1_over_L``
    every cell is the same and the ring is straight by symmetry: the FE's
    value there (round-off) is replaced by 0, so that a straight row exists.
    """
    return ring_table_from_frame(read_table(path, RING_COLUMNS, ("delta1_over_L",), "ring table"), path, H_over_L,
                                 stiff_delta1_over_L)


def ring_table_from_frame(df: pd.DataFrame, path: str | Path, H_over_L: float,
                          stiff_delta1_over_L: float | None = None) -> RingTable:
    """The :class:`RingTable` of the lines ``df`` of a ring table (read from ``path``; see :func:`load_ring_table`)."""
    df = df.sort_values("delta1_over_L")
    d = df["delta1_over_L"].to_numpy()
    if np.any(np.diff(d) <= 0):
        raise TableError(f"ring table {path}: delta1/L values repeat")
    conv = df["converged"].to_numpy()
    th = df["dtheta_rad"].to_numpy()
    thc = th[conv]
    if thc.size:
        sign = np.sign(thc[np.argmax(np.abs(thc))]) or 1.0
        wrong = conv & (sign * th < -DTHETA_NOISE)
        if wrong.any():
            raise TableError(f"ring table {path}: dtheta changes sign (e.g. at delta1/L = {d[wrong][0]:g}); "
                             "one stiff cell bends the ring one way only")
        th = np.where(conv, np.maximum(sign * th, 0.0), np.nan)
        if stiff_delta1_over_L is not None:
            same = conv & np.isclose(d, stiff_delta1_over_L, rtol=0, atol=1e-9)
            if same.any() and np.abs(th[same]).max() > DTHETA_NOISE:
                log.warning("ring table %s: dtheta = %.3g rad at delta1/L = stiff value %g, where symmetry gives 0; "
                            "set to 0", path, float(th[same].max()), stiff_delta1_over_L)
            th = np.where(same, 0.0, th)
    table = RingTable(d, df["eps_z"].to_numpy(), th, conv, float(H_over_L), str(path))
    if not conv.all():
        log.warning("ring table %s: point(s) delta1/L = %s did not converge and are excluded (no interpolation "
                    "across them)", path, ", ".join(f"{x:g}" for x in table.failed_points))
    return table


def cells_around_range(r_min: float, r_max: float, eps_phi_min: float, eps_phi_max: float, L: float) -> tuple[int, int]:
    """The ``n_phi`` whose radii ``R (1 + eps_phi)``, ``R = n_phi L / 2 pi``, cover ``[r_min, r_max]``:
    ``2 pi r_max / (L (1 + eps_phi_max)) <= n_phi <= 2 pi r_min / (L (1 + eps_phi_min))`` (empty when lo > hi)."""
    return (math.ceil(2 * math.pi * r_max / (L * (1 + eps_phi_max)) - 1e-9),
            math.floor(2 * math.pi * r_min / (L * (1 + eps_phi_min)) + 1e-9))
