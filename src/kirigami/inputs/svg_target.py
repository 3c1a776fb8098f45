"""Drawn targets: a path of an SVG drawing (Inkscape, Illustrator, a CAD export) as a target polyline in mm.

The drawing is read with ``svgpathtools`` (absolute and relative commands, lines, quadratic and cubic
Béziers, elliptical arcs; ``<line>``, ``<polyline>``, ``<rect>`` ... too; group and element transforms
applied).  The SVG's ``y`` points down the page, the target's ``z`` up: ``z = (y_base - y) s`` with
``y_base`` the drawn outline's lowest point (the balloon's base) and ``s`` the scale in mm per user
unit, from the document's ``width`` and ``viewBox`` (``width="120mm" viewBox="0 0 120 200"``:
1 mm per unit) or given (``scale``).

* ``axisymmetric``: one half of the silhouette, the side from base to top.  The axis is a vertical
  straight line of the drawing when there is one, else the outline's leftmost ``x``;
  ``r = |x - x_axis| s``.  An outline that turns back in ``z`` (an overhang) is not a function
  ``r(z)`` and is refused, as is one that touches or crosses the axis.
* ``path``: the centre line, from its lower end (the base) at ``(0, 0)``: ``x = (x - x_base) s``.

Each curved segment is sampled at most ``tolerance`` mm apart (its chord error far below it); the
caller simplifies the samples to the tolerance (:mod:`kirigami.inputs.resample`).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import svgpathtools

#: mm per unit of the SVG/CSS lengths (px at 96 per inch)
UNITS_MM = {"mm": 1.0, "cm": 10.0, "q": 0.25, "in": 25.4, "pt": 25.4 / 72, "pc": 25.4 / 6, "px": 25.4 / 96}
#: most samples of one segment
MAX_SAMPLES = 20000
#: a segment is vertical (an axis) when its |dx| is below this fraction of its length
VERTICAL = 1e-9


class SvgTargetError(ValueError):
    """A drawing that gives no usable target; the message names what was found."""


@dataclass(frozen=True)
class DrawnTarget:
    """The sampled target ``points (mm)`` and how it was read (for the design's summary)."""

    points: np.ndarray
    info: dict


def document_scale(root: ET.Element) -> tuple[float | None, str]:
    """mm per user unit from ``width`` (with a unit) and ``viewBox``; ``(None, why)`` when the document has none."""
    width = (root.get("width") or "").strip()
    m = re.fullmatch(r"([0-9.eE+-]+)\s*([a-zA-Z%]*)", width)
    if not m:
        return None, f"the document has no width{f' it can read ({width!r})' if width else ''}"
    unit = m.group(2).lower()
    if unit not in UNITS_MM:
        return None, f"its width {width!r} has no physical unit (mm, cm, in, pt, pc, px)"
    value = float(m.group(1)) * UNITS_MM[unit]
    box = (root.get("viewBox") or "").replace(",", " ").split()
    units = float(box[2]) if len(box) == 4 else float(m.group(1))
    if not units > 0:
        return None, f"its viewBox {root.get('viewBox')!r} has no positive width"
    return value / units, f"width {width} over {units:g} user units"


def _label(path) -> str:
    el = getattr(path, "element", None)
    tag = el.tag.rsplit("}", 1)[-1] if el is not None else "path"
    return f"<{tag} id={el.get('id')!r}>" if el is not None and el.get("id") else f"<{tag}>"


def _is_vertical_line(path) -> bool:
    if len(path) != 1 or not isinstance(path[0], svgpathtools.Line):
        return False
    d = path[0].end - path[0].start
    return abs(d) > 0 and abs(d.real) <= VERTICAL * abs(d)


def sampled(path, step: float) -> np.ndarray:
    """Points ``(x, y)`` (user units) along ``path``: a line's endpoints, a curve every ``step`` or closer."""
    pts = [path[0].start]
    for seg in path:
        if isinstance(seg, svgpathtools.Line):
            pts.append(seg.end)
            continue
        n = min(MAX_SAMPLES, max(8, int(math.ceil(seg.length() / step))))
        pts.extend(seg.point(t) for t in np.linspace(0.0, 1.0, n + 1)[1:])
    xy = np.array([[p.real, p.imag] for p in pts])
    keep = np.r_[True, np.hypot(*np.diff(xy, axis=0).T) > 1e-12 * max(1.0, float(np.abs(xy).max()))]
    return xy[keep]


def read_paths(path: str | Path) -> tuple[list, ET.Element]:
    """Every drawn path of the SVG file (transforms applied) and its root element."""
    try:
        doc = svgpathtools.Document(str(path))
        paths = [p for p in doc.paths() if len(p) > 0]
    except ET.ParseError as e:
        raise SvgTargetError(f"is not a readable SVG drawing (XML: {e})") from None
    except (ValueError, IndexError, TypeError) as e:
        raise SvgTargetError(f"has a path svgpathtools cannot read: {e}") from None
    return paths, doc.root


def read_svg_target(path: str | Path, kind: str, tolerance: float, scale: float | None = None) -> DrawnTarget:
    """The target of ``kind`` drawn in the SVG ``path``: the longest path that is not the axis, sampled
    at ``tolerance`` mm, in mm (see the module's note); :class:`SvgTargetError` when there is none."""
    paths, root = read_paths(path)
    axes = [p for p in paths if _is_vertical_line(p)] if kind == "axisymmetric" else []
    outlines = [p for p in paths if not any(p is a for a in axes) and p.length() > 0]
    found = ", ".join(_label(p) for p in paths) or "no path, line or shape"
    if not outlines:
        raise SvgTargetError(f"has no path to read as the {'outline' if kind == 'axisymmetric' else 'centre line'} "
                             f"(found: {found})")
    outline = max(outlines, key=lambda p: p.length())
    doc_scale, why = document_scale(root)
    if scale is None and doc_scale is None:
        raise SvgTargetError(f"{why}: give the scale (--scale MM_PER_UNIT, or targets.scale_mm_per_unit)")
    s = float(scale) if scale is not None else doc_scale
    xy = sampled(outline, tolerance / s)
    info = {"format": "svg", "path": _label(outline), "paths_found": [_label(p) for p in paths],
            "scale_mm_per_unit": s, "scale_from": "given" if scale is not None else why}
    if kind == "path":
        if xy[0, 1] < xy[-1, 1]:          # start at the lower end (largest y on the page): the base
            xy = xy[::-1]
        return DrawnTarget(np.column_stack([xy[:, 0] - xy[0, 0], xy[0, 1] - xy[:, 1]]) * s, info)
    axis = axes[0][0].start.real if axes else float(xy[:, 0].min())
    info["axis_x"] = float(axis)
    info["axis_from"] = f"the vertical line {_label(axes[0])}" if axes else "the outline's leftmost x"
    return DrawnTarget(profile_side(xy, axis, s, _label(outline)), info)


def profile_side(xy: np.ndarray, axis: float, s: float, label: str) -> np.ndarray:
    """``(r, z)`` mm of the side of a half silhouette drawn as ``xy`` (user units) about the axis ``x = axis``.

    Points on the axis are dropped (a closed half silhouette's axis edge), and so are level runs at
    either end (its base and top caps); what is left must be one run on one side of the axis, rising
    strictly in ``z`` from the base (``z = 0`` at its lowest point).
    """
    off = np.abs(xy[:, 0] - axis) * s > 1e-6
    if np.hypot(*(xy[0] - xy[-1])) * s < 1e-6 and not off.all():   # closed: start on the axis
        k = int(np.flatnonzero(~off)[0])
        xy, off = np.roll(xy[:-1], -k, axis=0), np.roll(off[:-1], -k)
    side = np.sign(xy[off, 0] - axis)
    if (side > 0).any() and (side < 0).any():
        k = int(np.flatnonzero(off)[np.flatnonzero(side != side[0])[0]])
        raise SvgTargetError(f"path {label} crosses the axis x = {axis:g} (at ({xy[k, 0]:g}, {xy[k, 1]:g})): draw "
                             "one half of the silhouette")
    runs = np.split(np.flatnonzero(off), np.flatnonzero(np.diff(np.flatnonzero(off)) > 1) + 1)
    if len(runs) != 1 or runs[0].size < 2:
        raise SvgTargetError(f"path {label} meets the axis x = {axis:g} at {max(len(runs) - 1, 0)} place(s) between "
                             "its ends: draw one half of the silhouette, its side from base to top")
    xy = xy[runs[0]]
    if xy[0, 1] < xy[-1, 1]:              # start at the lower end (largest y on the page): the base
        xy = xy[::-1]
    r, z = np.abs(xy[:, 0] - axis) * s, (xy[:, 1].max() - xy[:, 1]) * s
    level = 1e-9 * max(1.0, float(z.max()))
    a, b = 0, len(z) - 1
    while b - a > 1 and abs(z[a + 1] - z[a]) <= level:     # a drawn base cap
        a += 1
    while b - a > 1 and abs(z[b] - z[b - 1]) <= level:     # a drawn top cap
        b -= 1
    r, z = r[a:b + 1], z[a:b + 1] - z[a]
    back = np.flatnonzero(np.diff(z) <= level)
    if back.size:
        k = int(back[0])
        raise SvgTargetError(f"path {label} is not a function r(z): going up from the base it turns back "
                             f"(or runs level) at z = {z[k]:.4g} mm, r = {r[k]:.4g} mm (an overhang); an "
                             "axisymmetric target needs one radius per height")
    return np.column_stack([r, z])
