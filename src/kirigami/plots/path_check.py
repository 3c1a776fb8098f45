"""Figure of the path check (``path_check.png``): each checked row's FE turning and ``eps_z`` against the ring table.

One column of panels per path design: (top) per row the table's turning ``beta^i`` (what the design
assumes) and the ring column's (coarse mesh, and divided by the mesh's error at the reference ring),
each segment in its own colour (a corrected junction as ``<segment>_corrected``); (bottom) ``eps_z``
likewise.  The title gives each segment's end-position error, the whole design's, and after the correction.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402


def plot_path_check(names, frames, summaries) -> plt.Figure:
    """``names[k]``: its ``path_check.csv`` table ``frames[k]`` and its ``path_check.json`` record ``summaries[k]``."""
    fig, axes = plt.subplots(2, len(names), figsize=(5.2 * len(names), 6.4), squeeze=False, sharex="col")
    for k, (name, f, rec) in enumerate(zip(names, frames, summaries)):
        ax_t, ax_e = axes[0, k], axes[1, k]
        lines = []
        for c, (segment, g) in enumerate(f.groupby("segment", sort=False)):
            col = f"C{c}"
            ax_t.plot(g["index"], g.dtheta_table_rad, "o--", color=col, mfc="none", label=f"{segment}: ring table")
            ax_t.plot(g["index"], g.dtheta_fe_mesh_rad, "s-", color=col, label=f"{segment}: ring column FE")
            ax_e.plot(g["index"], g.eps_z_table, "o--", color=col, mfc="none")
            ax_e.plot(g["index"], g.eps_z_fe_mesh, "s-", color=col)
            s = next((x for x in rec["segments"] if x["segment"] == segment), None)
            if s is not None:
                lines.append(f"{segment} {s['rows'][0]}-{s['rows'][1] - 1}: end error {s['end_error_mm']:.2f} mm")
        whole, corr = rec.get("whole_path") or {}, rec.get("correction") or {}
        if whole.get("end_error_mm") is not None:
            lines.append(f"whole design's end: {whole['end_error_mm']:.2f} mm")
        if corr.get("end_error_after_mm") is not None:
            lines.append(f"after the junction correction ({corr['segment']}_corrected): "
                         f"{corr['end_error_after_mm']:.2f} mm")
        ax_t.set_title(f"{name} (n_phi = {rec['n_phi']})\n" + "\n".join(lines), fontsize=8)
        ax_t.set_ylabel("turning per row (rad)")
        ax_e.set_ylabel("eps_z per row")
        ax_e.set_xlabel("row")
        ax_e.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax_t.legend(fontsize=6)
        for ax in (ax_t, ax_e):
            ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig
