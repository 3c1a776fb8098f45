"""Figures of the removal strategies: the squash before and after removal (Fig. 4c-d), the calabash, the
supercell FE check of Eq. 8 (Fig. S15).

Squash figure (``squash.png``): the target's outline in the bending plane (grey) against (a) the first
design (Eq. 1 bulb + Eq. 4 neck, no removal), (b) the improved one (strips in the bulb, cells removed at the
neck's tip), (c) bulb and neck optimised jointly (with the same removal); rows with strips / removed cells
are marked; the titles carry the silhouette mismatch.  (d) the bulb's profile with per-row and constant
``w_e`` (Fig. S16).  Calabash figure: target, design without removal and with strips, and the design map.
Supercell figure: ``eps_phi`` and ``eps_z`` of the FE cases against Eq. 8.  Each function returns the
Figure; the pipeline saves it.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import shapely  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from kirigami.design.neck import SquashShape  # noqa: E402
from kirigami.design.silhouettes import predicted_silhouette, target_silhouette  # noqa: E402
from kirigami.inputs.targets import SquashTarget, Target  # noqa: E402
from kirigami.plots.design import fe_rows_on_map, fe_rows_on_profile, profile_axes  # noqa: E402


def _outline(ax: Axes, poly: shapely.Geometry, **kw) -> None:
    geoms = [poly] if poly.geom_type == "Polygon" else list(poly.geoms)
    for k, g in enumerate(geoms):
        x, y = np.asarray(g.exterior.coords).T
        ax.plot(x, y, **({**kw, "label": None} if k else kw))


def _profile(p: dict) -> tuple[np.ndarray, np.ndarray]:
    """An Eq. 1 design's profile polyline ``(r, z)`` from the base ``(r^0, 0)`` to the top ``(r^{n-1}, z_top)``."""
    return np.r_[p["r_mm"][0], p["r_mm"], p["r_mm"][-1]], np.r_[0, p["z_mm"], p["z_top_mm"]]


def plot_squash(target: SquashTarget, shapes: dict[str, SquashShape], mismatch: dict, R: float,
                bulbs: dict[str, dict] | None = None, fe: dict | None = None) -> Figure:
    """Target vs the first, improved and joint squash designs (+ the S16 bulbs: ``{label: profile record}``);
    with ``fe``, the improved bulb's column FE before and after the FE-true loop on its panel."""
    tgt = target_silhouette(target)
    n = len(shapes) + (1 if bulbs else 0)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 6.4), gridspec_kw={"width_ratios": [1] * len(shapes)
                             + ([0.6] if bulbs else [])})
    titles = {"first": "(a) first design: Eq. 1 bulb + Eq. 4 neck", "improved": "(b) strips in the bulb,\ncells removed at the tip",
              "joint": "(c) bulb and neck optimised jointly\n(same removal)"}
    for ax, (key, s) in zip(axes, shapes.items()):
        _outline(ax, tgt, color="0.55", lw=2.5, label="target")
        _outline(ax, predicted_silhouette(s), color="C0", lw=1.2, ls="--", label="predicted")
        b = s.bulb
        strip = np.asarray(b.get("strip", np.zeros(len(b["r_mm"]), bool)), bool)
        ax.plot(b["r_mm"][~strip], b["z_mm"][~strip], "o", color="C0", ms=3, label="bulb row")
        if strip.any():
            ax.plot(b["r_mm"][strip], b["z_mm"][strip], "s", color="C3", ms=3.5, label="bulb row with strips")
        line = s.neck_centre_line()
        ax.plot(line[:, 0], line[:, 1], "-", color="C0", lw=0.8)
        cut = s.removed_per_side > 0
        ax.plot(line[1:, 0][~cut], line[1:, 1][~cut], ".", color="C0", ms=3, label="neck row")
        if cut.any():
            ax.plot(line[1:, 0][cut], line[1:, 1][cut], "D", color="C1", ms=4, label="neck row, cells removed")
        m = mismatch[key]
        ax.set_title(f"{titles.get(key, key)}\nsilhouette mismatch {m['silhouette_mm']:.2f} mm, IoU {m['iou']:.3f}",
                     fontsize=9)
        if fe is not None and key == "improved":
            fe_rows_on_profile(ax, fe)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.legend(fontsize=6, loc="lower right")
    ylim = (min(a.get_ylim()[0] for a in axes[: len(shapes)]), max(a.get_ylim()[1] for a in axes[: len(shapes)]))
    for a in axes[: len(shapes)]:
        a.set_ylim(*ylim)
    axes[0].set_ylabel("z (mm)")
    if bulbs:
        ax = axes[-1]
        rt, zt = target.bulb.points.T
        ax.plot(rt, zt, color="0.55", lw=2.5, label="target bulb")
        for k, (label, p) in enumerate(bulbs.items()):
            ax.plot(*_profile(p), "o--", color=f"C{k + 2}", ms=3, lw=1, label=f"{label}: {p['shape_mismatch_mm']:.2f} mm")
        ax.axvline(R, color="0.7", lw=0.6, ls=":")
        ax.set_title("(d) bulb profile:\nper-row vs constant $w_e$ (Fig. S16)", fontsize=9)
        ax.set_xlabel("r (mm)")
        ax.set_ylabel("z (mm)")
        ax.legend(fontsize=6, loc="lower right")
    fig.suptitle(f"squash, $n_\\varphi$ = 16, R = {R:.2f} mm", fontsize=10)
    return fig


def plot_calabash(target: Target, record: dict, fe: dict | None = None) -> Figure:
    """Target vs the calabash without and with strips, and its design map (``record``: the calabash's
    figure record, ``R_mm``, ``n_rows``, ``n_phi`` and the profile records of ``first`` and ``improved``);
    with ``fe``, the column FE before and after the FE-true loop (:func:`kirigami.plots.design.fe_rows_on_profile`)."""
    fig = plt.figure(figsize=(11, 6.4))
    gs = fig.add_gridspec(1, 3, width_ratios=[1.5, 1, 1], wspace=0.35)
    ax = fig.add_subplot(gs[0, 0])
    R, n_rows = record["R_mm"], record["n_rows"]
    rt, zt = target.points.T
    for s in (1, -1):
        ax.plot(s * rt, zt, color="0.55", lw=2.5, label="target" if s == 1 else None)
    designs = record["designs"]
    for k, (label, key) in enumerate((("Eq. 1 only", "first"), ("Eq. 1 + strips", "improved"))):
        r, z = _profile(designs[key])
        for s in (1, -1):
            ax.plot(s * r, z, "--", color=f"C{k}", lw=1.1,
                    label=f"{label}: mismatch {designs[key]['shape_mismatch_mm']:.2f} mm" if s == 1 else None)
    p = {k: np.asarray(v) for k, v in designs["improved"].items()}
    st = p["strip"]
    ax.plot(p["r_mm"][st], p["z_mm"][st], "s", color="C3", ms=4, label="row with strips")
    ax.plot(p["r_mm"][~st], p["z_mm"][~st], "o", color="C1", ms=3)
    if fe is not None:
        fe_rows_on_profile(ax, fe)
    profile_axes(ax, R)
    ax.set_title(f"(a) calabash: $n_z$ = {n_rows}, $n_\\varphi$ = {record['n_phi']}, "
                 f"R = {R:.2f} mm", fontsize=10)
    ax.legend(fontsize=7, loc="lower center")
    rows = np.arange(n_rows)
    a1 = fig.add_subplot(gs[0, 1])
    a2 = fig.add_subplot(gs[0, 2], sharey=a1)
    a1.barh(rows, p["H_over_L"], color=np.where(st, "C3", "C0"), edgecolor="k", lw=0.4)
    a1.set_xlim(0, 2.1)
    a1.set_xlabel("$H/L$")
    a1.set_ylabel("row (base = 0)")
    a2.barh(rows, p["delta1_over_L"], color=np.where(st, "C3", "C0"), edgecolor="k", lw=0.4)
    a2.set_xlim(0, 0.19)
    a2.set_xlabel(r"$\delta_1/L$")
    for i in np.flatnonzero(st):
        a2.text(p["delta1_over_L"][i], i, f" $2w_e$ = {2 * p['w_e_mm'][i]:.2f} mm", va="center", fontsize=6)
    a1.set_title("(b) design map (red: strips in every 2nd cell)", fontsize=9, loc="left")
    if fe is not None:
        fe_rows_on_map(a1, a2, fe["design"])
    return fig


def plot_supercell(frame: pd.DataFrame) -> Figure:
    """FE ``eps_phi``, ``eps_z`` of the intact cell, S15a, S15b against Eq. 8 (the supercell table)."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    x = np.arange(len(frame))
    labels = [f"H/L {h:g}\n$\\delta_1/L$ {d:g}" for h, d in zip(frame["H_over_L"], frame["delta1_over_L"])]
    bars = [("eps_phi_intact", "FE intact cell", "0.6"), ("eps_phi_cell", "FE strip $w_e$ in each cell (S15a)", "C0"),
            ("eps_phi_pair", "FE 2-cell, strip $2w_e$ in one (S15b)", "C1"), ("eps_tot_eq8", "Eq. 8", "C3")]
    _grouped_bars(a, frame, x, labels, bars, r"$\varepsilon_\varphi$", r"(a) hoop strain: FE supercells vs Eq. 8")
    _grouped_bars(b, frame, x, labels, [("eps_z_intact", "FE intact", "0.6"), ("eps_z_cell", "FE S15a", "C0"),
                                        ("eps_z_pair", "FE S15b", "C1")],
                  r"$\varepsilon_z$", r"(b) axial strain (Eq. 8 keeps the intact cell's)")
    return fig


def _grouped_bars(ax: Axes, frame: pd.DataFrame, x: np.ndarray, labels: list[str],
                  bars: list[tuple[str, str, str]], ylabel: str, title: str, width: float = 0.2) -> None:
    """One bar per ``(column, label, colour)`` of ``bars`` at each point ``x``, grouped and centred."""
    offset = (len(bars) - 1) / 2
    for k, (col, lab, c) in enumerate(bars):
        if col in frame:
            ax.bar(x + (k - offset) * width, frame[col].astype(float), width, color=c, label=lab)
    ax.set_xticks(x, labels, fontsize=8)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7)
