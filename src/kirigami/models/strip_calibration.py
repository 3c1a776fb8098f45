"""Calibration of the Gent ``Jm`` from the paper's worked example (Eqs. 7-8), and the curves of its figure.

The worked example (10 kPa, r = 30.56 mm, t = 0.5 mm, ``eps_z = 0.054``) gives the strip's hoop strain
``eps_phi_e``; :func:`calibrate_Jm` inverts Eq. 7 for the ``Jm`` that reproduces it, and Eq. 8 gives the
removed width ``w_e`` of the example.  :func:`calibration_summary` is every number of that calibration (the
record ``strip_calibration.json`` holds); :func:`figure_curves` the curves its figure draws.
"""

from __future__ import annotations

import numpy as np

from kirigami.models.strip import (KPA, calibrate_Jm, dpressure, hoop_stretch, invariant_I1, lam_lock, lam_zero,
                                   limit_points, pressure)
from kirigami.models.strip_removal import removed_width, w_e_row

def eps_phi_e_at(Jm, ex: dict, mu) -> float:
    """Hoop strain of the worked example's strip (loading branch) at locking parameter ``Jm``."""
    return hoop_stretch(ex["P_kPa"] * KPA, 1.0 + ex["eps_z"], mu, Jm, ex["t_mm"], ex["r_mm"]).eps_phi


def calibration_summary(cfg: dict) -> dict:
    """Every number of the calibration: ``Jm``, ``eps_phi_e`` (at it and at the config's ``Jm``),
    ``w_e_mm``, ``w_e7_mm``, limit points, roots, branch, and ``eps_phi_e`` against ``Jm``."""
    ex, mu = cfg["strip"]["worked_example"], cfg["elastomer"]["mu_MPa"]
    L = cfg["geometry"]["L_mm"]
    P, lam_z, t, r = ex["P_kPa"] * KPA, 1.0 + ex["eps_z"], ex["t_mm"], ex["r_mm"]
    Jm = calibrate_Jm(P, r, t, ex["eps_z"], ex["eps_phi_e"], mu)
    sol = hoop_stretch(P, lam_z, mu, Jm, t, r)
    Jm_cfg = cfg["elastomer"]["Jm"]
    eps_cfg = eps_phi_e_at(Jm_cfg, ex, mu)
    lp = sol.limits
    mx, mn = lp.first("max"), lp.first("min")
    Jm_sweep = np.asarray(cfg["strip"].get("Jm_sensitivity", []), dtype=float)
    eps_sweep = [eps_phi_e_at(J, ex, mu) for J in Jm_sweep]
    h = 1e-3 * Jm
    deps_dJm = (eps_phi_e_at(Jm + h, ex, mu) - eps_phi_e_at(Jm - h, ex, mu)) / (2 * h)
    w_e = float(removed_width(ex["eps_tot"], ex["eps_phi"], sol.eps_phi, L))
    return {
        "Jm": Jm,
        "Jm_config": Jm_cfg,
        "eps_phi_e": sol.eps_phi,
        "eps_phi_e_config_Jm": eps_cfg,
        "eps_phi_e_paper": ex["eps_phi_e"],
        "w_e_mm": w_e,
        "w_e_mm_config_Jm": float(removed_width(ex["eps_tot"], ex["eps_phi"], eps_cfg, L)),
        "w_e7_mm": float(w_e_row(ex["delta1_over_L"] * L, L)),
        "L_mm": L,
        "branch": sol.branch,
        "roots_lam_phi": sol.roots.tolist(),
        "roots_stable": sol.stable.tolist(),
        "roots_branch": list(sol.branches),
        "n_limit_points": int(lp.lam.size),
        "limit_point_max_lam": mx[0] if mx else None,
        "limit_point_max_kPa": mx[1] / KPA if mx else None,
        "limit_point_min_lam": mn[0] if mn else None,
        "limit_point_min_kPa": mn[1] / KPA if mn else None,
        "monotone": lp.lam.size == 0,
        "lam_lock": lam_lock(lam_z, Jm),
        "lock_fraction": float((invariant_I1(sol.lam_phi, lam_z) - 3.0) / Jm),
        "P_neo_hookean_sup_kPa": mu * t / (r * lam_z) / KPA,
        "deps_phi_e_dJm": deps_dJm,
        "Jm_sensitivity": Jm_sweep.tolist(),
        "eps_phi_e_sensitivity": eps_sweep,
        "inputs": {"P_kPa": ex["P_kPa"], "r_mm": r, "t_mm": t, "eps_z": ex["eps_z"], "mu_MPa": mu,
                   "eps_phi": ex["eps_phi"], "eps_tot": ex["eps_tot"], "delta1_over_L": ex["delta1_over_L"]},
    }


def figure_curves(s: dict) -> dict[str, np.ndarray | float]:
    """What the figure of :func:`calibration_summary` ``s`` draws, pressures in kPa.

    (a) Eq. 7 ``P(lam_phi)`` from ``lam_0`` to the lock at the calibrated ``Jm`` (``P_kPa``, ``stable`` where
    ``dP/dlam_phi > 0``), the neo-Hookean tube (``P_nh_kPa``) and its bound ``mu t/(r lam_z)``, the lock
    and the limit points; (b) ``eps_phi_e`` against ``Jm`` from 0.6 to 1.5 times the calibrated ``Jm``.
    """
    ex = s["inputs"]
    lam_z, mu, t, r, Jm = 1.0 + ex["eps_z"], ex["mu_MPa"], ex["t_mm"], ex["r_mm"], s["Jm"]
    lam_l = lam_lock(lam_z, Jm)
    lam = lam_zero(lam_z) + (lam_l - lam_zero(lam_z)) * np.concatenate(
        [np.linspace(0.0, 0.98, 600), 1.0 - np.geomspace(0.02, 1e-6, 300)])
    lp = limit_points(lam_z, mu, Jm, t, r)
    Jm_grid = np.linspace(0.6 * Jm, 1.5 * Jm, 80)
    return {
        "lam": lam, "P_kPa": pressure(lam, lam_z, mu, Jm, t, r) / KPA,
        "stable": dpressure(lam, lam_z, mu, Jm, t, r) > 0,
        "P_nh_kPa": pressure(lam, lam_z, mu, np.inf, t, r) / KPA, "bound_kPa": mu * t / (r * lam_z) / KPA,
        "lam_lock": lam_l, "limit_lam": lp.lam, "limit_P_kPa": lp.P / KPA,
        "Jm_grid": Jm_grid, "eps_phi_e_grid": np.array([eps_phi_e_at(J, ex, mu) for J in Jm_grid]),
    }
