"""The interface-stiffness study: strains of the reference cells against the factor on k."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd


def plot_k_sensitivity(t: pd.DataFrame):
    """``eps_phi`` and ``eps_z`` against ``k / k_0`` (log), one line per cell and interface law (the sensitivity table)."""
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.8), constrained_layout=True)
    styles = {"linear": "-o", "gent": "--s"}
    for (H, d, law), g in t.groupby(["H_over_L", "delta1_over_L", "interface_law"]):
        g = g.sort_values("k_factor")
        ok = g.converged.astype(bool)
        label = f"H/L={H:g}, $\\delta_1$/L={d:g}, {law}"
        for ax, key in zip(axes, ("eps_phi", "eps_z")):
            ax.semilogx(g.k_factor[ok], g[key][ok], styles.get(law, "-o"), ms=4, label=label)
            if (~ok).any():
                ax.semilogx(g.k_factor[~ok], [0] * int((~ok).sum()), "rx", ms=8)
    for ax, lab in zip(axes, (r"$\varepsilon_\phi$", r"$\varepsilon_z$")):
        ax.axvline(1.0, color="0.6", lw=0.8)
        ax.set_xlabel(r"$k / k_0$,  $k_0 = 4\mu/t_f$")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    return fig
