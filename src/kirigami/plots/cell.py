"""Fig. 2a: filled contour maps of the cell database, eps_z and eps_phi over (delta1/L, H/L)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd


def strain_grids(table: pd.DataFrame):
    """``(d1, H, {"eps_z": grid, "eps_phi": grid}, converged)`` on the table's rectangular grid."""
    d1 = np.sort(table.delta1_over_L.unique())
    H = np.sort(table.H_over_L.unique())
    pivot = {k: table.pivot(index="H_over_L", columns="delta1_over_L", values=k).reindex(index=H, columns=d1)
             for k in ("eps_z", "eps_phi")}
    conv = table.pivot(index="H_over_L", columns="delta1_over_L", values="converged").reindex(index=H, columns=d1)
    return d1, H, {k: v.to_numpy(float) for k, v in pivot.items()}, conv.to_numpy(bool)


def plot_cell_strains(table: pd.DataFrame, title_suffix: str = ""):
    """Two panels like the paper's Fig. 2a of the cell database ``table``; failed points are crossed out,
    never contoured."""
    d1, H, grids, conv = strain_grids(table)
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 4.0), constrained_layout=True)
    D, HH = np.meshgrid(d1, H)
    for ax, (key, label, cmap) in zip(axes, [("eps_z", r"$\varepsilon_z$", "viridis"), ("eps_phi", r"$\varepsilon_\phi$", "magma")]):
        Z = np.where(conv, grids[key], np.nan)
        if len(d1) > 1 and len(H) > 1:
            cs = ax.contourf(D, HH, Z, levels=14, cmap=cmap)
            ax.contour(D, HH, Z, levels=cs.levels, colors="k", linewidths=0.3, alpha=0.5)
            fig.colorbar(cs, ax=ax, label=label)
        else:
            sc = ax.scatter(D, HH, c=Z, cmap=cmap, s=120)
            fig.colorbar(sc, ax=ax, label=label)
        ax.plot(D[conv], HH[conv], "k.", ms=2)
        if (~conv).any():
            ax.plot(D[~conv], HH[~conv], "rx", ms=8, mew=2, label="not converged")
            ax.legend(loc="upper right", fontsize=8)
        ax.set_xlabel(r"$\delta_1 / L$")
        ax.set_ylabel(r"$H / L$")
        ax.set_title(f"{label} at $\\bar P$ = P R{title_suffix}")
    return fig
