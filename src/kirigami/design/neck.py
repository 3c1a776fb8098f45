r"""The squash's neck: whole cells removed near its tip, and the squash's predicted shape (bulb + neck).

A ring row of ``n_phi`` cells with ``2m`` whole cells removed, ``m`` on each side at ``+-90 deg`` from its
stiff cell (symmetric about the bending plane, so the row's turning is unchanged to first order: the ring
bends by the difference between its stiff side and the opposite side, to which cells at ``+-90 deg`` do not
contribute), has the hoop strain of Eq. 8 applied to the ring,

.. math::

    \varepsilon = \frac{(n_\varphi - 2m)\,\varepsilon_\varphi + 2m\,\varepsilon_\varphi^e}{n_\varphi}:

its circumference is the kirigami's plus the bare patches', and the row is taken as a circle of that
circumference.  Approximations, stated: the bare patch is one row (``H``) tall and ``m L`` wide, not the long
strip of Eq. 7, so the elastomer bridging the rows above and below restrains it and the estimate is an upper
bound of the bulge; the patch bulges on two sides, the row is not circular; the row's ``eps_z`` and turning
are the ring table's.  ``m`` per row is the one whose radius is nearest the target's there
(``m <= removal.max_removed_per_side``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from kirigami.models.strip_removal import StripHoop
from kirigami.geometry.strips import RemovalError
from kirigami.inputs.targets import SquashTarget


def removed_columns(stiff_column: int, n_phi: int, m: int) -> list[int]:
    """The ``2m`` cells removed from a ring row: ``m`` centred at each of ``+-n_phi/4`` from the stiff cell."""
    if m == 0:
        return []
    q = n_phi // 4
    if n_phi % 4 or m > q - 1:
        raise RemovalError(f"{m} removed cells per side: needs n_phi divisible by 4 and m <= n_phi/4 - 1 = {q - 1} "
                           "(the stiff cell and its neighbours stay)")
    off = [q + j - (m - 1) // 2 for j in range(m)]
    return sorted({(stiff_column + s * o) % n_phi for o in off for s in (1, -1)})


def ring_hoop(eps_phi: ArrayLike, eps_phi_e: ArrayLike, n_phi: int, m: ArrayLike) -> np.ndarray:
    """Eq. 8 for a ring row with ``2m`` of its ``n_phi`` cells removed: ``((n - 2m) eps_phi + 2m eps_phi_e)/n``."""
    m = np.asarray(m)
    return ((n_phi - 2 * m) * np.asarray(eps_phi) + 2 * m * np.asarray(eps_phi_e)) / n_phi


def target_radius_at(points_xz: np.ndarray, centre_line: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Target tube radius at the centre-line vertex nearest each point (the target is sampled finely)."""
    d = np.hypot(points_xz[:, None, 0] - centre_line[None, :, 0], points_xz[:, None, 1] - centre_line[None, :, 1])
    return radius[np.argmin(d, axis=1)]


def neck_bulge(pred: dict, R: float, n_phi: int, hoop: StripHoop, target_r: np.ndarray, max_per_side: int):
    """Cells removed per side ``m^i`` and the rows' radii: the ``m`` whose radius is nearest the target's."""
    eps_e = hoop(pred["eps_z"])
    ms = np.arange(max_per_side + 1)
    radii = R * (1 + ring_hoop(pred["eps_phi"][:, None], eps_e[:, None], n_phi, ms[None, :]))
    m = np.argmin(np.abs(radii - target_r[:, None]), axis=1)
    return m, radii[np.arange(len(m)), m], eps_e


@dataclass
class SquashShape:
    """A predicted squash: bulb rows, neck rows attached at the bulb's predicted top, neck radii."""

    bulb: dict
    neck: dict
    neck_radius: np.ndarray
    removed_per_side: np.ndarray = field(default_factory=lambda: np.zeros(0, int))

    @property
    def z_top(self) -> float:
        return float(self.bulb["z_top_mm"])

    def neck_centre_line(self) -> np.ndarray:
        """``(0, z_top)`` then the rows' top centres in the balloon's frame."""
        return np.column_stack([np.r_[0.0, self.neck["x_mm"]], self.z_top + np.r_[0.0, self.neck["z_mm"]]])

    def bulb_profile(self) -> np.ndarray:
        """The bulb's profile polyline ``(r^0, 0), (r^i, z^i)..., (r^{n-1}, z_top)``."""
        b = self.bulb
        return np.column_stack([np.r_[b["r_mm"][0], b["r_mm"], b["r_mm"][-1]], np.r_[0.0, b["z_mm"], b["z_top_mm"]]])

    def neck_target_radius(self, target: SquashTarget) -> np.ndarray:
        """The target's radius where each neck row is, in the target's own frame at the same arc position."""
        pts = self.neck_centre_line()[1:]
        return target_radius_at(pts - [0.0, self.z_top - target.joint_z], target.neck_in_frame, target.neck_radius)

    def record(self) -> dict:
        """What a figure draws of the shape, as JSON lists (:meth:`from_record` reads it back)."""
        b, n = self.bulb, self.neck
        strip = np.asarray(b.get("strip", np.zeros(len(b["r_mm"]), bool)), bool)
        return {"bulb": {"r_mm": np.asarray(b["r_mm"]).tolist(), "z_mm": np.asarray(b["z_mm"]).tolist(),
                         "z_top_mm": float(b["z_top_mm"]), "strip": strip.tolist()},
                "neck": {"x_mm": np.asarray(n["x_mm"]).tolist(), "z_mm": np.asarray(n["z_mm"]).tolist()},
                "neck_radius_mm": np.asarray(self.neck_radius, float).tolist(),
                "removed_per_side": np.asarray(self.removed_per_side, int).tolist()}

    @classmethod
    def from_record(cls, rec: dict) -> "SquashShape":
        b, n = rec["bulb"], rec["neck"]
        bulb = {"r_mm": np.array(b["r_mm"], float), "z_mm": np.array(b["z_mm"], float), "z_top_mm": b["z_top_mm"],
                "strip": np.array(b["strip"], bool)}
        neck = {"x_mm": np.array(n["x_mm"], float), "z_mm": np.array(n["z_mm"], float)}
        return cls(bulb, neck, np.array(rec["neck_radius_mm"], float), np.array(rec["removed_per_side"], int))


def squash_shape(bulb_pred: dict, neck_pred: dict, R: float, n_phi: int, hoop: StripHoop, target: SquashTarget,
                 max_per_side: int = 0) -> SquashShape:
    """Assemble bulb and neck (at the bulb's predicted top); with ``max_per_side > 0`` remove cells at the tip."""
    s = SquashShape(bulb_pred, neck_pred, np.asarray(neck_pred.get("radius_mm", np.full(len(neck_pred["x_mm"]), R))),
                    np.zeros(len(neck_pred["x_mm"]), dtype=int))
    if max_per_side > 0:
        m, radii, _ = neck_bulge(neck_pred, R, n_phi, hoop, s.neck_target_radius(target), max_per_side)
        s.removed_per_side, s.neck_radius = m, radii
    return s
