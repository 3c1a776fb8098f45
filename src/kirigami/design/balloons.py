r"""The balloons of the paper's Fig. 1e-g, predicted from the strain tables, and the non-planar centre line.

A *balloon* here is a given cut pattern (no optimisation): ``n_z`` rows of
``H/L = ring.H_over_L`` and ``n_phi = ring.n_cells`` cells around, every
cell of hinge ``delta1/L = d``, and in each row at most one *stiff* cell
(``delta1/L = ring.stiff_delta1_over_L``) in column ``c^i``:

* Fig. 1e, no stiff cells: every row has the unit cell's strains (cell
  table), ``h^i = H (1 + eps_z(H/L, d))``; the balloon stays straight and
  mostly elongates.
* Fig. 1f, the stiff cells in one column: every row is the ring of Fig. 3
  (ring table), ``h^i = H (1 + eps_z^ring(d))``, and turns by
  ``dtheta^i = dtheta^ring(d)`` towards its stiff cell; all in one plane.
* Fig. 1g, the stiff cells spread over the columns: each row bends towards
  another side, and the centre line leaves the plane (bends and twists).

**Non-planar centre line** (extends Eqs. 4-6, which the paper keeps planar).
Every row carries a material frame ``F^i = [e_1^i, e_2^i, t^i]`` (columns:
two directions in the row's plane and the axis), ``F^0 = I`` at the base.
The stiff cell of row ``i`` sits at the angle ``phi^i`` around the ring,
measured in the frame of the row below from ``e_1`` (the centre of column 0)
towards ``e_2``; it may be any real angle, a column ``c`` being
``phi = 2 pi c / n_phi``.  In local coordinates its direction and the in-plane
axis perpendicular to it are

.. math::

    \hat s^i = (\cos\varphi^i, \sin\varphi^i, 0), \qquad
    \hat a^i = \hat e_3 \times \hat s^i = (-\sin\varphi^i, \cos\varphi^i, 0),

and the row rotates the frame by ``dtheta^i`` about ``a^i`` (which turns the
axis towards the stiff cell: ``Q(a, alpha) t = t cos alpha + s sin alpha``).
With ``Q(a, alpha)`` the rotation (Rodrigues) and ``h^i`` the row's height,

.. math::

    F^i = F^{i-1} Q(\hat a^i, \Delta\theta^i), \qquad
    p^i = p^{i-1} + h^i \, F^{i-1} Q(\hat a^i, \tfrac12\Delta\theta^i) \hat e_3, \qquad p^0 = 0,

so row ``i`` is a chord of length ``h^i`` at its mid-height direction, and
``p^i`` is the centre of its top plane.  (``F^{i-1} Q F^{i-1,T}`` is the
rotation about ``F^{i-1} a^i``; written in the body frame, the frames are a
product of local rotations.)  For ``phi^i in {0, pi}`` every axis is
``+-e_2``, the rotations commute, and with ``beta^i = cos(phi^i) dtheta^i``
this is exactly Eqs. 5-6: ``theta^i = beta^i/2 + sum_{k<i} beta^k``,
``x^i = sum h^j sin theta^j``, ``z^i = sum h^j cos theta^j``
(:func:`kirigami.design.forward.path_rows`; a test checks it).

The inflated shape is a tube along ``p^0 .. p^n``, the section at ``p^i`` the
circle of radius ``R (1 + eps_phi(H/L, d))`` in the plane of ``e_1^i, e_2^i``
(the radius the path designs use, :class:`kirigami.design.problems.PathProblem`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd
import pyvista as pv

from kirigami.inputs.sections import Geometry, RingSettings
from kirigami.design.shapes import rings_to_polydata
from kirigami.geometry.sheet import Sheet
from kirigami.inputs.tables import CellTable, RingTable

log = logging.getLogger("kirigami")


class BalloonError(ValueError):
    """An impossible balloon request (columns, tables, ranges); the message says which."""


# --------------------------------------------------------------------------- the non-planar centre line


def rotation(axis, angle) -> np.ndarray:
    """Rodrigues: ``Q = I + sin(a) K + (1 - cos(a)) K^2``, ``K`` the cross-product matrix of the unit ``axis``.

    ``axis (..., 3)``, ``angle (...)``; returns ``(..., 3, 3)``.
    """
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    ang = np.asarray(angle, dtype=float)[..., None, None]
    K = np.zeros(a.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -a[..., 2], a[..., 1], -a[..., 0]
    K = K - np.swapaxes(K, -1, -2)
    return np.eye(3) + np.sin(ang) * K + (1.0 - np.cos(ang)) * (K @ K)


def frame_path(h, dtheta, phi) -> tuple[np.ndarray, np.ndarray]:
    """The centre line of rows of height ``h^i`` turning by ``dtheta^i`` towards the angle ``phi^i``.

    Returns ``(p, F)``: ``p (n+1, 3)`` the base ``p^0 = 0`` and the rows' top centres, ``F (n+1, 3, 3)``
    the frames ``[e_1, e_2, t]`` there (``F^0 = I``).  See the module docstring for the equations.
    """
    h, dtheta, phi = (np.asarray(v, dtype=float) for v in (h, dtheta, phi))
    n = h.size
    if dtheta.shape != (n,) or phi.shape != (n,):
        raise BalloonError(f"frame_path: h, dtheta and phi must have one value per row ({n}), "
                           f"got {dtheta.shape} and {phi.shape}")
    axes = np.stack([-np.sin(phi), np.cos(phi), np.zeros(n)], axis=-1)
    Q_full, Q_half = rotation(axes, dtheta), rotation(axes, dtheta / 2.0)
    e3 = np.array([0.0, 0.0, 1.0])
    p = np.zeros((n + 1, 3))
    F = np.zeros((n + 1, 3, 3))
    F[0] = np.eye(3)
    for i in range(n):
        p[i + 1] = p[i] + h[i] * (F[i] @ Q_half[i] @ e3)
        F[i + 1] = F[i] @ Q_full[i]
    return p, F


def tube(p, F, radius, n_sides: int = 48) -> pv.PolyData:
    """Closed tube through ``p (m, 3)``: at ``p_k`` the circle of ``radius_k`` spanned by ``F_k``'s ``e_1, e_2``."""
    p = np.asarray(p, float)
    radius = np.broadcast_to(np.asarray(radius, float), (len(p),))
    t = np.linspace(0.0, 2 * np.pi, n_sides, endpoint=False)
    e1, e2 = F[:, :, 0], F[:, :, 1]
    rings = p[:, None, :] + radius[:, None, None] * (np.cos(t)[None, :, None] * e1[:, None, :]
                                                     + np.sin(t)[None, :, None] * e2[:, None, :])
    return rings_to_polydata(rings, radius)


def out_of_plane(p) -> float:
    """Largest distance (mm) of the points ``p`` from their best-fit plane (0 for a planar centre line)."""
    q = np.asarray(p, float) - np.mean(p, axis=0)
    if len(q) < 4:
        return 0.0
    normal = np.linalg.svd(q, full_matrices=False)[2][-1]
    return float(np.abs(q @ normal).max())


def torsion(p) -> np.ndarray:
    """Discrete torsion at the interior joints: signed angle between successive binormals over the chord (1/mm).

    NaN where the line is locally straight (no binormal).
    """
    d = np.diff(np.asarray(p, float), axis=0)
    b = np.cross(d[:-1], d[1:])
    nb = np.linalg.norm(b, axis=1)
    ok = nb > 1e-12 * np.linalg.norm(d[:-1], axis=1) * np.linalg.norm(d[1:], axis=1)
    b = b / np.where(ok, nb, 1.0)[:, None]
    cos = np.clip(np.sum(b[:-1] * b[1:], axis=1), -1, 1)
    sign = np.sign(np.sum(np.cross(b[:-1], b[1:]) * d[1:-1], axis=1))
    tau = sign * np.arccos(cos) / np.linalg.norm(d[1:-1], axis=1)
    return np.where(ok[:-1] & ok[1:], tau, np.nan)


# --------------------------------------------------------------------------- a balloon from the tables


def stiff_columns(case: dict, n_rows: int, n_phi: int) -> np.ndarray:
    """Column of each row's stiff cell, ``-1`` for none: ``floor(first_column + columns_per_row * i) mod n_phi``."""
    if not case.get("stiff", False):
        return np.full(n_rows, -1)
    c = np.floor(case.get("first_column", 0) + case.get("columns_per_row", 0.0) * np.arange(n_rows) + 1e-9)
    return np.mod(c.astype(int), n_phi)


@dataclass
class Balloon:
    """A predicted balloon: per-row strains and turning, its centre line and frames."""

    name: str
    n_phi: int
    L: float
    H: float
    delta1_over_L: float
    stiff_delta1_over_L: float
    columns: np.ndarray       # (n,) stiff column per row, -1 none
    eps_z: np.ndarray         # (n,)
    eps_phi: np.ndarray       # (n,)
    dtheta: np.ndarray        # (n,)
    p: np.ndarray             # (n+1, 3)
    F: np.ndarray             # (n+1, 3, 3)

    @property
    def n_rows(self) -> int:
        return int(self.columns.size)

    @property
    def R(self) -> float:
        return self.n_phi * self.L / (2.0 * np.pi)

    @property
    def phi(self) -> np.ndarray:
        return np.where(self.columns >= 0, 2.0 * np.pi * np.maximum(self.columns, 0) / self.n_phi, 0.0)

    @property
    def h(self) -> np.ndarray:
        return self.H * (1.0 + self.eps_z)

    @property
    def radius(self) -> np.ndarray:
        return self.R * (1.0 + self.eps_phi)

    def shape(self, n_sides: int = 48) -> pv.PolyData:
        return tube(self.p, self.F, np.r_[self.radius[0], self.radius], n_sides)

    def sheet(self, geometry: Geometry) -> Sheet:
        d1 = np.full((self.n_rows, self.n_phi), self.delta1_over_L * self.L)
        rows = np.flatnonzero(self.columns >= 0)
        d1[rows, self.columns[rows]] = self.stiff_delta1_over_L * self.L
        return Sheet(L=self.L, b=geometry.slit_width_mm, delta2=geometry.delta2_over_L * self.L,
                     H=np.full(self.n_rows, self.H), delta1=d1)

    def rows(self) -> pd.DataFrame:
        """One line per row (0 at the base); ``x, y, z`` the centre of the row's top plane."""
        n = self.n_rows
        return pd.DataFrame({
            "index": np.arange(n), "H_mm": np.full(n, self.H), "H_over_L": np.full(n, self.H / self.L),
            "delta1_over_L": np.full(n, self.delta1_over_L), "stiff_column": self.columns,
            "phi_rad": np.where(self.columns >= 0, self.phi, np.nan), "dtheta_rad": self.dtheta,
            "eps_z": self.eps_z, "eps_phi": self.eps_phi, "h_mm": self.h, "radius_mm": self.radius,
            "x_mm": self.p[1:, 0], "y_mm": self.p[1:, 1], "z_mm": self.p[1:, 2]})

    def measures(self) -> dict:
        """Length, net bending angle, end point, out-of-plane distance and torsion of the centre line."""
        t_end = self.F[-1][:, 2]
        tau = torsion(self.p)
        return {"length_mm": float(self.h.sum()), "end_point_mm": self.p[-1].tolist(),
                "end_tangent": t_end.tolist(),
                "bending_angle_rad": float(np.arccos(np.clip(t_end[2], -1.0, 1.0))),
                "total_turning_rad": float(self.dtheta.sum()),
                "out_of_plane_mm": out_of_plane(self.p),
                "torsion_max_per_mm": float(np.nanmax(np.abs(tau))) if np.isfinite(tau).any() else 0.0,
                "radius_mm": float(self.radius.mean()), "lam_phi": float(1.0 + self.eps_phi.mean())}


def ring_row(ring: RingTable, d: float) -> tuple[float, float]:
    """``(eps_z, dtheta)`` of a ring row whose soft cells have ``delta1/L = d``: ``dtheta`` linear in ``d``
    between converged points, ``eps_z`` as the path designs read it (:meth:`RingTable.row` of that turning)."""
    dd = ring.delta1_over_L[ring.converged]
    if not dd[0] - 1e-12 <= d <= dd[-1] + 1e-12:
        raise BalloonError(f"balloons.delta1_over_L = {d:g} is outside the ring table's converged range "
                           f"[{dd[0]:g}, {dd[-1]:g}] ({ring.source}); extend ring.delta1_over_L or change it")
    dtheta = float(ring.dtheta_of(d))
    d_back, eps_z = (float(np.ravel(v)[0]) for v in ring.row(dtheta))
    if not (np.isfinite(eps_z) and abs(d_back - d) < 1e-9):
        raise BalloonError(f"balloons.delta1_over_L = {d:g}: the ring table ({ring.source}) has a failed point "
                           "next to it, no interpolation there")
    return eps_z, dtheta


@dataclass(frozen=True)
class BalloonSettings:
    """The ``balloons`` section (rows, soft cells' ``delta1/L``) with the ``geometry`` and ``ring`` it reads."""

    rows: int
    delta1_over_L: float
    geometry: Geometry
    ring: RingSettings

    @classmethod
    def from_config(cls, cfg: dict) -> BalloonSettings:
        """From the ``balloons``, ``geometry`` and ``ring`` sections of ``cfg``."""
        return cls(int(cfg["balloons"]["rows"]), float(cfg["balloons"]["delta1_over_L"]),
                   Geometry.from_config(cfg["geometry"]), RingSettings.from_config(cfg["ring"]))


def build_balloon(name: str, case: dict, settings: BalloonSettings, cells: CellTable, ring: RingTable | None) -> Balloon:
    """The balloon ``case`` of the ``balloons`` config section, from the tables."""
    L = settings.geometry.L_mm
    n, n_phi = settings.rows, settings.ring.n_cells
    H_over_L, d = settings.ring.H_over_L, float(case.get("delta1_over_L", settings.delta1_over_L))
    cols = stiff_columns(case, n, n_phi)
    ez_cell, ep_cell = (float(np.ravel(v)[0]) for v in cells.strains(H_over_L, d))
    if not (np.isfinite(ez_cell) and np.isfinite(ep_cell)):
        raise BalloonError(f"balloon {name}: the cell table ({cells.source}) has no converged strains at "
                           f"(H/L {H_over_L:g}, delta1/L {d:g})")
    eps_z = np.full(n, ez_cell)
    dtheta = np.zeros(n)
    if (cols >= 0).any():
        if ring is None:
            raise BalloonError(f"balloon {name} has stiff cells: it needs the ring table (ring.csv)")
        ez_ring, dth = ring_row(ring, d)
        stiff = cols >= 0
        eps_z[stiff], dtheta[stiff] = ez_ring, dth
    phi = 2.0 * np.pi * np.maximum(cols, 0) / n_phi
    p, F = frame_path(H_over_L * L * (1.0 + eps_z), dtheta, phi)
    b = Balloon(name, n_phi, L, H_over_L * L, d, settings.ring.stiff_delta1_over_L, cols, eps_z,
                np.full(n, ep_cell), dtheta, p, F)
    m = b.measures()
    log.info("balloon %s: %d rows x %d cells, delta1/L %g, stiff columns %s: length %.4g mm, bending %.4g rad, "
             "out of plane %.4g mm", name, n, n_phi, d, cols.tolist(), m["length_mm"], m["bending_angle_rad"],
             m["out_of_plane_mm"])
    return b


def balloon_summary(b: Balloon, case: dict, Pbar_N_per_mm: float) -> dict:
    """The summary.json record of a balloon (the pipeline adds its tables and cut pattern)."""
    return {
        "name": b.name, "kind": "balloon", "figure": case.get("figure", ""), "n_rows": b.n_rows, "n_phi": b.n_phi,
        "R_mm": b.R, "Pbar_N_per_mm": Pbar_N_per_mm, "P_kPa": 1000.0 * Pbar_N_per_mm / b.R, "H_over_L": b.H / b.L,
        "delta1_over_L": b.delta1_over_L, "stiff_delta1_over_L": b.stiff_delta1_over_L,
        "stiff_columns": b.columns.tolist(), "case": case, "measures": b.measures(),
        "centre_line": "non-planar frame model (kirigami.balloon.frame_path)"}
