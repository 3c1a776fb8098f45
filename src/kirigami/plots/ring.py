"""Fig. 3b: the ring's axial strain and bending angle against delta1/L of its soft cells."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd


def plot_ring(table: pd.DataFrame):
    """``eps_z`` of the ring beside the unit cell's, and ``dtheta`` (degrees), against ``delta1/L`` (the ring table)."""
    t = table.sort_values("delta1_over_L")
    ok = t.converged.astype(bool)
    fig, ax = plt.subplots(figsize=(5.2, 3.8), constrained_layout=True)
    ax.plot(t.delta1_over_L[ok], t.eps_z[ok], "o-", color="C0", label=r"ring $\varepsilon_z$")
    ax.plot(t.delta1_over_L, t.eps_z_cell, "s--", color="C0", mfc="none", label=r"unit cell $\varepsilon_z$")
    ax.set_xlabel(r"$\delta_1 / L$ of the seven soft cells")
    ax.set_ylabel(r"$\varepsilon_z$", color="C0")
    ax2 = ax.twinx()
    ax2.plot(t.delta1_over_L[ok], np.degrees(t.dtheta_rad[ok]), "^-", color="C3", label=r"$\Delta\theta$")
    ax2.set_ylabel(r"$\Delta\theta$ (deg)", color="C3")
    if (~ok).any():
        ax.plot(t.delta1_over_L[~ok], np.zeros(int((~ok).sum())), "rx", ms=9, mew=2, label="not converged")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="upper right")
    ax.set_title("Ring of 8 cells, one stiff ($\\delta_1/L$ = 0.18), H/L = 0.5")
    ax.grid(alpha=0.3)
    return fig
