r"""The two design problems of Jin et al. 2020 as objectives on normalised variables.

**Axisymmetric profile** ``A`` (Eqs. 1-3).  Row ``i`` (``i = 0`` at the base)
has height ``H^i`` and hinge ``delta1^i``; its strains come from the cell
table, ``eps^i = eps(H^i/L, delta1^i/L)``.  Inflated, the row sits at

.. math::

    r^i = R (1 + \varepsilon_\varphi^i), \qquad
    z^i = \tfrac12 H^i (1 + \varepsilon_z^i) + \sum_{j<i} H^j (1 + \varepsilon_z^j),

``R = n_phi L / 2 pi``, and the design minimises

.. math::

    f_A = |z^\mathrm{top} - H_A| + \sum_i d\big[(r^i, z^i), A\big],
    \qquad z^\mathrm{top} = \sum_i H^i (1 + \varepsilon_z^i),

``d`` the distance to the closest point of the target polyline, ``H_A`` its
height.

**Planar path** ``P`` (Eqs. 4-6).  Every bending row is a ring of ``H/L = 0.5`` with
one stiff cell at angle ``phi^i`` (0 or pi) and ``n_phi - 1`` cells of hinge
``delta1^i``; the ring bends by ``dtheta(delta1^i)`` towards its stiff cell.
The design variable is the signed turning ``beta^i = cos(phi^i) dtheta^i`` in
``[-dtheta_max, dtheta_max]``; ``delta1^i`` follows by inverting the monotone
ring curve (:meth:`kirigami.inputs.tables.RingTable.row`) and ``phi^i = 0`` for
``beta^i >= 0`` (bending towards ``+x``), ``pi`` otherwise.  With
``h^i = H (1 + eps_z^i)`` (ring table),

.. math::

    \theta^j = \tfrac12 \beta^j + \sum_{k<j} \beta^k, \qquad
    x^i = \sum_{j\le i} h^j \sin\theta^j, \qquad
    z^i = \sum_{j\le i} h^j \cos\theta^j,

so ``(x^i, z^i)`` is the centre of row ``i``'s top plane, reached along the
chord of row ``i`` at its mid-height direction; the design minimises

.. math::

    f_P = \Big|\sum_i h^i - L_P\Big| + \sum_i d\big[(x^i, z^i), P\big].

(The equations are those of DESIGN.md section 6; the paper's full text was
not at hand to cross-check the indices of Eqs. 5-6.)

**Straight rows.**  With the cell table a row may also be *uniform*: no stiff
cell, every cell at one ``delta1^i`` (:class:`~kirigami.design.path_rows.UniformRow`),
``eps_z^i`` the cell table's at ``(H/L, delta1^i/L)``, ``beta^i = 0``.  (In the
paper's model a straight row is the stiff ring, the shortest row there is, so
length on a straight part could only be bought by zig-zags of full bends.)  One
variable per row, ``s = 2u - 1``, passes through both kinds
(:meth:`PathProblem.rows_at`): ``|s| <= c`` a uniform row, softest (longest) at
``s = 0``, at the ring's stiff value at ``|s| = c``, where it is the ring at
``beta = 0``; beyond, the ring turning by ``sign(s) dtheta_max (|s| - c)/(1 - c)``.
The row's height ``H (1 + eps_z)`` and turning are continuous in ``s``.

Every problem sees its variables scaled to their bounds, ``u in [0, 1]^n``
(``H`` and ``delta1`` of a row differ by two orders of magnitude in mm).  A
row that lands where the tables have no converged data costs :data:`PENALTY`
mm, so every optimiser stays out.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from kirigami.design.forward import axisymmetric_rows, path_rows, polyline_distance, simplified
from kirigami.design.path_rows import STRAIGHT_SPAN, TargetMarch, UniformRow, path_row_heights
from kirigami.inputs.tables import CellTable, RingTable
from kirigami.inputs.targets import Target

KINDS = ("axisymmetric", "path")
#: objective (mm) charged per row that falls where the tables have no converged data
PENALTY = 1.0e6


class DesignError(ValueError):
    """An impossible design request (rows, cells, kind, tables); the message says which."""


@dataclass(frozen=True)
class RowCorrection:
    """Per-row additive strain corrections ``c^i`` of an axisymmetric design: its rows inflate to
    ``eps^i = eps_table(H^i/L, delta1^i/L) + c^i`` (the FE-true loop: ``c`` from the column FE)."""

    eps_z: np.ndarray
    eps_phi: np.ndarray


def shape_objective(size_error, d2, n_bad, smoothing: float = 0.0) -> np.ndarray | float:
    """``|size error| + sum_i d_i`` (mm) from the squared row distances ``d2`` (..., n_rows); with
    ``smoothing = s > 0`` each ``|a|`` becomes ``sqrt(a^2 + s^2) - s``; ``PENALTY (1 + n_bad)`` where
    ``n_bad`` rows are outside the table."""
    with np.errstate(invalid="ignore"):
        if smoothing > 0:
            s2 = smoothing**2
            f = np.sqrt(size_error**2 + s2) + np.sqrt(d2 + s2).sum(axis=-1) - smoothing * (1 + d2.shape[-1])
        else:
            f = np.abs(size_error) + np.sqrt(d2).sum(axis=-1)
    f = np.where(n_bad > 0, PENALTY * (1.0 + n_bad), f)
    return float(f) if np.ndim(f) == 0 else f


class Problem:
    """An objective ``f(u)`` on ``u in [0, 1]^n_var`` (vectorised: ``u`` may be ``(k, n_var)``)."""

    kind = ""
    n_var = 0
    polyline: np.ndarray
    target_size = 0.0

    def row_points(self, u):
        """``(points (..., n, 2), size (...), invalid rows (...))`` of the rows at ``u``."""
        raise NotImplementedError

    def objective(self, u, smoothing: float = 0.0) -> np.ndarray | float:
        """Eq. 1 or Eq. 4: ``|size - target size| + sum_i d_i`` (mm).

        ``smoothing = s > 0`` replaces each ``|a|`` (the size error and every
        distance) by ``sqrt(a^2 + s^2) - s``, a smooth function within ``s`` of
        it, for the continuation of the gradient optimiser; 0 is the objective.
        """
        u = np.asarray(u, dtype=float)
        pts, total, n_bad = self.row_points(np.clip(u, 0.0, 1.0))
        with np.errstate(invalid="ignore"):
            d2 = polyline_distance(np.nan_to_num(pts), self.polyline, squared=True)
        return shape_objective(total - self.target_size, d2, n_bad, smoothing)

    def terms(self, u) -> dict[str, float]:
        """The two parts of the objective and the largest row distance, mm."""
        pts, total, n_bad = self.row_points(np.clip(np.asarray(u, dtype=float), 0.0, 1.0))
        dist = polyline_distance(pts, self.polyline)
        return {"size_error_mm": float(abs(total - self.target_size)), "distance_sum_mm": float(dist.sum()),
                "distance_max_mm": float(dist.max()), "distance_mean_mm": float(dist.mean()),
                "invalid_rows": int(n_bad)}


class AxisymmetricProblem(Problem):
    """Eq. 1: rows ``(H^i, delta1^i)`` whose inflated radii and heights follow the profile."""

    kind = "axisymmetric"

    def __init__(self, target: Target, cells: CellTable, n_rows: int, n_phi: int, L: float):
        if target.kind != "axisymmetric":
            raise DesignError(f"an axisymmetric design needs an axisymmetric (r, z) target, not {target.kind}")
        self.target, self.cells, self.n_rows, self.n_phi, self.L = target, cells, int(n_rows), int(n_phi), float(L)
        self.R = n_phi * L / (2.0 * np.pi)
        (h0, h1), (d0, d1) = cells.bounds
        n = self.n_rows
        self.lo = np.r_[np.full(n, h0), np.full(n, d0)]
        self.hi = np.r_[np.full(n, h1), np.full(n, d1)]
        self.n_var = 2 * n
        self.polyline = simplified(target.points)
        self.target_size = target.height
        self.correction: RowCorrection | None = None

    def decode(self, u):
        """``(H/L, delta1/L)`` per row of the normalised ``u``."""
        v = self.lo + np.asarray(u, dtype=float) * (self.hi - self.lo)
        return v[..., : self.n_rows], v[..., self.n_rows:]

    def encode(self, H_over_L, delta1_over_L) -> np.ndarray:
        v = np.concatenate([np.asarray(H_over_L, float), np.asarray(delta1_over_L, float)], axis=-1)
        return (v - self.lo) / (self.hi - self.lo)

    def table_rows(self, u) -> dict[str, np.ndarray]:
        """Each row's ``(H/L, delta1/L)`` and its strains from the table, before any correction."""
        Hl, d = self.decode(u)
        eps_z, eps_phi = self.cells.strains(Hl, d)
        return {"H_over_L": Hl, "delta1_over_L": d, "H_mm": Hl * self.L, "eps_z": eps_z, "eps_phi": eps_phi}

    def predict(self, u) -> dict[str, np.ndarray]:
        """Eqs. 2-3 on the rows' strains: the table's (:meth:`table_rows`) plus the per-row ``correction``
        (``eps^i + c^i``, the column FE's coupling of the FE-true loop; none by default)."""
        p = self.table_rows(u)
        if self.correction is not None:
            p["eps_z_table"], p["eps_phi_table"] = p["eps_z"], p["eps_phi"]
            p["eps_z"] = p["eps_z"] + self.correction.eps_z
            p["eps_phi"] = p["eps_phi"] + self.correction.eps_phi
        r, z, z_top = axisymmetric_rows(p["H_mm"], p["eps_z"], p["eps_phi"], self.R)
        p.update({"h_mm": p["H_mm"] * (1 + p["eps_z"]), "r_mm": r, "z_mm": z, "z_top_mm": z_top})
        return p

    def with_correction(self, correction: "RowCorrection | None") -> "AxisymmetricProblem":
        """The same problem with the rows' strains corrected by ``correction`` (a shallow copy)."""
        if correction is not None and correction.eps_z.shape != (self.n_rows,):
            raise DesignError(f"a correction of {correction.eps_z.shape} rows for a design of {self.n_rows} rows")
        out = copy.copy(self)
        out.correction = correction
        return out

    def row_points(self, u):
        p = self.predict(u)
        bad = np.isnan(p["eps_z"]) | np.isnan(p["eps_phi"])
        return np.stack([p["r_mm"], p["z_mm"]], axis=-1), p["z_top_mm"], bad.sum(axis=-1)

    def profile(self, u) -> np.ndarray:
        """The predicted profile polyline ``(r^0, 0), (r^i, z^i)..., (r^{n-1}, z_top)``."""
        p = self.predict(u)
        return np.column_stack([np.r_[p["r_mm"][0], p["r_mm"], p["r_mm"][-1]], np.r_[0.0, p["z_mm"], p["z_top_mm"]]])

    def shape_mismatch(self, u) -> float:
        """How far the predicted profile is from the target's, mm: the mean of (the mean distance of the
        target's points to the predicted profile) and (of the predicted profile's points to the target).

        Unlike the objective, which only asks each row's point to lie on the target, this sees a
        profile too coarse to follow the target (few rows) and one that overshoots its height.
        """
        pred = self.profile(u)
        return 0.5 * float(polyline_distance(self.target.points, pred).mean()
                           + polyline_distance(pred, self.target.points).mean())

    def initial_guess(self) -> np.ndarray:
        """Equal rows, mid-range ``delta1``, ``H`` chosen so that their height matches ``H_A``."""
        s = np.linspace(0.0, 1.0, 201)
        u = np.concatenate([np.repeat(s[:, None], self.n_rows, 1), np.full((s.size, self.n_rows), 0.5)], axis=1)
        p = self.predict(u)
        miss = np.abs(p["z_top_mm"] - self.target_size)
        miss[~np.isfinite(miss)] = np.inf
        return u[int(np.argmin(miss))]


class PathProblem(Problem):
    """Eq. 4 with straight rows: each row a bending ring (``H/L = ring.H_over_L``, one stiff cell, signed
    turning ``beta^i``) or a uniform row (no stiff cell, every cell at one ``delta1^i``, no turning).

    One variable per row, ``s = 2u - 1 in [-1, 1]`` (:meth:`rows_at`): with a cell table, ``|s| <= c``
    (``c = STRAIGHT_SPAN``) is a uniform row whose ``delta1/L`` runs from the table's softest (``s = 0``,
    the longest straight row) to the ring's stiff value (``|s| = c``, where it is the ring at ``beta = 0``);
    ``|s| > c`` the ring turning by ``beta = sign(s) dtheta_max (|s| - c)/(1 - c)``.  Without a cell table
    ``c = 0``: the paper's rings only, ``beta = s dtheta_max``.
    """

    kind = "path"

    def __init__(self, target: Target, ring: RingTable, n_rows: int, n_phi: int, L: float,
                 cells: CellTable | None = None):
        if target.kind != "path":
            raise DesignError(f"a path design needs a planar (x, z) path target, not {target.kind}")
        self.target, self.ring, self.n_rows, self.n_phi, self.L = target, ring, int(n_rows), int(n_phi), float(L)
        self.cells = cells
        self.R = n_phi * L / (2.0 * np.pi)
        self.H = ring.H_over_L * L
        self.beta_max = ring.dtheta_max
        self.n_var = self.n_rows
        self.lo = np.full(self.n_rows, -self.beta_max)
        self.hi = np.full(self.n_rows, self.beta_max)
        self.polyline = simplified(target.points)
        self.target_size = target.length
        self.straight_span = STRAIGHT_SPAN if cells is not None else 0.0
        self.uniform = UniformRow.of(cells, ring) if cells is not None else None

    def rows_at(self, u) -> dict[str, np.ndarray]:
        """Each row's kind and cells at ``u``: ``straight`` (a uniform row), ``beta_rad``, ``delta1_over_L``
        (the soft cells' of a ring, every cell's of a uniform row) and ``eps_z``."""
        s = 2.0 * np.asarray(u, dtype=float) - 1.0
        a, c = np.abs(s), self.straight_span
        beta = np.sign(s) * self.beta_max * np.clip((a - c) / (1.0 - c), 0.0, 1.0)
        d, eps_z = self.ring.row(np.abs(beta))
        straight = a <= c if c > 0 else np.zeros(s.shape, dtype=bool)
        if c > 0:
            d_u = self.uniform.delta1_over_L(np.clip(a / c, 0.0, 1.0))
            d = np.where(straight, d_u, d)
            eps_z = np.where(straight, self.uniform.eps_z(d_u), eps_z)
        return {"straight": straight, "beta_rad": np.where(straight, 0.0, beta), "delta1_over_L": d, "eps_z": eps_z}

    def decode(self, u) -> np.ndarray:
        """``beta`` per row of the normalised ``u`` (0 for a uniform row)."""
        return self.rows_at(u)["beta_rad"]

    def encode(self, beta) -> np.ndarray:
        """``u`` of rings turning by ``beta`` (``beta = 0``: the ring at its stiff value, straight)."""
        c = self.straight_span
        b = np.asarray(beta, dtype=float)
        return (np.sign(b) * (c + (1.0 - c) * np.abs(b) / self.beta_max) + 1.0) / 2.0

    def encode_straight(self, delta1_over_L) -> np.ndarray:
        """``u`` of uniform (straight) rows with every cell at ``delta1_over_L`` (needs the cell table)."""
        if self.uniform is None:
            raise DesignError("a straight (uniform) row needs the cell table (cell_strains.csv)")
        return (self.straight_span * self.uniform.position(delta1_over_L) + 1.0) / 2.0

    def predict(self, u) -> dict[str, np.ndarray]:
        rows = self.rows_at(u)
        beta, d, eps_z, straight = rows["beta_rad"], rows["delta1_over_L"], rows["eps_z"], rows["straight"]
        h = self.H * (1.0 + eps_z)
        x, z, theta = path_rows(h, beta)
        stiff = np.where(straight, -1, np.where(beta < 0, self.n_phi // 2, 0))
        out = {"beta_rad": beta, "straight": straight, "delta1_over_L": d,
               "phi_rad": np.where(straight, np.nan, np.where(beta < 0, np.pi, 0.0)), "stiff_column": stiff,
               "eps_z": eps_z, "h_mm": h, "theta_rad": theta, "x_mm": x, "z_mm": z, "length_mm": h.sum(axis=-1)}
        if self.cells is not None:
            _, eps_phi = self.cells.strains(np.full_like(d, self.ring.H_over_L), d)
            out["eps_phi"] = eps_phi
            out["radius_mm"] = self.R * (1.0 + eps_phi)
        return out

    def row_points(self, u):
        rows = self.rows_at(u)
        x, z, _ = path_rows(self.H * (1.0 + rows["eps_z"]), rows["beta_rad"])
        return np.stack([x, z], axis=-1), (self.H * (1.0 + rows["eps_z"])).sum(axis=-1), \
            np.isnan(rows["eps_z"]).sum(axis=-1)

    def length_range(self) -> tuple[float, float]:
        """The lengths ``n_z`` rows can add up to: all straight-stiff to all straight-softest (or, without a
        cell table, the ring's shortest to its longest row), mm."""
        return tuple(self.n_rows * h for h in path_row_heights(self.ring, self.cells, self.L))

    def initial_guess(self) -> np.ndarray:
        """Rows laid along the target (:meth:`~kirigami.design.path_rows.TargetMarch.fit`: each a ring turning
        by what the target turns over it, or a uniform row where it is straight, their ``delta1`` fitting the
        length); without a cell table the paper's start, a straight balloon of the straightest rings."""
        if self.uniform is None:
            return np.full(self.n_rows, self.encode(self.ring.dtheta_min))
        beta, straight, d = TargetMarch(self.target.points, self.H, self.ring, self.uniform).fit(self.n_rows)
        return np.where(straight, self.encode_straight(d), self.encode(beta))
