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

from kirigami.models import strip  # noqa: E402
from kirigami.plots import save  # noqa: E402


def _curve(ax, lam_z, mu, Jm, t, r, P_op, lam_op) -> None:
    """Panel (a): Gent and neo-Hookean ``P(lam_phi)``, lock, limit points, operating point."""
    kPa = strip.KPA
    lam_l = strip.lam_lock(lam_z, Jm)
    lam = strip.lam_zero(lam_z) + (lam_l - strip.lam_zero(lam_z)) * np.concatenate(
        [np.linspace(0.0, 0.98, 600), 1.0 - np.geomspace(0.02, 1e-6, 300)])
    P = strip.pressure(lam, lam_z, mu, Jm, t, r) / kPa
    stable = strip.dpressure(lam, lam_z, mu, Jm, t, r) > 0
    ax.plot(lam, np.where(stable, P, np.nan), color="C0", lw=2, label=f"Gent, $J_m$ = {Jm:.2f} (stable)")
    if not stable.all():
        ax.plot(lam, np.where(~stable, P, np.nan), color="C0", lw=1.5, ls=":", label="Gent, unstable")
    P_nh = strip.pressure(lam, lam_z, mu, np.inf, t, r) / kPa
    ax.plot(lam, P_nh, color="0.45", lw=1.3, ls="--", label="neo-Hookean ($J_m \\to \\infty$)")
    ax.axhline(mu * t / (r * lam_z) / kPa, color="0.45", lw=0.8, ls=":")
    ax.text(1.02 * lam[0] + 0.05, 0.8 * mu * t / (r * lam_z) / kPa, r"neo-Hookean bound $\mu t/(r\lambda_z)$",
            fontsize=7.5, color="0.35", va="top")
    ax.axvline(lam_l, color="C3", lw=1, ls="-.", label=f"Gent lock $\\lambda_\\varphi$ = {lam_l:.3f}")
    lp = strip.limit_points(lam_z, mu, Jm, t, r)
    if lp.lam.size:
        ax.plot(lp.lam, lp.P / kPa, "kv", ms=7, label="limit points ($dP/d\\lambda_\\varphi = 0$)")
    else:
        ax.text(0.03, 0.97, "no limit point at fixed $\\lambda_z$:\n$dP/d\\lambda_\\varphi > 0$ up to the lock",
                transform=ax.transAxes, fontsize=8, va="top")
    ax.axhline(P_op / kPa, color="C1", lw=0.8, ls=":")
    ax.plot([lam_op], [P_op / kPa], "o", color="C1", ms=8, mec="k", zorder=5,
            label=f"operating point: {P_op / kPa:g} kPa, $\\varepsilon_\\varphi^e$ = {lam_op - 1:.2f}")
    ax.set_yscale("log")
    ax.set_ylim(0.02, 60.0)
    ax.set_xlim(lam[0], lam_l + 0.25)
    ax.set_xlabel(r"hoop stretch $\lambda_\varphi$")
    ax.set_ylabel("pressure $P$ (kPa)")
    ax.set_title(f"(a) strip, r = {r:g} mm, t = {t:g} mm, $\\lambda_z$ = {lam_z:g}", fontsize=10)
    ax.legend(fontsize=7.5, loc="lower right", framealpha=0.95)
    ax.grid(alpha=0.3, which="major")
    ax.grid(alpha=0.1, which="minor")


def _sensitivity(ax, s: dict) -> None:
    """Panel (b): ``eps_phi_e`` against ``Jm`` at the worked example's pressure."""
    ex = s["inputs"]
    mu = ex["mu_MPa"]
    lo, hi = 0.6 * s["Jm"], 1.5 * s["Jm"]
    Jm = np.linspace(lo, hi, 80)
    e = [strip.eps_phi_e_at(J, ex, mu) for J in Jm]
    ax.plot(Jm, e, color="C0", lw=2)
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


def plot_gent(cfg: dict, s: dict, png, pdf) -> None:
    """Write ``strip_gent.png``/``.pdf`` from the calibration summary ``s`` (see :func:`kirigami.strip.calibration_summary`)."""
    ex = s["inputs"]
    lam_z, mu, t, r = 1.0 + ex["eps_z"], ex["mu_MPa"], ex["t_mm"], ex["r_mm"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10.5, 4.2), gridspec_kw={"width_ratios": [1.35, 1]})
    _curve(a, lam_z, mu, s["Jm"], t, r, ex["P_kPa"] * strip.KPA, 1.0 + s["eps_phi_e"])
    _sensitivity(b, s)
    fig.tight_layout()
    save(fig, png, pdf)
