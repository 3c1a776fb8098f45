"""The laser-cut file of a design: the flat kirigami sheet as SVG at true scale.

The sheet is the same :class:`kirigami.geometry.sheet.Sheet` the FE models mesh,
unrolled: ``x`` around (``n_phi`` cells, width ``n_phi L``), ``y`` along the
axis (row 0 at the bottom).  Its slits are :func:`kirigami.geometry.sheet.sheet_slits`
with ``periodic_y=False`` (the bottom and top edges cut through the slits on
them, as in the column model) clipped to the sheet: a slit on the seam
``x = 0`` appears as its two halves, one at each side edge, which meet when
the sheet is rolled.

Units are mm: ``width="...mm" height="...mm"`` and a ``viewBox`` in mm, so one
user unit is one millimetre; the SVG ``y`` runs down, so ``Y = height - y``.
The file has Inkscape layers (``<g inkscape:groupmode="layer">``: ``outline``, ``slits``, ``removed``),
hairline strokes by default (:data:`HAIRLINE_MM`, the 0.001 in that laser drivers take as a vector cut),
stroke width and colours set by :class:`SvgStyle`.  Every slit is one closed ``<path class="slit">``: a slot with semicircular
tips (two lines and two arcs) when it lies inside the sheet, the clipped slot
outline (polygon, tips as polylines) where the sheet's edge cuts it.  The
sheet's outline is a separate path.  *Removed regions* (cells or strips cut
out of the sheet, a later design step) are rectangles passed as ``removed``:
each is drawn as a cut outline and slits are clipped out of it.

:func:`read_cut_file` reads such a file back (sheet size, each slit's centre segment, the removed
outlines), as the 3D renders draw it: what is drawn is what is cut; :func:`read_cut_paths` gives the
path data themselves (for :mod:`kirigami.geometry.cut_sheet`).  Both read files with and without layers.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon, box

from kirigami.geometry.sheet import Sheet, Slit, sheet_slits
from kirigami.files import atomic_path

SVG_NS = "http://www.w3.org/2000/svg"
INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
CUT_STROKE = "#ff0000"       # slits and removed regions: cut
OUTLINE_STROKE = "#0000ff"   # the sheet's outline: cut last
LABEL_FILL = "#000000"       # labels: engrave or leave out
HAIRLINE_MM = 0.0254         # 0.001 in: what laser drivers (Epilog, Trotec, LightBurn) read as a vector cut
TOL = 1e-9
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


class CutFileError(ValueError):
    """A cut file that cannot be read back; the message names it."""


@dataclass(frozen=True)
class SvgStyle:
    """Stroke width (mm) and colours of a cut file's layers."""

    stroke_mm: float = HAIRLINE_MM
    cut: str = CUT_STROKE
    outline: str = OUTLINE_STROKE
    labels: str = LABEL_FILL


def _fmt(v: float) -> str:
    s = f"{v:.4f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def slot_path(s: Slit, height: float) -> str:
    """Closed SVG path of a slot with semicircular tips (SVG coordinates, ``Y = height - y``)."""
    p0 = np.array([s.x0, height - s.y0])
    p1 = np.array([s.x1, height - s.y1])
    a = s.b / 2.0
    L = np.linalg.norm(p1 - p0)
    t = (p1 - p0) / L if L > 0 else np.array([1.0, 0.0])
    n = np.array([-t[1], t[0]])
    # sweep-flag 1 turns the positive-angle way; going from +n to -n through +t at p1 is positive iff n x t > 0
    sweep = 1 if n[0] * t[1] - n[1] * t[0] > 0 else 0
    A, B, C, D = p0 + a * n, p1 + a * n, p1 - a * n, p0 - a * n
    r = _fmt(a)
    return (f"M{_fmt(A[0])},{_fmt(A[1])} L{_fmt(B[0])},{_fmt(B[1])} "
            f"A{r},{r} 0 0 {sweep} {_fmt(C[0])},{_fmt(C[1])} L{_fmt(D[0])},{_fmt(D[1])} "
            f"A{r},{r} 0 0 {sweep} {_fmt(A[0])},{_fmt(A[1])} Z")


def _ring_path(coords, height: float) -> str:
    xy = np.asarray(coords)[:-1]
    return "M" + " L".join(f"{_fmt(x)},{_fmt(height - y)}" for x, y in xy) + " Z"


def _polygon_paths(geom, height: float) -> list[str]:
    polys = [geom] if isinstance(geom, Polygon) else [g for g in getattr(geom, "geoms", []) if isinstance(g, Polygon)]
    out = []
    for p in polys:
        if p.area <= TOL:
            continue
        out.append(" ".join([_ring_path(p.exterior.coords, height)]
                            + [_ring_path(i.coords, height) for i in p.interiors]))
    return out


def slit_paths(sheet: Sheet, removed: Sequence[tuple[float, float, float, float]] = ()) -> list[str]:
    """One closed path per slit (or per piece of a slit) inside the sheet, outside the removed regions."""
    W, Ht = sheet.width, sheet.height
    frame = box(0.0, 0.0, W, Ht)
    cut = shapely.union_all([box(*r) for r in removed]) if removed else None
    paths = []
    for s in sheet_slits(sheet, periodic_y=False):
        a = s.b / 2.0
        inside = (min(s.x0, s.x1) - a >= -TOL and max(s.x0, s.x1) + a <= W + TOL
                  and min(s.y0, s.y1) - a >= -TOL and max(s.y0, s.y1) + a <= Ht + TOL)
        if inside and (cut is None or not cut.intersects(LineString([(s.x0, s.y0), (s.x1, s.y1)]).buffer(a))):
            paths.append(slot_path(s, Ht))
            continue
        slot = LineString([(s.x0, s.y0), (s.x1, s.y1)]).buffer(a, quad_segs=12)
        piece = slot.intersection(frame)
        if cut is not None:
            piece = piece.difference(cut)
        paths += _polygon_paths(piece, Ht)
    return paths


def svg_root(x0: float, y0: float, width: float, height: float, title: str, desc: str) -> ET.Element:
    """An SVG document of ``width x height`` mm whose user unit is 1 mm (``viewBox`` from ``(x0, y0)``)."""
    ET.register_namespace("", SVG_NS)
    ET.register_namespace("inkscape", INKSCAPE_NS)
    root = ET.Element(f"{{{SVG_NS}}}svg", {"width": f"{_fmt(width)}mm", "height": f"{_fmt(height)}mm",
                                          "viewBox": f"{_fmt(x0)} {_fmt(y0)} {_fmt(width)} {_fmt(height)}",
                                          "version": "1.1"})
    ET.SubElement(root, f"{{{SVG_NS}}}title").text = title
    ET.SubElement(root, f"{{{SVG_NS}}}desc").text = desc
    return root


def svg_layer(root: ET.Element, ident: str, label: str, colour: str, style: SvgStyle, text: bool = False) -> ET.Element:
    """An Inkscape layer ``ident`` (stroked paths of ``colour``, or filled text when ``text``)."""
    paint = ({"fill": colour, "stroke": "none"} if text else
             {"fill": "none", "stroke": colour, "stroke-width": _fmt(style.stroke_mm)})
    return ET.SubElement(root, f"{{{SVG_NS}}}g", {"id": ident, f"{{{INKSCAPE_NS}}}groupmode": "layer",
                                                 f"{{{INKSCAPE_NS}}}label": label, **paint})


def add_path(layer: ET.Element, cls: str, d: str) -> None:
    ET.SubElement(layer, f"{{{SVG_NS}}}path", {"class": cls, "d": d})


def save_svg(root: ET.Element, path: str | Path) -> None:
    """Write the document atomically."""
    tree = ET.ElementTree(root)
    ET.indent(tree)
    with atomic_path(path) as tmp:
        tree.write(tmp, encoding="utf-8", xml_declaration=True)


def write_svg(sheet: Sheet, path: str | Path, removed: Sequence[tuple[float, float, float, float]] = (),
              title: str = "kirigami sheet", style: SvgStyle = SvgStyle()) -> int:
    """Write the cut file of ``sheet`` to ``path``; returns the number of slit paths.

    ``removed``: rectangles ``(x0, y0, x1, y1)`` in sheet mm cut out of the sheet.
    """
    W, Ht = sheet.width, sheet.height
    root = svg_root(0.0, 0.0, W, Ht, title, (
        f"{sheet.n_cols} cells around (L = {sheet.L:g} mm), {sheet.n_rows} rows, H = "
        + ", ".join(f"{h:.3f}" for h in sheet.H) + f" mm (bottom to top); slit width b = {sheet.b:g} mm, "
        f"delta2 = {sheet.delta2:g} mm. Units: mm. Red: cut slits; blue: sheet outline. The seam x = 0 / x = W "
        "joins when the sheet is rolled."))
    outline = svg_layer(root, "outline", "outline", style.outline, style)
    add_path(outline, "outline", f"M0,0 L{_fmt(W)},0 L{_fmt(W)},{_fmt(Ht)} L0,{_fmt(Ht)} Z")
    slits = svg_layer(root, "slits", "cut", style.cut, style)
    paths = slit_paths(sheet, removed)
    for d in paths:
        add_path(slits, "slit", d)
    if removed:
        g = svg_layer(root, "removed", "removed regions", style.cut, style)
        for d in _polygon_paths(shapely.union_all([box(*r) for r in removed]).intersection(box(0, 0, W, Ht)), Ht):
            add_path(g, "removed", d)
    save_svg(root, path)
    return len(paths)


# --------------------------------------------------------------------------- reading it back


def path_points(d: str) -> np.ndarray:
    """The end points of every command of an SVG path of ``M, L, A, Z`` (absolute), ``(k, 2)``."""
    pts = []
    for cmd, args in re.findall(r"([MLAZmlaz])([^MLAZmlaz]*)", d):
        v = [float(s) for s in NUMBER.findall(args)]
        if cmd in "ML":
            pts += [(v[i], v[i + 1]) for i in range(0, len(v) - 1, 2)]
        elif cmd == "A":
            pts += [(v[i + 5], v[i + 6]) for i in range(0, len(v) - 6, 7)]
        elif cmd in "mla":
            raise CutFileError(f"relative SVG command {cmd!r}: the cut files are written with absolute ones")
    return np.asarray(pts, dtype=float).reshape(-1, 2)


def read_cut_paths(path) -> dict:
    """The path data of a ``cut_pattern.svg``: ``{"width", "height", "slit": [d, ...], "removed": [d, ...]}``
    (SVG coordinates, ``Y = height - y``), in file order, with or without layers."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise CutFileError(f"cut file {path}: {e}") from None
    view = [float(v) for v in root.get("viewBox", "").split()]
    if len(view) != 4:
        raise CutFileError(f"cut file {path} has no viewBox (the sheet's size in mm)")
    out = {"width": view[2], "height": view[3], "slit": [], "removed": []}
    for el in root.iter(f"{{{SVG_NS}}}path"):
        cls = el.get("class", "")
        if cls in ("slit", "removed"):
            out[cls].append(el.get("d", ""))
    return out


def read_cut_file(path) -> dict:
    """Sheet size and cuts of a ``cut_pattern.svg`` in sheet coordinates (mm, ``y`` up from the bottom).

    Returns ``{"width", "height", "slits": (n, 2, 2) centre segments, "removed": [polygons (k, 2)]}``.
    """
    paths = read_cut_paths(path)
    W, Ht = paths["width"], paths["height"]
    slits, removed = [], []
    for cls, d in [("slit", d) for d in paths["slit"]] + [("removed", d) for d in paths["removed"]]:
        pts = path_points(d)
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
