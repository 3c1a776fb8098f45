"""Eq. 8 of the paper: a cell with a strip of width ``w_e`` of its plastic removed (DESIGN.md section 5)::

    eps_tot = ((L - w_e) eps_phi + w_e eps_phi_e) / L
    w_e     = L (eps_tot - eps_phi) / (eps_phi_e - eps_phi)
    w_e_row = (L/2 - 2 delta1) / 2          (per row: 2 w_e = L/2 - 2 delta1)

``eps_phi`` is the cell's hoop strain, ``eps_phi_e`` the bare elastomer strip's (Eq. 7,
:mod:`kirigami.models.strip`).  Units: mm.
"""

from __future__ import annotations

import numpy as np

from kirigami.models.strip import StripError, check_positive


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
