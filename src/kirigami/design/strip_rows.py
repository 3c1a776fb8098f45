r"""Strips cut out of bulb rows (Eq. 8): the bare elastomer's hoop strain, Eq. 1 with strips, the strip rows.

Where the plastic is cut away the bare elastomer inflates like the Gent
cylinder of the strip model (:mod:`kirigami.models.strip`, Eq. 7) with the axial
stretch the kirigami around it sets.

A row with strips has one vertical strip of width
``2 w_e`` (full row height) cut out of every second cell, centred at
``x = L/4`` of the cell, midway between the cell's two columns of ``delta1``
hinges; per cell on average ``w_e`` is removed, so the row's hoop strain is

.. math::

    \varepsilon_\mathrm{tot} = \frac{(L - w_e)\,\varepsilon_\varphi + w_e\,\varepsilon_\varphi^e(\varepsilon_z)}{L},
    \qquad 2 w_e = \tfrac L2 - 2\delta_1 \;(\text{rule } \texttt{paper})
    \quad\text{or}\quad \tfrac L2 - 2\delta_1 - b \;(\texttt{tip\_to\_tip}),

``eps_phi``, ``eps_z`` the cell table's for the row's ``(H/L, delta1/L)``,
``eps_phi_e`` Eq. 7 at ``P = Pbar/R``, ``r = R``, ``lam_z = 1 + eps_z``
(tabulated in ``eps_z``, :func:`kirigami.models.strip_removal.strip_hoop`).  With a strip table
(``removal.strip_model: supercell``, :class:`kirigami.inputs.tables.StripTable`)
a strip row's ``(eps_z, eps_phi)`` are instead the S15b supercell FE's at its
``(H/L, delta1/L)``, bilinear in the grid, and its height ``H (1 + eps_z)``
follows the supercell's ``eps_z``.  ``paper`` is the paper's rule:
the strip reaches from one hinge column to the next as if the slits had no
width, so with slits of width ``b`` its edges trim ``b/2`` off the four
``delta1`` ligaments beside it; ``tip_to_tip`` stops at the slit tips.  A strip
wider than ``L/2 - 2 delta1`` would cut through those hinges, one as wide as the
cell would cut the row apart: both are refused (:func:`kirigami.geometry.strips.check_strip`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from kirigami.design.designs import Design
from kirigami.design.optimisers import OptimiserSettings, optimise
from kirigami.design.problems import AxisymmetricProblem, DesignError, Problem
from kirigami.design.smoothness import regularise
from kirigami.inputs.sections import Geometry
from kirigami.geometry.strips import TOL, RemovalError, strip_cells, strip_rect, strip_width
from kirigami.inputs.tables import CellTable, StripTable
from kirigami.inputs.targets import Target
from kirigami.models.strip_removal import StripHoop

log = logging.getLogger("kirigami")


@dataclass(frozen=True)
class RemovalSettings:
    """The ``removal`` section's rules: the strip width rule, the kirigami's trusted reach, the cells removed
    per side of a neck row, the constant ``w_e`` of Fig. S16 and the optimiser settings it overrides."""

    strip_rule: str
    reach_fraction: float
    max_removed_per_side: int
    constant_w_e_mm: float
    optimisers: dict = field(default_factory=dict)

    @classmethod
    def from_config(cls, removal: dict) -> RemovalSettings:
        return cls(removal["strip_rule"], removal["reach_fraction"], removal["max_removed_per_side"],
                   removal["constant_w_e_mm"], dict(removal.get("optimisers", {})))


class StripAxisymmetricProblem(AxisymmetricProblem):
    """Eq. 1 where the rows flagged ``strips`` have strips removed: ``r^i = R (1 + eps_tot^i)`` (Eq. 8).

    ``w_e`` is the per-row rule (:func:`strip_width`) or, with ``w_e_const``, one width for every strip row
    (the paper's Fig. S16); a row whose ``delta1`` leaves no room for that strip is invalid (penalised).
    With ``strip_table`` (per-row rule only), the strip rows' ``(eps_z, eps_phi)`` are the supercell FE's
    (:class:`StripTable`) instead of the cell table's + Eq. 8, and their bounds are the table's grid.
    """

    def __init__(self, target: Target, cells: CellTable, n_rows: int, n_phi: int, L: float, strips: ArrayLike, hoop: StripHoop,
                 b: float, rule: str = "paper", w_e_const: float | None = None, *, strip_table: StripTable | None = None):
        super().__init__(target, cells, n_rows, n_phi, L)
        self.strip_table = strip_table
        self.strips = np.asarray(strips, dtype=bool)
        if self.strips.shape != (self.n_rows,):
            raise DesignError(f"strips must flag each of the {n_rows} rows, got shape {self.strips.shape}")
        if self.strips.any():
            strip_cells(n_phi)
        self.hoop, self.b, self.rule, self.w_e_const = hoop, float(b), rule, w_e_const
        strip_width(np.array(cells.bounds[1]) * L, L, b, rule)  # the rule is feasible over the table's delta1
        if w_e_const is not None and self.strips.any():
            # a strip of 2 w_e fits between the hinge columns only if delta1 <= (L/2 - 2 w_e)/2: bound those rows
            d_max = (L / 2 - 2 * float(w_e_const)) / 2 / L
            if d_max < cells.bounds[1][0]:
                raise RemovalError(f"constant w_e = {w_e_const:g} mm: a strip of 2 w_e fits no cell of the table "
                                   f"(needs delta1/L <= {d_max:.4f} < {cells.bounds[1][0]:g})")
            k = self.n_rows + np.flatnonzero(self.strips)
            self.hi = self.hi.copy()
            self.hi[k] = np.minimum(self.hi[k], d_max)
        if strip_table is not None:
            self._bound_to_strip_table(strip_table, rule, b)

    def _bound_to_strip_table(self, table: StripTable, rule: str, b: float) -> None:
        """Strip rows within the strip table's grid; the table's widths must be this rule's ``2 w_e``."""
        if self.w_e_const is not None:
            raise RemovalError("removal.strip_model = supercell: the strip table holds the per-row rule's strips, "
                               "not a constant w_e (the constant-w_e design keeps Eq. 8)")
        c = table.cells
        two_w_e = strip_width(c.delta1_over_L * self.L, self.L, b, rule)
        if not np.allclose(table.strip_width_mm, two_w_e[None, :], rtol=0, atol=1e-6):
            raise RemovalError(f"strip table {table.source}: its strip widths are not removal.strip_rule = {rule}'s "
                               "2 w_e (rebuild it with the same rule)")
        (h0, h1), (d0, d1) = table.bounds
        i = np.flatnonzero(self.strips)
        self.lo, self.hi = self.lo.copy(), self.hi.copy()
        for k, (a, z) in ((i, (h0, h1)), (self.n_rows + i, (d0, d1))):
            self.lo[k], self.hi[k] = np.maximum(self.lo[k], a), np.minimum(self.hi[k], z)
        if np.any(self.lo >= self.hi):
            raise RemovalError(f"strip table {table.source}: its grid H/L {h0:g}-{h1:g}, delta1/L {d0:g}-{d1:g} "
                               "does not overlap the cell table's (removal.strip_table)")

    def table_rows(self, u: ArrayLike) -> dict[str, np.ndarray]:
        """The table's rows with Eq. 8 in the strip rows: ``eps_tot = ((L - w_e) eps_phi + w_e eps_phi_e) / L``."""
        p = super().table_rows(u)
        L = self.L
        d1 = p["delta1_over_L"] * L
        if self.w_e_const is None:
            w_e = (L / 2 - 2 * d1 - (self.b if self.rule == "tip_to_tip" else 0.0)) / 2
            fits = np.ones_like(w_e, dtype=bool)
        else:
            w_e = np.full_like(d1, float(self.w_e_const))
            fits = 2 * w_e <= L / 2 - 2 * d1 + TOL
        w_e = np.where(self.strips, w_e, 0.0)
        eps_e = self.hoop(p["eps_z"])
        eps_k = p["eps_phi"]
        eps_tot = np.where(self.strips, ((L - w_e) * eps_k + w_e * eps_e) / L, eps_k)
        eps_tot = np.where(self.strips & ~fits, np.nan, eps_tot)
        if self.strip_table is not None:
            ez_s, ep_s = self.strip_table.strains(p["H_over_L"], p["delta1_over_L"])
            p["eps_z_kirigami"], p["eps_z"] = p["eps_z"], np.where(self.strips, ez_s, p["eps_z"])
            eps_tot = np.where(self.strips, ep_s, eps_tot)
        p.update({"eps_phi_kirigami": eps_k, "eps_phi": eps_tot, "w_e_mm": w_e,
                  "strip": np.broadcast_to(self.strips, eps_k.shape), "eps_phi_e": np.where(self.strips, eps_e, np.nan)})
        return p


def reach_eps(cells: CellTable, fraction: float) -> float:
    """The hoop strain the kirigami alone is trusted to reach: ``fraction`` x the table's largest ``eps_phi``."""
    return float(fraction * np.nanmax(np.where(cells.converged, cells.eps_phi, np.nan)))


def rows_needing_strips(target: Target, z_rows: ArrayLike, R: float, eps_reach: float) -> np.ndarray:
    """Rows whose target radius at their height exceeds ``R (1 + eps_reach)``: those get strips."""
    r_t = np.interp(np.asarray(z_rows, float), target.points[:, 1], target.points[:, 0])
    return r_t > R * (1 + eps_reach)


def checked_design(name: str, problem: Problem, settings: OptimiserSettings) -> Design:
    """The optimised design of ``problem``, its best run smoothed (:func:`kirigami.design.smoothness.regularise`);
    refused if even the best optimiser leaves an invalid row."""
    d = Design(name, problem, optimise(problem, settings))
    best = d.runs[d.best]
    d.kept_u, d.smoothness = regularise(problem, best.u, settings, best.objective)
    bad = problem.terms(d.u)["invalid_rows"]
    if bad:
        raise DesignError(f"design {name}: even the best optimiser ({d.best}) leaves {bad} invalid row(s)")
    return d


def strip_design(name: str, target: Target, cells: CellTable, n_rows: int, n_phi: int, geometry: Geometry,
                 removal: RemovalSettings, hoop: StripHoop, settings: OptimiserSettings, first: Design | None = None,
                 w_e_const: float | None = None, max_rounds: int = 4,
                 strip_table: StripTable | None = None) -> tuple[Design, Design, list]:
    """Eq. 1 without removal (``first``), then with strips where the radius requires it (their strains Eq. 8's,
    or with ``strip_table`` the supercell FE's).

    The strip rows are those whose target radius at their height exceeds the kirigami's reach
    (:func:`rows_needing_strips`); heights move with the design, so flag, design, re-flag until the flags
    repeat (at most ``max_rounds``).  Returns ``(first, improved, flag history)``.
    """
    L, b, rule = geometry.L_mm, geometry.slit_width_mm, removal.strip_rule
    if first is None:
        first = checked_design(name + "-first", AxisymmetricProblem(target, cells, n_rows, n_phi, L), settings)
    eps_r = reach_eps(cells, removal.reach_fraction)
    R = first.problem.R
    flags = rows_needing_strips(target, first.prediction["z_mm"], R, eps_r)
    history = [flags.tolist()]
    improved = None
    for k in range(max_rounds):
        prob = StripAxisymmetricProblem(target, cells, n_rows, n_phi, L, flags, hoop, b, rule, w_e_const,
                                        strip_table=strip_table)
        improved = checked_design(name, prob, settings)
        new = rows_needing_strips(target, improved.prediction["z_mm"], R, eps_r)
        log.info("design %s, round %d: strips in rows %s -> re-flagged %s", name, k + 1,
                 np.flatnonzero(flags).tolist(), np.flatnonzero(new).tolist())
        if np.array_equal(new, flags):
            break
        flags = new
        history.append(flags.tolist())
    return first, improved, history


# --------------------------------------------------------------------------- the strips' sheet and rows


def strip_rects(H_mm: ArrayLike, delta1_mm: ArrayLike, w_e: ArrayLike, strips: ArrayLike, n_phi: int, L: float,
                b: float, y0: float = 0.0) -> list[tuple[float, float, float, float]]:
    """The removed rectangles of the strip rows: ``2 w_e`` wide in every second cell, the row tall."""
    rects = []
    Y = y0 + np.r_[0.0, np.cumsum(H_mm)]
    for i in np.flatnonzero(strips):
        for c in strip_cells(n_phi):
            rects.append(strip_rect(c, float(Y[i]), float(H_mm[i]), L, 2 * float(w_e[i]), float(delta1_mm[i]), b))
    return rects


def bulb_frame(pred: dict, name: str = "bulb", n_phi: int | None = None) -> pd.DataFrame:
    """The rows of an Eq. 1 design (strips marked); with ``n_phi``, the ``strip_cells`` of each strip row."""
    n = len(pred["H_mm"])
    strip = np.asarray(pred.get("strip", np.zeros(n, bool)), bool)
    w_e = np.asarray(pred.get("w_e_mm", np.zeros(n)))
    frame = pd.DataFrame({
        "index": np.arange(n), "part": name, "H_mm": pred["H_mm"], "H_over_L": pred["H_over_L"],
        "delta1_over_L": pred["delta1_over_L"], "eps_z": pred["eps_z"],
        "eps_phi_kirigami": pred.get("eps_phi_kirigami", pred["eps_phi"]), "strip_removed": strip,
        "w_e_mm": w_e, "strip_width_mm": 2 * w_e, "eps_phi_e": pred.get("eps_phi_e", np.full(n, np.nan)),
        "eps_phi": pred["eps_phi"], "h_mm": pred["h_mm"], "r_mm": pred["r_mm"], "z_mm": pred["z_mm"]})
    if n_phi is not None:
        frame["strip_cells"] = [" ".join(map(str, strip_cells(n_phi))) if s else "" for s in frame["strip_removed"]]
    return frame


# --------------------------------------------------------------------------- records of the summaries and figures


def runs_record(d: Design) -> dict:
    """The optimisers' runs of a design: the kept one, every objective, evaluations and wall times."""
    return {"best": d.best, "objective_mm": d.runs[d.best].objective, "kept_objective_mm": d.objective,
            "smoothness": d.smoothness,
            "objectives": {k: r.objective for k, r in d.runs.items()},
            "evaluations": {k: r.evaluations for k, r in d.runs.items()},
            "wall_time_s": {k: r.wall_time_s for k, r in d.runs.items()}}


def eps_phi_e_range(pred: dict) -> list[float] | None:
    """``[min, max]`` of the bare elastomer's hoop strain over the strip rows; None without strips."""
    if not pred["strip"].any():
        return None
    return [float(np.nanmin(pred["eps_phi_e"])), float(np.nanmax(pred["eps_phi_e"]))]


def profile_record(d: Design) -> dict:
    """What a profile figure draws of an Eq. 1 design: rows, strips and the shape mismatch, as JSON lists."""
    p = d.prediction
    n = len(p["r_mm"])
    return {"r_mm": p["r_mm"].tolist(), "z_mm": p["z_mm"].tolist(), "z_top_mm": float(p["z_top_mm"]),
            "H_over_L": p["H_over_L"].tolist(), "delta1_over_L": p["delta1_over_L"].tolist(),
            "strip": np.asarray(p.get("strip", np.zeros(n, bool)), bool).tolist(),
            "w_e_mm": np.asarray(p.get("w_e_mm", np.zeros(n)), float).tolist(),
            "shape_mismatch_mm": d.problem.shape_mismatch(d.u)}
