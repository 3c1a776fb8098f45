"""The figure of the two-shape design: one balloon at two pressures against its two targets.

(a) the meridian at ``P_A`` and at ``P_B``: each target, the profile the tables predict at that pressure
(rows' points on it) and the column FE's rows, on the radii's own scale (the two shapes differ by
millimetres on a radius of 50: at true scale the barrel looks straight); (b) the design map, ``H/L`` and ``delta1/L`` per row;
(c) the load-path spread that bounds the design: over the grid, the range of ``eps_phi(P_B)`` among the
cells of one ``eps_phi(P_A)``, with the rows of the design on it.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

COLOURS = {"A": "tab:blue", "B": "tab:red"}


def _state_line(ax, rows: pd.DataFrame, k: str, record: dict, target, check: pd.DataFrame | None) -> None:
    """One state's target, predicted profile and FE rows on the meridian axes (mirrored about the axis)."""
    s = record["states"][k]
    c = COLOURS[k]
    r, z = rows[f"r_mm_{k}"].to_numpy(), rows[f"z_mm_{k}"].to_numpy()
    z_top = float((rows["H_mm"] * (1 + rows[f"eps_z_{k}"])).sum())
    pr, pz = np.r_[r[0], r, r[-1]], np.r_[0.0, z, z_top]
    t = target.points
    ax.plot(t[:, 0], t[:, 1], color=c, lw=4, alpha=0.25, label=f"target {k}")
    ax.plot(pr, pz, color=c, lw=1.2, label=f"{k}: {s['P_kPa']:g} kPa, tables (f = {s['objective_mm']:.3g} mm)")
    ax.plot(r, z, "o", color=c, ms=3)
    if check is not None:
        cc = s.get("column_check", {})
        ax.plot(check["r_fe_mm"], check["z_fe_mm"], "x", color=c, ms=5,
                label=f"{k}: column FE (to target max {cc.get('fe_target_max_mm', float('nan')):.2g} mm)")


def _spread(ax, spread: pd.DataFrame, rows: pd.DataFrame) -> None:
    """The reachable ``eps_phi(P_B)`` band over ``eps_phi(P_A)``, the design's rows on it."""
    x = 0.5 * (spread["eps_phi_A_lo"] + spread["eps_phi_A_hi"])
    ax.fill_between(x, spread["eps_phi_B_min"], spread["eps_phi_B_max"], color="0.85", label="grid: range of eps_phi(P_B)")
    ax.plot(rows["eps_phi_A"], rows["eps_phi_B"], "ko", ms=4, label="design rows")
    ax.set_xlabel("eps_phi at P_A")
    ax.set_ylabel("eps_phi at P_B")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("(c) load-path spread", fontsize=9)


def plot_two_shape(record: dict, rows: pd.DataFrame, targets: dict, checks: dict, spread: pd.DataFrame) -> plt.Figure:
    """The two-shape figure (see the module); ``checks``: each state's column-check table (or None)."""
    fig = plt.figure(figsize=(12, 6.5))
    gs = fig.add_gridspec(2, 3, width_ratios=[1.6, 0.7, 1.0])
    ax = fig.add_subplot(gs[:, 0])
    for k in ("A", "B"):
        _state_line(ax, rows, k, record, targets[k], checks.get(k))
    ax.axvline(record["R_mm"], color="0.7", lw=0.6, ls=":", label=f"deflated R = {record['R_mm']:.2f} mm")
    ax.set_xlabel("r (mm)")
    ax.set_ylabel("z (mm)")
    ax.legend(fontsize=7, loc="center", bbox_to_anchor=(0.62, 0.5))
    ax.set_title(f"(a) {record['name']}: one balloon, two shapes (f = {record['objective']:.3g} mm)", fontsize=9)
    y = np.arange(len(rows))
    ax_h, ax_d = fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, 1])
    ax_h.barh(y, rows["H_over_L"], color="0.5")
    ax_h.set_xlabel("H/L")
    ax_d.barh(y, rows["delta1_over_L"], color="0.5")
    ax_d.set_xlabel("delta1/L")
    for a in (ax_h, ax_d):
        a.set_ylabel("row")
    ax_h.set_title("(b) design map", fontsize=9)
    _spread(fig.add_subplot(gs[:, 2]), spread, rows)
    fig.tight_layout()
    return fig
