"""Fig. 1e-g: the three 20 x 8 balloons predicted from the strain tables.

Top row: each balloon's cut pattern as a cell map (row 0 at the bottom, the
stiff cells dark).  Bottom row: the predicted centre lines, three views of
each (side ``x-z``, side ``y-z``, top ``x-y``), with the sections' outline in
the side view; the numbers give the length, the net bending angle of the end
and how far the centre line leaves its best plane (0 for a planar balloon).
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402



def plot_balloons(balloons: list[tuple[pd.DataFrame, dict]]) -> plt.Figure:
    """One column per balloon: its ``design.csv`` table and ``summary.json`` record (rule ``balloon``)."""
    fig, axes = plt.subplots(2, len(balloons), figsize=(3.6 * len(balloons), 7.4), constrained_layout=True,
                             gridspec_kw={"height_ratios": [1.0, 1.5]}, squeeze=False)
    for k, (rows, summ) in enumerate(balloons):
        n, m = len(rows), summ["n_phi"]
        grid = np.zeros((n, m))
        stiff = rows["stiff_column"].to_numpy()
        grid[np.flatnonzero(stiff >= 0), stiff[stiff >= 0]] = 1.0
        ax = axes[0, k]
        ax.imshow(grid, origin="lower", cmap="Greys", vmin=-0.25, vmax=1.0, aspect=0.5,
                  extent=(0, m, 0, n))
        ax.set_xticks(np.arange(m) + 0.5, [str(c) for c in range(m)], fontsize=7)
        ax.set_xlabel("column")
        ax.set_ylabel("row")
        label = summ.get("figure", "")
        ax.set_title(f"{label}: {summ['name']}\n$\\delta_1/L$ = {summ['delta1_over_L']:g}, stiff "
                     f"{summ['stiff_delta1_over_L']:g} (dark)", fontsize=9)
        ax = axes[1, k]
        p = np.vstack([[0.0, 0.0, 0.0], rows[["x_mm", "y_mm", "z_mm"]].to_numpy()])
        r = np.r_[rows["radius_mm"].iloc[0], rows["radius_mm"].to_numpy()]
        ax.plot(p[:, 0], p[:, 2], "-", color="C0", lw=1.8, label="x-z (side)")
        ax.plot(p[:, 1], p[:, 2], "--", color="C1", lw=1.4, label="y-z (side)")
        ax.plot(p[:, 0], p[:, 1], ":", color="C2", lw=1.4, label="x-y (top)")
        t = np.gradient(p[:, [0, 2]], axis=0)
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        nrm = np.column_stack([-t[:, 1], t[:, 0]])
        for s in (1, -1):
            ax.plot(p[:, 0] + s * r * nrm[:, 0], p[:, 2] + s * r * nrm[:, 1], color="C0", lw=0.6, alpha=0.5)
        ms = summ["measures"]
        ax.text(0.03, 0.97, f"length {ms['length_mm']:.0f} mm\nbending {np.degrees(ms['bending_angle_rad']):.0f} deg\n"
                f"out of plane {ms['out_of_plane_mm']:.1f} mm\n$r/R$ = {ms['lam_phi']:.3f}",
                transform=ax.transAxes, va="top", fontsize=8)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x, y (mm)")
        ax.set_ylabel("z (mm)")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=7, loc="lower right")
    fig.suptitle("Predicted balloons of 20 x 8 cells, H/L = 0.5 (the paper's Fig. 1e-g), from the FE tables",
                 fontsize=10)
    return fig
