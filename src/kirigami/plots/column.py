"""Figure of the column check (``superposition.png``): superposition against the column FE, per design.

One column of panels per axisymmetric design: (top) the target profile, the
profile the design predicts by superposing its rows' cell strains (the rows'
points ``(r^i, z^i)`` joined as in the design figure), the column FE's meridian
``(r(Y), z(Y))`` with its rows' points, all mirrored about the axis; (bottom)
per row the FE minus superposition in ``r`` and ``z`` (and, when the rows were
also solved as cells on the column's mesh, the FE minus that superposition).
With the FE-true loop's result (``fe_column_check.csv``, ``fe_loop.json``) the top panel also shows the kept
iterate's FE rows, and the bottom one each row's FE distance to the target before and after the loop.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from kirigami.design.forward import polyline_distance  # noqa: E402


def plot_loop(ax, ax_d, frame, loop_frame, loop: dict, pts: np.ndarray) -> str:
    """The FE-true loop's kept FE rows on the profile panel ``ax``, and on ``ax_d`` each row's FE distance to
    the target before (the table design) and after; the title's line of distances."""
    for s in (1, -1):
        ax.plot(s * loop_frame.r_fe_mm, loop_frame.z_fe_mm, "D", color="C4", ms=4,
                label=f"column FE after the FE-true loop (iteration {loop['kept_iteration']})" if s == 1 else None)
    before = polyline_distance(frame[["r_fe_mm", "z_fe_mm"]].to_numpy(), pts)
    ax_d.plot(frame["index"], before, "v:", color="0.4", ms=3, label="FE to target, before the loop")
    ax_d.plot(loop_frame["index"], loop_frame.distance_to_target_mm, "D-", color="C4", ms=3,
              label="FE to target, after the loop")
    b = loop["before"]
    return (f"\nFE to target: max {b['fe_target_max_mm']:.2f} -> {loop['fe_target_max_mm']:.2f} mm, "
            f"rms {b['fe_target_rms_mm']:.2f} -> {loop['fe_target_rms_mm']:.2f} mm")


def plot_superposition(names, frames, summaries, targets, loops=None) -> plt.Figure:
    """``names[k]``: its ``column_check.csv`` table ``frames[k]``, its ``column_check.json`` record
    ``summaries[k]`` and its target's ``(r, z)`` points ``targets[k]``; one column of panels each.
    ``loops[k]``: ``(fe_column_check frame, fe_loop record)`` of the design's FE-true loop, or None."""
    n = len(names)
    fig, axes = plt.subplots(2, n, figsize=(4.6 * n, 9.0), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1.2]})
    for k, name in enumerate(names):
        frame, summ, pts = frames[k], summaries[k], np.asarray(targets[k])
        ax, ax_d = axes[0, k], axes[1, k]
        prof = summ["profile"]
        r_sup = np.r_[frame.r_sup_mm.iloc[0], frame.r_sup_mm, frame.r_sup_mm.iloc[-1]]
        z_sup = np.r_[0.0, frame.z_sup_mm, summ["z_top_sup_mm"]]
        for s in (1, -1):
            first = s == 1
            ax.plot(s * pts[:, 0], pts[:, 1], color="0.3", lw=2, label="target" if first else None)
            ax.plot(s * r_sup, z_sup, color="C0", lw=1.2, ls="--", label="superposition (cell table)" if first else None)
            ax.plot(s * frame.r_sup_mm, frame.z_sup_mm, "o", color="C0", ms=3.5)
            ax.plot(s * np.asarray(prof["r_mm"]), prof["z_mm"], color="C3", lw=1.0,
                    label="column FE" if first else None)
            ax.plot(s * frame.r_fe_mm, frame.z_fe_mm, "s", color="C3", ms=3.5, mfc="none",
                    label="column FE rows" if first else None)
            if "r_ref_mm" in frame:
                ax.plot(s * frame.r_ref_mm, frame.z_ref_mm, "x", color="C2", ms=4,
                        label="superposition (cells on the column's mesh)" if first else None)
        ax.axvline(summ["R_mm"], color="0.7", lw=0.6, ls=":")
        ax.axvline(-summ["R_mm"], color="0.7", lw=0.6, ls=":")
        ax.set_aspect("equal")
        ax.set_xlabel("r (mm)")
        ax.set_ylabel("z (mm)")
        loop_line = plot_loop(ax, ax_d, frame, *loops[k], pts) if loops and loops[k] else ""
        ax.set_title(f"{name}: {summ['n_rows']} rows, $n_\\varphi$ = {summ['n_phi']}\n"
                     f"FE vs superposition: max {summ['column_check_max_mm']:.2f} mm, "
                     f"rms {summ['column_check_rms_mm']:.2f} mm{loop_line}", fontsize=9)
        ax.legend(fontsize=6.5, loc="lower center")
        i = frame["index"].to_numpy()
        ax_d.axhline(0.0, color="0.6", lw=0.6)
        ax_d.plot(i, frame.dr_mm, "o-", color="C3", ms=3, label="$r_{FE} - r_{sup}$")
        ax_d.plot(i, frame.dz_mm, "s-", color="C1", ms=3, label="$z_{FE} - z_{sup}$")
        if "r_ref_mm" in frame:
            ax_d.plot(i, frame.r_fe_mm - frame.r_ref_mm, "x--", color="C2", ms=4, label="$r_{FE} - r_{cells}$")
            ax_d.plot(i, frame.z_fe_mm - frame.z_ref_mm, "+--", color="C2", ms=4, label="$z_{FE} - z_{cells}$")
        ax_d.set_xlabel("row (0 = base)")
        ax_d.set_ylabel("difference (mm)")
        ax_d.legend(fontsize=6.5)
    fig.suptitle("Superposition of single rows against the column FE (DESIGN.md section 8)", fontsize=10)
    fig.tight_layout()
    return fig
