"""Figures of the 3D check: strains of the bonded 3D cell against the 2D model and the paper; a render.

:func:`plot_cell_3d_check` takes the check's table; :func:`render_cell_3d` a deformed half cell
(a pyvista unstructured grid with the point field ``u`` and the cell field ``plastic``) and returns
the image array of an off-screen render (EGL without a display, as :mod:`kirigami.plots.render`).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from kirigami.plots.render import BACKGROUND, WINDOW, pv

SERIES = (("_3d", "3D, bonded (no spring)", "#b2182b"), ("_2d_k1", "2D, k factor 1", "#2166ac"),
          ("_paper", "paper", "#1a1a1a"))


def convergence_note(row: dict) -> str:
    """Lines ``film -0.6/-0.6 %`` (``eps_phi`` / ``eps_z`` against the base at equal ``K``; ``fine``
    against ``mesh``), with the ``K / mu`` of the comparison where it is short of the stated one, for the
    convergence runs in ``row``."""
    text = ""
    for kind in ("film", "mesh", "fine"):
        a, b = row.get(f"rel_eps_phi_{kind}"), row.get(f"rel_eps_z_{kind}")
        if not (pd.notna(a) and pd.notna(b)):  # None or NaN: no such run
            continue
        text += f"\n{kind} {100 * a:+.1f}/{100 * b:+.1f} %"
        K = row.get(f"bulk_ratio_{kind}")
        if pd.notna(K) and K < row["bulk_ratio"]:
            text += f"\n(at K = {K:.0f} mu)"
    return text


def plot_cell_3d_check(frame: pd.DataFrame):
    """Bars of ``eps_phi`` and ``eps_z`` per point: 3D, 2D at ``k = 1``, the paper; below each point the
    matching ``k`` and the convergence runs' changes (:func:`convergence_note`)."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 5), constrained_layout=True)
    x = np.arange(len(frame))
    labels = [f"H/L={r.H_over_L:g}\nd1/L={r.delta1_over_L:g}" for r in frame.itertuples()]
    for ax, key in zip(axes, ("eps_phi", "eps_z")):
        for i, (suffix, name, colour) in enumerate(SERIES):
            col = f"{key}{suffix}"
            if col not in frame:
                continue
            vals = pd.to_numeric(frame[col], errors="coerce").to_numpy(dtype=float)
            ax.bar(x + (i - 1) * 0.27, np.nan_to_num(vals), width=0.27, color=colour, label=name)
        ax.set_xticks(x, labels)
        ax.set_ylabel(key)
        ax.grid(axis="y", alpha=0.3)
    for xi, r in zip(x, frame.itertuples()):
        k = r.k_factor_match
        text = f"k={k:.3g}" if pd.notna(k) else (f"k {'>' if r.k_match_side == 'above' else '<'} bounds"
                                                  if r.k_match_side else "k: -")
        if not bool(r.converged):  # the ramp in K stopped short: the 3D strains are upper bounds
            text += f"\nK = {r.bulk_ratio_reached:.0f} mu of {r.bulk_ratio:.0f}:\n3D an upper bound"
        text += convergence_note(r._asdict())
        axes[0].annotate(text, (xi, 0), xytext=(0, -38), textcoords="offset points", ha="center", va="top",
                         fontsize=7)
    axes[0].legend(fontsize=8)
    fig.suptitle("3D check of the sheet model: hoop and axial strain at Pbar (k: 2D k factor matching the 3D eps_phi)")
    return fig


def render_cell_3d(grid, scale: float = 1.0, z_scale: float = 10.0, window=WINDOW) -> np.ndarray:
    """The deformed half cell (displacement ``u`` times ``scale``; the thickness drawn ``z_scale`` times), plastic
    grey, the elastomer see-through and coloured by its element dilatation ``theta - 1``."""
    warped = grid.copy()
    warped.points = np.asarray(grid.points) + scale * np.asarray(grid.point_data["u"])
    p = pv.Plotter(off_screen=True, window_size=list(window))
    p.set_background(BACKGROUND)
    plastic = warped.threshold(0.5, scalars="plastic")
    elastomer = warped.threshold(0.5, scalars="plastic", invert=True)
    p.add_mesh(plastic.extract_surface(), color="#bdbdbd", show_edges=False)
    top = float(np.max(np.abs(elastomer.cell_data["dilatation"]))) if elastomer.n_cells else 1.0
    p.add_mesh(elastomer.extract_surface(), scalars="dilatation", cmap="coolwarm", clim=(-top, top), opacity=0.4,
               scalar_bar_args={"title": "elastomer theta - 1"})
    p.set_scale(zscale=z_scale)
    p.view_vector((0.45, -1.0, 1.3))
    p.enable_parallel_projection()
    p.reset_camera()
    img = p.screenshot(return_img=True)
    p.close()
    return img
