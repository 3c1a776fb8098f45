"""3D renders of the designs (pyvista, off-screen): the deflated cylinder with its cuts and the inflated balloon.

One picture per design, ``render_<name>.png``, at a common scale: on the left
the kirigami sheet rolled into its cylinder (radius ``R = W / 2 pi``, ``W`` the
sheet's width) with every slit of the cut file drawn on it; on the right the
predicted inflated shape (``shape.vtp``), coloured by the hoop stretch
``lam_phi = r / R`` where it varies, with the design's target as dark lines
drawn over the scene (a profile's two meridians in the view plane, a path's
centre line) and, for a bending balloon, its predicted centre line (orange).

The slits are read back from the design's ``cut_pattern.svg``
(:func:`kirigami.geometry.cut_file.read_cut_file`) (the file a
laser cutter gets, so what is drawn is what is cut, removed regions included):
each slit path becomes its centre segment (along the principal axis of its
outline's points, midway across them), subdivided and wrapped on the cylinder,
``(x, y) -> (R cos(2 pi (x - L/2) / W), R sin(...), y)``: the centre of
column 0 at angle 0, as the balloon frames (:mod:`kirigami.design.balloons`) and the
path designs (stiff column 0 bends towards ``+x``) have it.

No display is needed: on Linux without ``DISPLAY`` the VTK wheel's EGL
render window is chosen (Mesa's software ``llvmpipe`` renders through
``libEGL``; Debian packages ``libegl1 libegl-mesa0 libgl1-mesa-dri``), before
any window is made.  No X server, no ``xvfb``.
"""

from __future__ import annotations

import os
import sys

import numpy as np

if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import pyvista as pv  # noqa: E402
import vtk  # noqa: E402

from kirigami.design.shapes import revolution_surface  # noqa: E402

WINDOW = (2400, 1500)             # pixels of the PNG
BACKGROUND = "white"
SHEET_COLOUR = "#e9e4d4"          # the polyester sheet
CUT_COLOUR = "#b2182b"            # slits
REMOVED_COLOUR = "#2166ac"        # removed cells / strips
TARGET_COLOUR = "#1a1a1a"         # the target, drawn over the scene
CENTRE_COLOUR = "#e6550d"         # a bending balloon's predicted centre line
CMAP = "viridis"
BALLOON_COLOUR = "#6baed6"        # an inflated shape of one hoop stretch


class RenderError(ValueError):
    """A file the render cannot use; the message names it."""


# --------------------------------------------------------------------------- the cut file on the cylinder


def wrap(xy, W: float, L: float, radius: float) -> np.ndarray:
    """Sheet points ``(..., 2)`` onto the cylinder of ``radius``: the centre of column 0 at angle 0."""
    xy = np.asarray(xy, float)
    a = 2.0 * np.pi * (xy[..., 0] - L / 2.0) / W
    return np.stack([radius * np.cos(a), radius * np.sin(a), xy[..., 1]], axis=-1)


def _polylines(chains: list[np.ndarray]) -> pv.PolyData:
    pts = np.concatenate(chains)
    lines, k = [], 0
    for c in chains:
        lines += [len(c), *range(k, k + len(c))]
        k += len(c)
    return pv.PolyData(pts, lines=np.asarray(lines))


def cut_lines(cut: dict, L: float, radius: float, pieces: int = 8) -> pv.PolyData | None:
    """The slits as polylines on the cylinder, each segment cut into ``pieces`` so it follows the curvature."""
    if not len(cut["slits"]):
        return None
    s = np.linspace(0.0, 1.0, pieces + 1)[None, :, None]
    a, b = cut["slits"][:, None, 0], cut["slits"][:, None, 1]
    chains = wrap(a + s * (b - a), cut["width"], L, radius)
    return _polylines(list(chains))


def removed_lines(cut: dict, L: float, radius: float) -> pv.PolyData | None:
    if not cut["removed"]:
        return None
    chains = []
    for poly in cut["removed"]:
        closed = np.vstack([poly, poly[:1]])
        seg = [np.linspace(closed[k], closed[k + 1], 9)[:-1] for k in range(len(closed) - 1)]
        chains.append(wrap(np.vstack(seg + [closed[-1:]]), cut["width"], L, radius))
    return _polylines(chains)


# --------------------------------------------------------------------------- the picture


def _overlay(plotter: pv.Plotter):
    """A renderer drawn over the scene with the same camera: lines there stay visible inside the balloon."""
    top = vtk.vtkRenderer()
    top.SetLayer(1)
    top.SetActiveCamera(plotter.renderer.GetActiveCamera())
    top.InteractiveOff()
    plotter.ren_win.SetNumberOfLayers(2)
    plotter.ren_win.AddRenderer(top)
    return top


def _line_actor(points, colour: str, width: float):
    actor = pv.Actor(mapper=pv.DataSetMapper(pv.lines_from_points(np.asarray(points, float))))
    actor.prop.color = colour
    actor.prop.line_width = width
    actor.prop.lighting = False
    return actor


def _target_lines(target) -> list[np.ndarray]:
    """The target as lines in the view plane ``y = 0``: a profile's two meridians ``x = +-r(z)``, a path's line."""
    pts = np.asarray(target.points, float)
    zero = np.zeros(len(pts))
    if target.kind == "axisymmetric":
        return [np.column_stack([s * pts[:, 0], zero, pts[:, 1]]) for s in (1, -1)]
    return [np.column_stack([pts[:, 0], zero, pts[:, 1]])]


def _add_lights(p: pv.Plotter) -> None:
    p.set_background(BACKGROUND)
    p.add_light(pv.Light(position=(-1.0, -2.0, 2.5), intensity=0.75, light_type="camera light"))
    p.add_light(pv.Light(position=(2.0, -1.0, 0.5), intensity=0.35, light_type="camera light"))
    p.add_light(pv.Light(intensity=0.25, light_type="headlight"))


def _add_cylinder(p: pv.Plotter, cut: dict, L: float, R: float, x0: float) -> None:
    """The deflated sheet rolled into its cylinder of radius ``R`` at ``x = x0``, its cuts drawn on it."""
    cyl = revolution_surface(np.array([R, R]), np.array([0.0, cut["height"]]), 144)
    p.add_mesh(cyl.translate((x0, 0, 0)), color=SHEET_COLOUR, smooth_shading=True, specular=0.2, ambient=0.25)
    cuts = cut_lines(cut, L, R * 1.004)
    if cuts is not None:
        p.add_mesh(cuts.translate((x0, 0, 0)), color=CUT_COLOUR, line_width=2.5)
    rem = removed_lines(cut, L, R * 1.006)
    if rem is not None:
        p.add_mesh(rem.translate((x0, 0, 0)), color=REMOVED_COLOUR, line_width=3.5)


def _add_balloon(p: pv.Plotter, shape: pv.PolyData, R: float) -> None:
    """The inflated shape, coloured by ``lam_phi = r / R`` where it varies, one colour otherwise."""
    lam = shape.point_data["radius"] / R if "radius" in shape.point_data else None
    surf = {"smooth_shading": True, "specular": 0.35, "specular_power": 25, "ambient": 0.2, "diffuse": 0.85}
    if lam is not None and np.ptp(lam) > 0.01:
        shape.point_data["lam_phi"] = lam
        p.add_mesh(shape, scalars="lam_phi", cmap=CMAP, clim=[1.0, max(1.05, float(lam.max()))], **surf,
                   scalar_bar_args={"title": "hoop stretch r/R", "vertical": True, "position_x": 0.9,
                                    "position_y": 0.25, "height": 0.5, "width": 0.035, "title_font_size": 28,
                                    "label_font_size": 24, "fmt": "%.2f", "color": "black"})
    else:  # one hoop stretch: one colour
        p.add_mesh(shape, color=BALLOON_COLOUR, **surf)


def _add_overlay(p: pv.Plotter, target, centre_line) -> None:
    top = _overlay(p)
    for t in (target if isinstance(target, (list, tuple)) else [target] if target is not None else []):
        for line in _target_lines(t):
            top.AddActor(_line_actor(line, TARGET_COLOUR, 5.0))
    if centre_line is not None:
        top.AddActor(_line_actor(centre_line, CENTRE_COLOUR, 3.0))


def _add_labels(p: pv.Plotter, x0: float, R: float, lo, hi, size: float) -> None:
    """A vertical 50 mm bar left of the cylinder; labels under the two."""
    xb = x0 - 1.35 * R
    p.add_mesh(pv.Tube(pointa=(xb, 0, 0), pointb=(xb, 0, 50.0), radius=0.004 * size), color="black")
    below = -0.06 * size
    labels = [[xb - 0.01 * size, 0, 25.0], [x0, 0, below], [(lo[0] + hi[0]) / 2, 0, min(lo[2], 0.0) + below]]
    texts = ["50 mm  ", "deflated, cut pattern", "inflated (predicted)"]
    for k, (xyz, text) in enumerate(zip(labels, texts)):  # one label mapper each: no overlap culling
        p.add_point_labels([xyz], [text], font_size=30 if k == 0 else 32, shape=None, show_points=False,
                           text_color="black", always_visible=True,
                           justification_horizontal="right" if k == 0 else "center")
    # the labels' anchors in the camera's bounds (an invisible point cloud)
    p.add_mesh(pv.PolyData(np.array(labels, float)), opacity=0.0, point_size=1)


def _add_title(p: pv.Plotter, title: str, target, centre_line) -> None:
    if target is not None:
        title += ("; " if title else "") + "target: dark lines"
    if centre_line is not None:
        title += ("; " if title else "") + "predicted centre line: orange"
    if title:
        p.add_text(title, position="upper_left", font_size=14, color="black")


def set_view(p: pv.Plotter, margin: float) -> None:
    """The renders' view: from ``-y`` (the ``x-z`` plane), 10 deg above and 12 deg round, parallel
    projection, the scene's bounds filling the window but for ``margin``."""
    p.camera_position = "xz"
    p.camera.elevation = 10.0
    p.camera.azimuth = -12.0
    p.enable_parallel_projection()
    p.reset_camera()
    p.camera.parallel_scale *= margin


def render_design(shape: pv.PolyData, cut: dict, L: float, target=None, centre_line=None, title: str = "",
                  window=WINDOW) -> np.ndarray:
    """The picture of the deflated cylinder with its cuts beside the inflated ``shape``, as an image array.

    ``cut``: the cut file read back (:func:`kirigami.geometry.cut_file.read_cut_file`); ``target``: a
    :class:`kirigami.inputs.targets.Target` (or a list of them) drawn as dark lines over the scene (a
    profile's meridians, a path's line); ``centre_line``: ``(m, 3)`` points of the predicted centre line,
    drawn over the scene too.
    """
    if shape.n_points == 0:
        raise RenderError("the shape to render is empty")
    R = cut["width"] / (2.0 * np.pi)
    lo, hi = np.asarray(shape.bounds[0::2]), np.asarray(shape.bounds[1::2])
    x0 = lo[0] - 1.6 * R  # the cylinder's axis, left of the balloon
    size = max(cut["height"], hi[2] - min(lo[2], 0.0), hi[0] - x0 + R)
    p = pv.Plotter(off_screen=True, window_size=list(window), lighting="none")
    _add_lights(p)
    _add_cylinder(p, cut, L, R, x0)
    _add_balloon(p, shape, R)
    _add_overlay(p, target, centre_line)
    _add_labels(p, x0, R, lo, hi, size)
    _add_title(p, title, target, centre_line)
    p.enable_anti_aliasing("ssaa")
    set_view(p, 1.08)
    img = p.screenshot(return_img=True)
    p.close()
    return img


def centre_line_of(rows) -> np.ndarray | None:
    """The predicted centre line ``(0, 0, 0), (x^i, y^i, z^i)...`` of a design table with ``x_mm, z_mm``;
    None for a table without them or a straight line along ``z``."""
    if rows is None or not {"x_mm", "z_mm"} <= set(rows.columns):
        return None
    y = rows["y_mm"].to_numpy() if "y_mm" in rows.columns else np.zeros(len(rows))
    centre = np.vstack([[0, 0, 0], np.column_stack([rows["x_mm"], y, rows["z_mm"]])])
    if np.ptp(centre[:, 0]) < 1e-9 and np.ptp(centre[:, 1]) < 1e-9:
        return None
    return centre


def render_title(name: str, summary: dict) -> str:
    """``name (figure): rows x cells, P`` from a design's summary (what it has of them)."""
    label = summary.get("figure") or ""
    return f"{name}" + (f" ({label})" if label else "") + (
        f": {summary['n_rows']} rows x {summary['n_phi']} cells, P = {summary['P_kPa']:.3g} kPa"
        if "n_rows" in summary else "")


def nonblank_fraction(img, background=(255, 255, 255), tol: int = 8) -> float:
    """Fraction of pixels that differ from ``background`` by more than ``tol`` in some channel."""
    a = np.asarray(img)[..., :3].astype(int)
    return float((np.abs(a - np.asarray(background)).max(axis=-1) > tol).mean())
