"""Figure of the unit-cell geometry and its mesh (section 2 of DESIGN.md).

(a) The cell ``[0, L] x [0, H]`` (dark grey plastic, white slits) inside its
periodic neighbours (light grey), with ``L`` and ``H``.  (b) Zoom at a
``delta1`` hinge: the tip of a horizontal slit and the vertical slit beside it.
(c) Zoom at a ``delta2`` hinge: the tip of a vertical slit and the horizontal
slit above it, with ``delta2`` and ``b``.  (d) The mesh, plastic and
void (elastomer only) coloured apart, and (e, f) the same zooms on the mesh.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch, Polygon, Rectangle  # noqa: E402
from shapely.geometry import LineString  # noqa: E402

from kirigami.geometry.sheet import Sheet, sheet_slits  # noqa: E402
from kirigami.geometry.mesh import SheetMesh  # noqa: E402

PLASTIC, NEIGHBOUR, VOID, EDGE = "0.55", "0.82", "white", "0.15"
ARROW = "C3"


def _dimension(ax, p, q, label, side=(0.0, 0.0), **text) -> None:
    """A two-headed arrow from ``p`` to ``q`` with ``label`` beside its middle (offset ``side``)."""
    ax.annotate("", xy=q, xytext=p, arrowprops=dict(arrowstyle="<|-|>", color=ARROW, lw=1.1, mutation_scale=9,
                                                    shrinkA=0, shrinkB=0))
    mid = (0.5 * (p[0] + q[0]) + side[0], 0.5 * (p[1] + q[1]) + side[1])
    ax.text(*mid, label, color=ARROW, fontsize=10, ha=text.pop("ha", "center"), va=text.pop("va", "center"),
            bbox=dict(fc="white", ec="none", pad=0.8, alpha=0.85), **text)


def _draw_cell(ax, L, H, b, slits, window) -> None:
    """Neighbouring cells light, the cell itself dark, slits white, cell outline dashed."""
    x0, y0, x1, y1 = window
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=NEIGHBOUR, lw=0))
    ax.add_patch(Rectangle((0, 0), L, H, color=PLASTIC, lw=0))
    for s in slits:
        outline = LineString([(s.x0, s.y0), (s.x1, s.y1)]).buffer(b / 2, quad_segs=32)
        ax.add_patch(Polygon(np.asarray(outline.exterior.coords), closed=True, fc=VOID, ec=EDGE, lw=0.6))
    ax.add_patch(Rectangle((0, 0), L, H, fill=False, ec="k", lw=1.0, ls="--"))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")


MESH_COLOURS = {"plastic": "#b8c7d9", "void (elastomer only)": "#f6c8a8"}


def _draw_mesh(ax, sm, window, images=False) -> None:
    """Triangles, plastic and void in two colours; with ``images`` also the periodic copies around."""
    m = sm.mesh
    colours = np.where(sm.plastic, 1.0, 0.0)
    cmap = matplotlib.colors.ListedColormap(list(MESH_COLOURS.values())[::-1])
    shifts = [(i * sm.width, j * sm.height) for i in (-1, 0, 1) for j in (-1, 0, 1)] if images else [(0.0, 0.0)]
    x0, y0, x1, y1 = window
    for dx, dy in shifts:
        x, y = m.p[0] + dx, m.p[1] + dy
        xt, yt = x[m.t], y[m.t]
        seen = (xt > x0 - 1).any(0) & (xt < x1 + 1).any(0) & (yt > y0 - 1).any(0) & (yt < y1 + 1).any(0)
        if seen.any():
            t = m.t[:, seen].T
            ax.tripcolor(x, y, t, facecolors=colours[seen], cmap=cmap, vmin=0.0, vmax=1.0, edgecolors="none")
            ax.triplot(x, y, t, color="0.2", lw=0.25 if images else 0.12)
    if images:
        ax.add_patch(Rectangle((0, 0), sm.width, sm.height, fill=False, ec="k", lw=1.0, ls="--"))
    ax.set_xlim(window[0], window[2])
    ax.set_ylim(window[1], window[3])
    ax.set_aspect("equal")


def plot_geometry(L, H, delta1, delta2, b, sm: SheetMesh):
    """The cell ``(L, H, delta1, delta2, b)`` (mm) with its dimensions, and its mesh ``sm``
    (:func:`kirigami.geometry.mesh.mesh_sheet` of that cell)."""
    # the cell and its eight neighbours, shifted so the middle cell is [0, L] x [0, H]
    tiles = Sheet(L=L, b=b, delta2=delta2, H=np.full(3, H), delta1=np.full((3, 3), delta1))
    slits = [s.shifted(-L, -H) for s in sheet_slits(tiles, periodic_y=False)]
    r = b / 2

    # zoom windows: delta1 between the right tip of the middle horizontal slit and the vertical slit on
    # x = L; delta2 between the upper tip of the vertical slit on x = L/2 and the horizontal slit above it
    z = max(1.5, 2.0 * delta1 + 4 * b)
    w1 = (L - r - delta1 - 0.6 * z, H / 2 - 0.45 * z, L - r - delta1 + 0.6 * z, H / 2 + 0.45 * z)
    z2 = max(1.5, 2.0 * delta2 + 4 * b)
    w2 = (L / 2 - 0.6 * z2, H / 2 - 0.6 * z2, L / 2 + 0.6 * z2, H / 2 + 0.3 * z2)
    pad = 0.18 * L
    big = (-pad, -pad, L + pad, H + pad)

    fig = plt.figure(figsize=(13.0, 7.0))
    gs = fig.add_gridspec(2, 4, width_ratios=[1.25, 1.0, 1.25, 1.0])
    ax_cell, ax_z1, ax_z2 = fig.add_subplot(gs[:, 0]), fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, 1])
    ax_mesh, ax_m1, ax_m2 = fig.add_subplot(gs[:, 2]), fig.add_subplot(gs[0, 3]), fig.add_subplot(gs[1, 3])

    _draw_cell(ax_cell, L, H, b, slits, big)
    _dimension(ax_cell, (0, -0.55 * pad), (L, -0.55 * pad), f"L = {L:g} mm")
    _dimension(ax_cell, (-0.55 * pad, 0), (-0.55 * pad, H), f"H = {H:g} mm", rotation=90)
    for w, name in ((w1, "(b) $\\delta_1$"), (w2, "(c) $\\delta_2$")):
        ax_cell.add_patch(Rectangle(w[:2], w[2] - w[0], w[3] - w[1], fill=False, ec=ARROW, lw=1.0))
        ax_cell.text(w[0], w[3], name, color=ARROW, fontsize=9, va="bottom", ha="left",
                     bbox=dict(fc="white", ec="none", pad=0.5, alpha=0.85))
    ax_cell.set_title(f"(a) unit cell, H/L = {H / L:.3g}, $\\delta_1$/L = {delta1 / L:.3g}, "
                      f"$\\delta_2$/L = {delta2 / L:.3g}", fontsize=10)
    ax_cell.set_xlabel("x, circumferential (mm)")
    ax_cell.set_ylabel("y, axial (mm)")

    # (b) delta1: from the tip apex of the horizontal slit to the side of the vertical slit on x = L
    _draw_cell(ax_z1, L, H, b, slits, w1)
    tip = L - r - delta1
    _dimension(ax_z1, (tip, H / 2), (L - r, H / 2), r"$\delta_1$" + f" = {delta1:g} mm",
               side=(0, -0.06 * z), va="top")
    ax_z1.set_title(r"(b) hinge $\delta_1$: tip of a horizontal slit", fontsize=10)

    # (c) delta2: from the upper tip apex of the lower vertical slit to the horizontal slit's lower side
    _draw_cell(ax_z2, L, H, b, slits, w2)
    tip2 = H / 2 - r - delta2
    _dimension(ax_z2, (L / 2, tip2), (L / 2, H / 2 - r), r"$\delta_2$" + f" = {delta2:g} mm",
               side=(0.05 * z2, 0), ha="left")
    xb = L / 2 - 0.3 * z2
    _dimension(ax_z2, (xb, H / 2 - r), (xb, H / 2 + r), f"b = {b:g} mm", side=(0, r + 0.03 * z2),
               va="bottom")
    ax_z2.set_title(r"(c) hinge $\delta_2$: tip of a vertical slit", fontsize=10)

    _draw_mesh(ax_mesh, sm, (0, 0, L, H))
    ax_mesh.set_title(f"(d) mesh: {np.count_nonzero(sm.plastic)} plastic + "
                      f"{np.count_nonzero(~sm.plastic)} void triangles", fontsize=10)
    ax_mesh.legend(handles=[Patch(fc=c, ec="0.2", label=k) for k, c in MESH_COLOURS.items()],
                   loc="upper center", bbox_to_anchor=(0.5, -0.01), ncol=2, fontsize=8, frameon=False)
    ax_mesh.set_xticks([])
    ax_mesh.set_yticks([])
    for ax, w, name in ((ax_m1, w1, "(e) mesh at (b)"), (ax_m2, w2, "(f) mesh at (c)")):
        _draw_mesh(ax, sm, w, images=True)
        ax.set_title(name, fontsize=10)
    for ax in (ax_z1, ax_z2, ax_m1, ax_m2):
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    return fig
