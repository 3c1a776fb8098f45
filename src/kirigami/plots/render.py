"""3D renders of the designs (pyvista, off-screen): the deflated cylinder with its cuts and the inflated balloon.

One picture per design, ``render_<name>.png``, at a common scale: on the left
the kirigami sheet rolled into its cylinder (radius ``R = W / 2 pi``, ``W`` the
sheet's width) with every slit of the cut file drawn on it; on the right the
predicted inflated shape (``shape.vtp``), coloured by the hoop stretch
``lam_phi = r / R`` where it varies, with the design's target as dark lines
drawn over the scene (a profile's two meridians in the view plane, a path's
centre line) and, for a bending balloon, its predicted centre line (orange).

The slits are read back from the design's ``cut_pattern.svg`` (the file a
laser cutter gets, so what is drawn is what is cut, removed regions included):
each slit path becomes its centre segment (along the principal axis of its
outline's points, midway across them), subdivided and wrapped on the cylinder,
``(x, y) -> (R cos(2 pi (x - L/2) / W), R sin(...), y)``: the centre of
column 0 at angle 0, as the balloon frames (:mod:`kirigami.balloon`) and the
path designs (stiff column 0 bends towards ``+x``) have it.

No display is needed: on Linux without ``DISPLAY`` the VTK wheel's EGL
render window is chosen (Mesa's software ``llvmpipe`` renders through
``libEGL``; Debian packages ``libegl1 libegl-mesa0 libgl1-mesa-dri``), before
any window is made.  No X server, no ``xvfb``.
"""

from __future__ import annotations

import os
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

import pyvista as pv  # noqa: E402

from kirigami.files import atomic_path  # noqa: E402
from kirigami.inputs.targets import load_design_target  # noqa: E402

SVG_NS = "{http://www.w3.org/2000/svg}"
WINDOW = (2400, 1500)             # pixels of the PNG
BACKGROUND = "white"
SHEET_COLOUR = "#e9e4d4"          # the polyester sheet
CUT_COLOUR = "#b2182b"            # slits
REMOVED_COLOUR = "#2166ac"        # removed cells / strips
TARGET_COLOUR = "#1a1a1a"         # the target, drawn over the scene
CENTRE_COLOUR = "#e6550d"         # a bending balloon's predicted centre line
CMAP = "viridis"
BALLOON_COLOUR = "#6baed6"        # an inflated shape of one hoop stretch
_NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


class RenderError(ValueError):
    """A file the render cannot use; the message names it."""


# --------------------------------------------------------------------------- the cut file, back on the cylinder


def _path_points(d: str) -> np.ndarray:
    """The end points of every command of an SVG path of ``M, L, A, Z`` (absolute), ``(k, 2)``."""
    pts = []
    for cmd, args in re.findall(r"([MLAZmlaz])([^MLAZmlaz]*)", d):
        v = [float(s) for s in _NUM.findall(args)]
        if cmd in "ML":
            pts += [(v[i], v[i + 1]) for i in range(0, len(v) - 1, 2)]
        elif cmd == "A":
            pts += [(v[i + 5], v[i + 6]) for i in range(0, len(v) - 6, 7)]
        elif cmd in "mla":
            raise RenderError(f"relative SVG command {cmd!r}: the cut files are written with absolute ones")
    return np.asarray(pts, dtype=float).reshape(-1, 2)


def read_cut_file(path) -> dict:
    """Sheet size and cuts of a ``cut_pattern.svg`` in sheet coordinates (mm, ``y`` up from the bottom).

    Returns ``{"width", "height", "slits": (n, 2, 2) centre segments, "removed": [polygons (k, 2)]}``.
    """
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise RenderError(f"cut file {path}: {e}") from None
    box = [float(v) for v in root.get("viewBox", "").split()]
    if len(box) != 4:
        raise RenderError(f"cut file {path} has no viewBox (the sheet's size in mm)")
    W, Ht = box[2], box[3]
    slits, removed = [], []
    for el in root.iter(f"{SVG_NS}path"):
        cls = el.get("class", "")
        if cls not in ("slit", "removed"):
            continue
        pts = _path_points(el.get("d", ""))
        if len(pts) < 2:
            continue
        pts = np.column_stack([pts[:, 0], Ht - pts[:, 1]])
        if cls == "removed":
            removed.append(pts)
            continue
        pts = np.unique(np.round(pts, 6), axis=0)  # a closed path repeats its first point
        c = pts.mean(axis=0)
        axis = np.linalg.svd(pts - c, full_matrices=False)[2][0]
        normal = np.array([-axis[1], axis[0]])
        s, t = (pts - c) @ axis, (pts - c) @ normal
        c = c + 0.5 * (t.min() + t.max()) * normal  # the middle of the outline across the slit
        slits.append(np.clip([c + s.min() * axis, c + s.max() * axis], 0.0, [W, Ht]))
    return {"width": W, "height": Ht, "slits": np.asarray(slits, float).reshape(-1, 2, 2), "removed": removed}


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
    import vtk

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


def render_design(shape_path, cut_path, png_path, L: float, target=None, centre_line=None, title: str = "",
                  window=WINDOW) -> np.ndarray:
    """Render the deflated cylinder with its cuts beside the inflated ``shape``; write ``png_path``.

    ``target``: a :class:`kirigami.targets.Target` (or a list of them) drawn as dark lines over the
    scene (a profile's meridians, a path's line); ``centre_line``: ``(m, 3)`` points of the predicted
    centre line, drawn over the scene too.  Returns the image array.
    """
    from kirigami.design.shapes import revolution_surface

    shape = pv.read(str(shape_path))
    if shape.n_points == 0:
        raise RenderError(f"shape {shape_path} is empty")
    cut = read_cut_file(cut_path)
    W, Ht = cut["width"], cut["height"]
    R = W / (2.0 * np.pi)
    lo, hi = np.asarray(shape.bounds[0::2]), np.asarray(shape.bounds[1::2])
    x0 = lo[0] - 1.6 * R  # the cylinder's axis, left of the balloon
    size = max(Ht, hi[2] - min(lo[2], 0.0), hi[0] - x0 + R)

    p = pv.Plotter(off_screen=True, window_size=list(window), lighting="none")
    p.set_background(BACKGROUND)
    p.add_light(pv.Light(position=(-1.0, -2.0, 2.5), intensity=0.75, light_type="camera light"))
    p.add_light(pv.Light(position=(2.0, -1.0, 0.5), intensity=0.35, light_type="camera light"))
    p.add_light(pv.Light(intensity=0.25, light_type="headlight"))

    cyl = revolution_surface(np.array([R, R]), np.array([0.0, Ht]), 144)
    p.add_mesh(cyl.translate((x0, 0, 0)), color=SHEET_COLOUR, smooth_shading=True, specular=0.2, ambient=0.25)
    cuts = cut_lines(cut, L, R * 1.004)
    if cuts is not None:
        p.add_mesh(cuts.translate((x0, 0, 0)), color=CUT_COLOUR, line_width=2.5)
    rem = removed_lines(cut, L, R * 1.006)
    if rem is not None:
        p.add_mesh(rem.translate((x0, 0, 0)), color=REMOVED_COLOUR, line_width=3.5)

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

    top = _overlay(p)
    for t in (target if isinstance(target, (list, tuple)) else [target] if target is not None else []):
        for line in _target_lines(t):
            top.AddActor(_line_actor(line, TARGET_COLOUR, 5.0))
    if centre_line is not None:
        top.AddActor(_line_actor(centre_line, CENTRE_COLOUR, 3.0))

    # a vertical 50 mm bar left of the cylinder; labels under the two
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
    if target is not None:
        title += ("; " if title else "") + "target: dark lines"
    if centre_line is not None:
        title += ("; " if title else "") + "predicted centre line: orange"
    if title:
        p.add_text(title, position="upper_left", font_size=14, color="black")

    p.enable_anti_aliasing("ssaa")
    p.camera_position = "xz"
    p.camera.elevation = 10.0
    p.camera.azimuth = -12.0
    p.enable_parallel_projection()
    p.reset_camera()
    p.camera.parallel_scale *= 1.08
    img = p.screenshot(return_img=True)
    with atomic_path(png_path) as tmp:
        from PIL import Image

        Image.fromarray(img).save(tmp, format="png", dpi=(300, 300))
    p.close()
    return img


def nonblank_fraction(img, background=(255, 255, 255), tol: int = 8) -> float:
    """Fraction of pixels that differ from ``background`` by more than ``tol`` in some channel."""
    a = np.asarray(img)[..., :3].astype(int)
    return float((np.abs(a - np.asarray(background)).max(axis=-1) > tol).mean())


def render_named(name: str, design_dir, png_path, L: float) -> np.ndarray:
    """Render the design in ``design_dir`` (``shape.vtp``, ``cut_pattern.svg``, ``summary.json``, and
    ``design.csv`` for a centre line), its target taken from the summary when it names one."""
    import json

    design_dir = Path(design_dir)
    summ = {}
    if (design_dir / "summary.json").is_file():
        summ = json.loads((design_dir / "summary.json").read_text())
    tpath = (summ.get("target") or {}).get("path")
    target = load_design_target(tpath, summ.get("kind", "")) if tpath and Path(tpath).is_file() else None
    centre = None
    rows_csv = design_dir / "design.csv"
    if rows_csv.is_file():
        import pandas as pd

        rows = pd.read_csv(rows_csv)
        if {"x_mm", "z_mm"} <= set(rows.columns):
            y = rows["y_mm"].to_numpy() if "y_mm" in rows.columns else np.zeros(len(rows))
            centre = np.vstack([[0, 0, 0], np.column_stack([rows["x_mm"], y, rows["z_mm"]])])
            if np.ptp(centre[:, 0]) < 1e-9 and np.ptp(centre[:, 1]) < 1e-9:
                centre = None
    label = summ.get("figure") or ""
    title = f"{name}" + (f" ({label})" if label else "") + (
        f": {summ['n_rows']} rows x {summ['n_phi']} cells, P = {summ['P_kPa']:.3g} kPa" if "n_rows" in summ else "")
    return render_design(design_dir / "shape.vtp", design_dir / "cut_pattern.svg", png_path, L, target, centre, title)
