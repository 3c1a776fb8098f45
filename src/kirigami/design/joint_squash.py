r"""Bulb (Eq. 1) and neck (Eq. 4) of the squash in one objective.

Coupled: the neck starts at the bulb's *predicted* top ``z_top`` and one size term ties the total,

.. math::

    f = \Big|z_\mathrm{top} + \sum_i h^i - (H_A + L_P)\Big| + \sum_{i \in A} d[(r^i, z^i), A]
        + \sum_{i \in P} d[(x^i, z_\mathrm{top} + z^i), P],

``P`` in the balloon's frame (from ``(0, H_A)``).  Decoupled (``coupled=False``): ``f_A + f_P`` of the
two separate problems, the neck in its own frame (the paper's two steps).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from kirigami.design.forward import polyline_distance
from kirigami.design.problems import AxisymmetricProblem, PathProblem, Problem, shape_objective


class JointSquashProblem(Problem):
    """``u = (u_bulb, u_neck)``: the objective above on the bulb's and the neck's variables together."""

    kind = "squash"

    def __init__(self, bulb: AxisymmetricProblem, neck: PathProblem, coupled: bool = True):
        self.bulb, self.neck, self.coupled = bulb, neck, bool(coupled)
        self.n_var = bulb.n_var + neck.n_var
        self.n_rows = bulb.n_rows + neck.n_rows
        self.polyline = neck.polyline + [0.0, bulb.target_size]
        self.target_size = bulb.target_size + neck.target_size

    def split(self, u: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """``(u_bulb, u_neck)`` of ``u`` (on the last axis)."""
        u = np.asarray(u, dtype=float)
        return u[..., : self.bulb.n_var], u[..., self.bulb.n_var:]

    def objective(self, u: ArrayLike, smoothing: float = 0.0) -> np.ndarray | float:
        ua, up = self.split(np.clip(np.asarray(u, dtype=float), 0.0, 1.0))
        if not self.coupled:
            return self.bulb.objective(ua, smoothing) + self.neck.objective(up, smoothing)
        pa, za, bad_a = self.bulb.row_points(ua)
        pp, lp, bad_p = self.neck.row_points(up)
        pp = pp + np.stack([np.zeros_like(za), za], axis=-1)[..., None, :]
        with np.errstate(invalid="ignore"):
            d2 = np.concatenate([polyline_distance(np.nan_to_num(pa), self.bulb.polyline, squared=True),
                                 polyline_distance(np.nan_to_num(pp), self.polyline, squared=True)], axis=-1)
        return shape_objective(za + lp - self.target_size, d2, bad_a + bad_p, smoothing)

    def terms(self, u: ArrayLike) -> dict:
        ua, up = self.split(u)
        ta, tp = self.bulb.terms(ua), self.neck.terms(up)
        return {"objective_mm": float(self.objective(u)), "bulb": ta, "neck": tp,
                "invalid_rows": ta["invalid_rows"] + tp["invalid_rows"]}

    def initial_guess(self) -> np.ndarray:
        return np.concatenate([self.bulb.initial_guess(), self.neck.initial_guess()])
