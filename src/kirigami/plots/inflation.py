"""A design along its inflation: the figure of its shapes at several pressures, and the frames of its movie.

* :func:`plot_inflation`: left, the profiles (an axisymmetric design's ``+-r(z)``) or centre lines (a path's,
  a balloon's ``x-z``, and ``y-z`` dashed where it leaves the plane) at the pressures asked for, coloured
  from the deflated cylinder (light) to the design pressure (dark), with the target at the design pressure
  (wide, grey, under the lines); right, the height, the largest radius and (centre lines) the tip's angle at every
  recorded pressure.
* :func:`movie_frames`: the rendered balloon at each pressure of the movie (pyvista, off-screen, as
  :mod:`kirigami.plots.render`: the same colour map of the hoop stretch ``r/R``, view and parallel
  projection), one camera and one colour range for every frame so that the frames compare; the first
  frame, the deflated cylinder, carries the cuts of the sheet.

It reads nothing and saves nothing.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pyvista as pv  # noqa: E402

from kirigami.plots import render as fig_render  # noqa: E402  (first: it chooses the off-screen window)

#: the colour map of the pressures in the figure (light: low pressure)
PRESSURE_CMAP = "viridis_r"


# --------------------------------------------------------------------------- the figure


def _target_lines(target) -> list[tuple[np.ndarray, np.ndarray]]:
    """``(x, z)`` lines of the target in the view plane: a profile's ``+-r``, a path's centre line."""
    out = []
    for t in (target if isinstance(target, (list, tuple)) else [target] if target is not None else []):
        pts = np.asarray(t.points, float)
        out += [(s * pts[:, 0], pts[:, 1]) for s in ((1, -1) if t.kind == "axisymmetric" else (1,))]
    return out


def _draw_shapes(ax, lines: pd.DataFrame, fractions, target) -> None:
    cmap = plt.get_cmap(PRESSURE_CMAP)
    side = "y-z view (dashed)"
    for f in fractions:
        at = lines[np.isclose(lines["load_fraction"], f, rtol=0, atol=1e-9)]
        if at.empty:
            continue
        colour, P = cmap(0.15 + 0.85 * f), float(at["P_kPa"].iloc[0])
        label = "deflated" if f == 0 else f"{P:.3g} kPa"
        prof = at[at["line"] == "profile"]
        if len(prof):
            ax.plot(prof["x_mm"], prof["z_mm"], color=colour, lw=1.6, label=label)
            ax.plot(-prof["x_mm"], prof["z_mm"], color=colour, lw=1.6)
            label = None
        cl = at[at["line"] == "centre_line"]
        if len(cl):
            ax.plot(cl["x_mm"], cl["z_mm"], color=colour, lw=1.6, label=label)
            if np.ptp(cl["y_mm"]) > 1e-6:
                ax.plot(cl["y_mm"], cl["z_mm"], color=colour, lw=1.0, ls="--", label=side)
                side = None
    for k, (x, z) in enumerate(_target_lines(target)):
        ax.plot(x, z, color="0.6", lw=3.5, alpha=0.6, zorder=1, label="target (at the design P)" if k == 0 else None)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x, r (mm)")
    ax.set_ylabel("z (mm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def _draw_measures(axes, record: dict) -> None:
    done = [{**record["deflated"], "evaluated": True}] + [p for p in record["pressures"] if p.get("evaluated")]
    P = np.array([p["P_kPa"] for p in done])
    keys = [("height_mm", "height (mm)"), ("r_max_mm", "largest radius (mm)"), ("tip_angle_deg", "tip angle (deg)")]
    for ax, (key, label) in zip(axes, keys):
        if not done or key not in done[0]["measures"]:
            ax.set_visible(False)
            continue
        ax.plot(P, [p["measures"][key] for p in done], "o-", color="C0", ms=3.5, lw=1.2)  # from the deflated state
        ax.axvline(record["design_P_kPa"], color="0.5", lw=0.8, ls=":")
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=7)
    axes[-1].set_xlabel("P (kPa)")


def plot_inflation(name: str, lines: pd.DataFrame, record: dict, target=None, fractions=(0.0, 0.5, 1.0)) -> plt.Figure:
    """The shapes of design ``name`` at ``fractions`` of its pressure and its measures along the load path.

    ``lines``: the drawn lines of every evaluated pressure (``inflation_lines.csv``: ``load_fraction``,
    ``P_kPa``, ``line`` = ``profile`` | ``centre_line``, ``x_mm``, ``y_mm``, ``z_mm``); ``record``: the
    design's ``inflation.json``; ``target``: drawn at the design pressure (a :class:`Target` or a list).
    """
    fig = plt.figure(figsize=(8.6, 5.2), constrained_layout=True)
    grid = fig.add_gridspec(3, 2, width_ratios=[1.5, 1.0])
    _draw_shapes(fig.add_subplot(grid[:, 0]), lines, fractions, target)
    axes = [fig.add_subplot(grid[k, 1]) for k in range(3)]
    _draw_measures(axes, record)
    skipped = [p for p in record["pressures"] if not p.get("evaluated")]
    title = (f"{name} along its inflation: rows of design.csv, strains from the load-path tables "
             f"(design P = {record['design_P_kPa']:.3g} kPa, R = {record['R_mm']:.4g} mm)")
    if skipped:
        where = ", ".join(f"{p['P_kPa']:.3g}" for p in skipped)
        title += f"\nnot evaluated at {where} kPa: {skipped[0]['reason']}"
    fig.suptitle(title, fontsize=9)
    return fig


# --------------------------------------------------------------------------- the movie


def _union_bounds(shapes: list[pv.PolyData]) -> np.ndarray:
    b = np.array([s.bounds for s in shapes if s is not None and s.n_points])
    return np.r_[b[:, 0::2].min(axis=0), b[:, 1::2].max(axis=0)]


def _box_points(bounds: np.ndarray) -> pv.PolyData:
    lo, hi = bounds[:3], bounds[3:]
    return pv.PolyData(np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]))


def _frame_scene(p: pv.Plotter, shape: pv.PolyData | None, R: float, clim, cuts) -> None:
    """Put the frame's balloon (coloured by ``r/R``) and, on the deflated frame, the cuts into the plotter."""
    for actor in ("balloon", "cuts", "removed"):
        p.remove_actor(actor)
    if shape is None:
        return
    shape = shape.copy()
    shape.point_data["lam_phi"] = shape.point_data["radius"] / R
    p.add_mesh(shape, scalars="lam_phi", cmap=fig_render.CMAP, clim=clim, smooth_shading=True, specular=0.3,
               name="balloon", scalar_bar_args={"title": "r/R", "vertical": True, "position_x": 0.86,
                                                "position_y": 0.2, "height": 0.6, "width": 0.05,
                                                "title_font_size": 12, "label_font_size": 10, "fmt": "%.2f",
                                                "color": "black"})
    for key, colour in (("cuts", fig_render.CUT_COLOUR), ("removed", fig_render.REMOVED_COLOUR)):
        if cuts is not None and cuts.get(key) is not None:
            p.add_mesh(cuts[key], color=colour, line_width=1.5, name=key)


def movie_frames(shapes: list[pv.PolyData | None], captions: list[str], R: float, cut: dict | None = None,
                 L: float = 12.0, size=(480, 360)) -> list[np.ndarray]:
    """The image of each of ``shapes`` (None: a pressure with no shape, only its caption), one camera and one
    colour range (``r/R`` from 1 to the largest of any frame) for all; ``cut``: the cut file read back
    (:func:`kirigami.geometry.cut_file.read_cut_file`), drawn on the first frame (the deflated cylinder)."""
    if not any(s is not None and s.n_points for s in shapes):
        raise fig_render.RenderError("no frame of the movie has a shape to draw")
    lam_max = max(float(np.max(s.point_data["radius"])) / R for s in shapes if s is not None and s.n_points)
    clim = [1.0, max(1.05, lam_max)]
    cuts = None
    if cut is not None:
        cuts = {"cuts": fig_render.cut_lines(cut, L, R * 1.004), "removed": fig_render.removed_lines(cut, L, R * 1.006)}
    p = pv.Plotter(off_screen=True, window_size=list(size))
    p.set_background(fig_render.BACKGROUND)
    p.add_mesh(_box_points(_union_bounds(shapes)), opacity=0.0, point_size=1, name="extent")
    fig_render.set_view(p, 1.1)
    images = []
    for k, (shape, caption) in enumerate(zip(shapes, captions)):
        _frame_scene(p, shape, R, clim, cuts if k == 0 else None)
        p.add_text(caption, position="upper_left", font_size=9, color="black", name="caption")
        p.render()
        images.append(np.asarray(p.screenshot(return_img=True))[..., :3].copy())
    p.close()
    return images
