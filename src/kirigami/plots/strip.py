"""Figure of the strip model: the Gent thin-cylinder pressure curve (Eq. 7) and its operating point.

(a) ``P(lam_phi)`` of the worked example's strip at the calibrated ``Jm``, the
neo-Hookean tube for reference, the lock, limit points (if any), stable
(``dP/dlam_phi > 0``) and unstable parts drawn apart, the operating point
``(P, 1 + eps_phi_e)``.  (b) ``eps_phi_e`` against ``Jm`` at the same pressure.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _curve(ax, s: dict, c: dict) -> None:
    """Panel (a): Gent and neo-Hookean ``P(lam_phi)``, lock, limit points, operating point."""
    ex = s["inputs"]
    lam_z, t, r, Jm = 1.0 + ex["eps_z"], ex["t_mm"], ex["r_mm"], s["Jm"]
    P_op, lam_op = ex["P_kPa"], 1.0 + s["eps_phi_e"]
    lam, P, stable, lam_l = c["lam"], c["P_kPa"], c["stable"], c["lam_lock"]
    ax.plot(lam, np.where(stable, P, np.nan), color="C0", lw=2, label=f"Gent, $J_m$ = {Jm:.2f} (stable)")
    if not stable.all():
        ax.plot(lam, np.where(~stable, P, np.nan), color="C0", lw=1.5, ls=":", label="Gent, unstable")
    ax.plot(lam, c["P_nh_kPa"], color="0.45", lw=1.3, ls="--", label="neo-Hookean ($J_m \\to \\infty$)")
    ax.axhline(c["bound_kPa"], color="0.45", lw=0.8, ls=":")
    ax.text(1.02 * lam[0] + 0.05, 0.8 * c["bound_kPa"], r"neo-Hookean bound $\mu t/(r\lambda_z)$",
            fontsize=7.5, color="0.35", va="top")
    ax.axvline(lam_l, color="C3", lw=1, ls="-.", label=f"Gent lock $\\lambda_\\varphi$ = {lam_l:.3f}")
    if c["limit_lam"].size:
        ax.plot(c["limit_lam"], c["limit_P_kPa"], "kv", ms=7, label="limit points ($dP/d\\lambda_\\varphi = 0$)")
    else:
        ax.text(0.03, 0.97, "no limit point at fixed $\\lambda_z$:\n$dP/d\\lambda_\\varphi > 0$ up to the lock",
                transform=ax.transAxes, fontsize=8, va="top")
    ax.axhline(P_op, color="C1", lw=0.8, ls=":")
    ax.plot([lam_op], [P_op], "o", color="C1", ms=8, mec="k", zorder=5,
            label=f"operating point: {P_op:g} kPa, $\\varepsilon_\\varphi^e$ = {lam_op - 1:.2f}")
    ax.set_yscale("log")
    ax.set_ylim(0.02, 60.0)
    ax.set_xlim(lam[0], lam_l + 0.25)
    ax.set_xlabel(r"hoop stretch $\lambda_\varphi$")
    ax.set_ylabel("pressure $P$ (kPa)")
    ax.set_title(f"(a) strip, r = {r:g} mm, t = {t:g} mm, $\\lambda_z$ = {lam_z:g}", fontsize=10)
    ax.legend(fontsize=7.5, loc="lower right", framealpha=0.95)
    ax.grid(alpha=0.3, which="major")
    ax.grid(alpha=0.1, which="minor")


def _sensitivity(ax, s: dict, c: dict) -> None:
    """Panel (b): ``eps_phi_e`` against ``Jm`` at the worked example's pressure."""
    ex = s["inputs"]
    ax.plot(c["Jm_grid"], c["eps_phi_e_grid"], color="C0", lw=2)
    ax.plot([s["Jm"]], [s["eps_phi_e"]], "o", color="C1", mec="k", ms=8, zorder=5,
            label=f"calibrated $J_m$ = {s['Jm']:.3f}: {s['eps_phi_e']:.3f}")
    ax.plot([s["Jm_config"]], [s["eps_phi_e_config_Jm"]], "s", color="C2", mec="k", ms=6, zorder=6,
            label=f"config $J_m$ = {s['Jm_config']:g}: {s['eps_phi_e_config_Jm']:.3f}")
    ax.axhline(s["eps_phi_e_paper"], color="0.5", lw=0.8, ls=":", label=f"paper: {s['eps_phi_e_paper']:g}")
    ax.set_xlabel("Gent locking parameter $J_m$")
    ax.set_ylabel(r"hoop strain of the strip $\varepsilon_\varphi^e$")
    ax.set_title(f"(b) at P = {ex['P_kPa']:g} kPa: $d\\varepsilon_\\varphi^e/dJ_m$ = {s['deps_phi_e_dJm']:.3f}",
                 fontsize=10)
    ax.legend(fontsize=7.5, loc="upper left")
    ax.grid(alpha=0.25)


def plot_gent(s: dict, curves: dict):
    """The strip figure of the calibration summary ``s`` and its ``curves``
    (:func:`kirigami.models.strip_calibration.calibration_summary` and ``figure_curves``)."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10.5, 4.2), gridspec_kw={"width_ratios": [1.35, 1]})
    _curve(a, s, curves)
    _sensitivity(b, s, curves)
    fig.tight_layout()
    return fig
