"""Figures of the inverse design: each design against its target, and the jar resolution study.

Design figure (``jar.png``, ``hook.png``): (a) the target and the predicted
shape (axisymmetric: the profile ``r(z)`` mirrored about the axis with the
rows' points ``(r^i, z^i)``; path: the centre line with the rows' points
``(x^i, z^i)``, coloured by the side of their stiff cell); (b) the design map,
one band per kirigami row bottom to top, as the paper's Figs. 2d and 3e
(``H/L`` and ``delta1/L`` per row; for a path ``beta`` and ``delta1/L``); the
legend carries every optimiser's objective.  Resolution figure
(``jar_resolution.png``): the predicted profile's mismatch over ``R`` and the objective
against ``n_z``, one curve per ``n_phi`` (the paper's Fig. S12).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402


def _objectives_text(summary: dict) -> str:
    """One line per optimiser run, the best marked; and the kept design's objective when a smoothness or
    turning term moved it off the best run's optimum."""
    lines = [f"{k}{' (best)' if k == summary['best'] else ''}: {obj:.4g} mm, "
             f"{summary['evaluations'][k]} evals, {summary['wall_time_s'][k]:.1f} s"
             for k, obj in summary["objectives"].items()]
    kept, best = summary.get("objective"), summary["objectives"].get(summary["best"])
    if kept is not None and best is not None and abs(kept - best) > 1e-9 * max(1.0, abs(best)):
        lines.append(f"kept design (regularised from the best): {kept:.4g} mm")
    return "\n".join(lines)


def profile_axes(ax, R: float) -> None:
    """A meridian plot ``(+-r, z)`` at true scale, the deflated radius ``R`` marked on both sides."""
    for s in (1, -1):
        ax.axvline(s * R, color="0.7", lw=0.6, ls=":")
    ax.set_xlabel("r (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_aspect("equal")


def _axisymmetric(name: str, rows: pd.DataFrame, summary: dict, target, axes) -> None:
    ax, ax_h, ax_d = axes
    p = {k: rows[k].to_numpy() for k in rows.columns}
    p["z_top_mm"] = float(np.sum(p["h_mm"]))
    R = summary["R_mm"]
    rt, zt = target.points.T
    for s in (1, -1):
        ax.plot(s * rt, zt, color="0.3", lw=2, label="target" if s == 1 else None)
    r_line = np.r_[p["r_mm"][0], p["r_mm"], p["r_mm"][-1]]
    z_line = np.r_[0.0, p["z_mm"], p["z_top_mm"]]
    for s in (1, -1):
        ax.plot(s * r_line, z_line, color="C0", lw=1.2, ls="--", label="predicted" if s == 1 else None)
        ax.plot(s * p["r_mm"], p["z_mm"], "o", color="C0", ms=4, label="rows $(r^i, z^i)$" if s == 1 else None)
    ax.axhline(p["z_top_mm"], color="C0", lw=0.6, ls=":")
    profile_axes(ax, R)
    ax.set_title(f"(a) {name}: target and predicted profile\n$n_z$ = {summary['n_rows']}, "
                 f"$n_\\varphi$ = {summary['n_phi']}, R = {R:.1f} mm", fontsize=10)
    ax.legend(fontsize=7, loc="lower center")
    n = summary["n_rows"]
    rows = np.arange(n)
    ax_h.barh(rows, p["H_over_L"], color=plt.cm.viridis((p["H_over_L"] - 0.5) / 1.5), edgecolor="k", lw=0.4)
    ax_h.set_xlim(0, 2.1)
    ax_h.set_xlabel("$H/L$")
    ax_h.set_ylabel("row (base = 0)")
    ax_d.barh(rows, p["delta1_over_L"], color=plt.cm.magma(0.2 + 3.5 * p["delta1_over_L"]), edgecolor="k", lw=0.4)
    ax_d.set_xlim(0, 0.19)
    ax_d.set_xlabel(r"$\delta_1/L$")
    for a, v, f in ((ax_h, p["H_over_L"], "{:.2f}"), (ax_d, p["delta1_over_L"], "{:.3f}")):
        for i, x in enumerate(v):
            a.text(x, i, " " + f.format(x), va="center", fontsize=6)
        a.set_yticks(rows if n <= 20 else rows[::5])
    ax_h.set_title("(b) design map", fontsize=10, loc="left")


def _path(name: str, rows: pd.DataFrame, summary: dict, target, axes) -> None:
    ax, ax_b, ax_d = axes
    p = {k: rows[k].to_numpy() for k in rows.columns}
    beta_max = summary["dtheta_max_rad"]
    xt, zt = target.points.T
    ax.plot(xt, zt, color="0.3", lw=2, label="target path")
    x = np.r_[0.0, p["x_mm"]]
    z = np.r_[0.0, p["z_mm"]]
    ax.plot(x, z, color="C0", lw=1.2, ls="--", label="predicted centre line")
    straight = np.abs(p["beta_rad"]) < 0.01 * beta_max
    pos = (p["beta_rad"] >= 0) & ~straight
    neg = (p["beta_rad"] < 0) & ~straight
    for sel, mk, col, lab in ((pos, "o", "C0", r"row, stiff cell at $\varphi = 0$"),
                              (neg, "s", "C3", r"row, stiff cell at $\varphi = \pi$"),
                              (straight, "o", "0.6", r"straight row ($|\beta| < 1\%$ of max)")):
        if sel.any():
            ax.plot(p["x_mm"][sel], p["z_mm"][sel], mk, color=col, ms=3.5, label=lab)
    colours = np.where(straight, "0.6", np.where(pos, "C0", "C3"))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_aspect("equal")
    ax.set_title(f"(a) {name}: target and predicted centre line\n$n_z$ = {summary['n_rows']}, "
                 f"$n_\\varphi$ = {summary['n_phi']}, $H/L$ = {summary['ring_H_over_L']:g}", fontsize=10)
    ax.legend(fontsize=7, loc="best")
    n = summary["n_rows"]
    rows = np.arange(n)
    ax_b.barh(rows, np.degrees(p["beta_rad"]), color=colours, edgecolor="k", lw=0.3)
    bm = np.degrees(beta_max)
    ax_b.set_xlim(-1.1 * bm, 1.1 * bm)
    for s in (-1, 1):
        ax_b.axvline(s * bm, color="0.5", lw=0.6, ls=":")
    ax_b.set_xlabel(r"$\beta^i = \cos\varphi^i\,\Delta\theta^i$ (deg)")
    ax_b.set_ylabel("row (base = 0)")
    ax_d.barh(rows, p["delta1_over_L"], color=colours, edgecolor="k", lw=0.3)
    ax_d.set_xlim(0, 0.19)
    ax_d.set_xlabel(r"soft cells' $\delta_1/L$")
    for a in (ax_b, ax_d):
        a.set_yticks(rows if n <= 20 else rows[::5])
    ax_b.set_title("(b) design map", fontsize=10, loc="left")


def fe_rows_on_profile(ax, fe: dict) -> None:
    """A column-checked design's FE rows before the FE-true loop (``column_check.csv``) and after it
    (``fe_column_check.csv``), mirrored about the axis, on a profile panel."""
    before, after, loop = fe["before"], fe["after"], fe["loop"]
    for s in (1, -1):
        first = s == 1
        ax.plot(s * before.r_fe_mm, before.z_fe_mm, "s", color="C3", ms=4, mfc="none",
                label=f"column FE, table design (max {loop['before']['fe_target_max_mm']:.2f} mm)" if first else None)
        ax.plot(s * after.r_fe_mm, after.z_fe_mm, "D", color="C4", ms=4,
                label=f"column FE, FE-true design (max {loop['fe_target_max_mm']:.2f} mm)" if first else None)


def fe_rows_on_map(ax_h, ax_d, rows: pd.DataFrame) -> None:
    """The FE-true design's ``H/L`` and ``delta1/L`` (``fe_design.csv``) as markers on the design map."""
    i = np.arange(len(rows))
    ax_h.plot(rows["H_over_L"], i, "D", color="C4", ms=4, label="FE-true design")
    ax_d.plot(rows["delta1_over_L"], i, "D", color="C4", ms=4)
    ax_h.legend(fontsize=7, loc="upper right")


def fe_overlay(axes, fe: dict) -> None:
    """:func:`fe_rows_on_profile` and :func:`fe_rows_on_map` on a design figure's three panels."""
    ax, ax_h, ax_d = axes
    fe_rows_on_profile(ax, fe)
    fe_rows_on_map(ax_h, ax_d, fe["design"])
    ax.legend(fontsize=7, loc="lower center")


def plot_design(name: str, rows: pd.DataFrame, summary: dict, target, fe: dict | None = None) -> plt.Figure:
    """Target vs predicted shape and the design map, from the design's table (``design.csv``) and summary;
    with ``fe`` (an axisymmetric design's column check and FE-true loop: :func:`fe_overlay`) their FE rows."""
    fig = plt.figure(figsize=(11, 6.2))
    gs = fig.add_gridspec(1, 3, width_ratios=[1.6, 1, 1], wspace=0.35)
    axes = [fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1])]
    axes.append(fig.add_subplot(gs[0, 2], sharey=axes[1]))
    (_axisymmetric if summary["kind"] == "axisymmetric" else _path)(name, rows, summary, target, axes)
    if fe is not None:
        fe_overlay(axes, fe)
    fig.text(0.5, -0.02, _objectives_text(summary), ha="center", va="top", fontsize=8, family="monospace")
    return fig


def plot_resolution(frame: pd.DataFrame) -> plt.Figure:
    """The jar's mismatch against ``n_z`` per ``n_phi`` (Fig. S12), from ``jar_resolution.csv``."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for k, (n_phi, g) in enumerate(frame.groupby("n_phi")):
        g = g.sort_values("n_z")
        a.plot(g["n_z"], g["shape_mismatch_over_R"], "o-", color=f"C{k}", label=f"$n_\\varphi$ = {n_phi}")
        b.plot(g["n_z"], g["objective_over_R"], "o-", color=f"C{k}", label=f"$n_\\varphi$ = {n_phi}")
    a.set_xlabel("rows $n_z$")
    a.set_ylabel("profile mismatch / R")
    a.set_title("(a) predicted profile vs target (mean distance)", fontsize=10)
    b.set_xlabel("rows $n_z$")
    b.set_ylabel("objective (Eq. 1) / R")
    b.set_title("(b) the optimised objective", fontsize=10)
    for ax, col in ((a, "shape_mismatch_over_R"), (b, "objective_over_R")):
        if (frame[col] > 0).all():
            ax.set_yscale("log")
    a.legend(fontsize=8)
    fig.suptitle("jar resolution: target kept in units of R = $n_\\varphi$ L / 2$\\pi$", fontsize=10)
    return fig
