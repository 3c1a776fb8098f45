"""Eq. 8 of the paper: a cell with a strip of width ``w_e`` of its plastic removed (DESIGN.md section 5)::

    eps_tot = ((L - w_e) eps_phi + w_e eps_phi_e) / L
    w_e     = L (eps_tot - eps_phi) / (eps_phi_e - eps_phi)
    w_e_row = (L/2 - 2 delta1) / 2          (per row: 2 w_e = L/2 - 2 delta1)

``eps_phi`` is the cell's hoop strain, ``eps_phi_e`` the bare elastomer strip's (Eq. 7,
:mod:`kirigami.models.strip`), tabulated over the row's axial strain by :func:`strip_hoop`.  Units: mm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from kirigami.models.strip import StripError, check_positive, hoop_stretch


def _check_L(L) -> None:
    check_positive("L", L)


def _check_w(w_e, L) -> None:
    w = np.asarray(w_e, dtype=float)
    if np.any(~((w >= 0) & (w <= L))):
        raise StripError(f"w_e = {w_e} mm must lie in [0, L] = [0, {L}] mm")


def eps_total(eps_phi, eps_phi_e, w_e, L):
    """Eq. 8: ``eps_tot = ((L - w_e) eps_phi + w_e eps_phi_e) / L`` (vectorised)."""
    _check_L(L)
    _check_w(w_e, L)
    return ((L - np.asarray(w_e, float)) * eps_phi + np.asarray(w_e, float) * eps_phi_e) / L


def removed_width(eps_tot, eps_phi, eps_phi_e, L):
    """Inverse of Eq. 8: ``w_e = L (eps_tot - eps_phi) / (eps_phi_e - eps_phi)``, in ``[0, L]``."""
    _check_L(L)
    if np.any(~(np.asarray(eps_phi_e) > np.asarray(eps_phi))):
        raise StripError(
            f"eps_phi_e = {eps_phi_e} must exceed eps_phi = {eps_phi}: removing a strip must soften the cell "
            f"(allowed: eps_phi_e in ({eps_phi}, inf))"
        )
    w = L * (np.asarray(eps_tot, float) - eps_phi) / (np.asarray(eps_phi_e, float) - eps_phi)
    if np.any(~((w >= 0) & (w <= L))):
        raise StripError(
            f"eps_tot = {eps_tot} needs w_e = {w} mm, outside [0, L] = [0, {L}] mm "
            f"(allowed: eps_tot in [eps_phi, eps_phi_e] = [{eps_phi}, {eps_phi_e}])"
        )
    return w


def w_e_row(delta1, L):
    """Per-row removed width: ``2 w_e = L/2 - 2 delta1``, so ``w_e = (L/2 - 2 delta1)/2``."""
    _check_L(L)
    d = np.asarray(delta1, dtype=float)
    if np.any(~((d > 0) & (d <= L / 4))):
        raise StripError(f"delta1 = {delta1} mm must lie in (0, L/4] = (0, {L / 4}] mm for w_e >= 0")
    return (L / 2 - 2.0 * d) / 2.0


@dataclass(frozen=True)
class StripHoop:
    """``eps_phi_e(eps_z)``: Eq. 7 (loading branch) on a grid of ``eps_z``, linear between; NaN outside."""

    eps_z: np.ndarray
    eps_phi_e: np.ndarray
    P_MPa: float
    r_mm: float

    def __call__(self, eps_z: ArrayLike) -> np.ndarray:
        e = np.asarray(eps_z, dtype=float)
        out = np.interp(e, self.eps_z, self.eps_phi_e)
        return np.where((e >= self.eps_z[0]) & (e <= self.eps_z[-1]), out, np.nan)


def strip_hoop(cfg: dict, R: float, eps_z_range: tuple[float, float] = (-0.1, 1.0), n: int = 111) -> StripHoop:
    """Tabulate Eq. 7 at ``P = Pbar / R``, ``r = R``, the config's Gent elastomer (interpolation error < 1e-4)."""
    el = cfg["elastomer"]
    P = cfg["load"]["Pbar_N_per_mm"] / R  # N/mm^2 = MPa
    ez = np.linspace(*eps_z_range, n)
    e = np.array([hoop_stretch(P, 1 + x, el["mu_MPa"], el["Jm"], el["thickness_mm"], R).eps_phi for x in ez])
    return StripHoop(ez, e, P, R)
