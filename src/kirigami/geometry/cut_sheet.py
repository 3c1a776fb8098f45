"""The fabrication sheet of a design: its cut file's outlines as exact lines and arcs, ready for a cutter.

Built from a ``cut_pattern.svg`` (:func:`kirigami.geometry.cut_file.read_cut_paths`) and nothing else of
the design, so it never changes the model's cells.  What it adds:

* **Exact slits.**  Every slit of the model is an axis-aligned slot of half-width ``a = b/2`` around its
  centre segment ``p0 p1`` (two sides, two semicircular tips), clipped to a box where the sheet's edge or a
  removed region cuts it.  The cut file writes whole slots with arcs and the clipped ones as polygons
  (tips in 7.5 degree chords); each polygon is matched to the slot ``∩`` box it approximates (the candidate
  tips and centre lines of its bounding box, kept when the outlines lie within :data:`MATCH_MM`), so the
  clipped tips are arcs again.  A polygon no candidate matches is kept as the polygon (counted).
* **Kerf** ``k``: each closed cut (slit, removed region) is offset inwards by ``e = k/2`` and the sheet's
  outline outwards, so the beam's edge runs on the drawn line.  For a slot clipped to a box the inward
  offset is exact, ``(slot ∩ box) ⊖ e = slot(a - e) ∩ (box ⊖ e)`` (erosion distributes over an
  intersection), and the area falls from ``A`` to ``A - P e + pi e^2`` for a whole slot (Steiner; ``P`` the
  perimeter).  A kerf at or above a slit's width would remove the slit: refused, naming the range.
* **Centre lines** (cutters that cut single lines): each slit as the segment from tip to tip,
  ``p0 - (a - e) t`` to ``p1 + (a - e) t``, clipped to its box eroded by ``e``; a piece whose centre line lies
  on the sheet's edge (a slit cut lengthwise by it) has none (counted).
* **Seam overlap** ``s``: a flap ``[W, W + s]`` on the right edge, glued under the band ``[0, s]`` of the left
  edge when the sheet is rolled; it carries the slits (and removed regions) of that band, moved by ``W``,
  so the cuts go through both layers.  **End margins** ``m``: plain strips ``[-m, 0]`` and ``[H, H + m]``
  for bonding the caps.  Both lie outside the cell grid.
* **Labels**: the design's name, ``n_phi``, ``R`` and the sheet size (in the bottom margin when it is at
  least 4 mm, else below the sheet) and each row's number (``design.csv``'s index) left of the sheet.
* **Bed check**: the outline's extent against the cutter's bed ``W x H`` (mm).

Coordinates are the sheet's: mm, ``x`` around from the seam, ``y`` up from the bottom row.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import Polygon, box as shp_box

from kirigami.geometry.arcs import box_ring, ring_area
from kirigami.geometry.slit_shapes import SlitShape, removed_polygons, slit_shapes

TITLE_MARGIN_MM = 4.0  # the title goes inside the bottom margin when it is at least this wide
TOL = 1e-7


class CutSheetError(ValueError):
    """A fabrication option that cannot be met; the message names the option and its allowed range."""


@dataclass(frozen=True)
class SheetOptions:
    """Fabrication options (mm): kerf, centre-line mode, seam overlap, end margins, labels, bed ``(W, H)``."""

    kerf_mm: float = 0.0
    centre_line: bool = False
    seam_mm: float = 0.0
    margin_mm: float = 0.0
    labels: bool = True
    bed_mm: tuple[float, float] | None = None

    def __post_init__(self):
        for name, flag in (("kerf_mm", "--kerf"), ("seam_mm", "--seam"), ("margin_mm", "--margin")):
            v = getattr(self, name)
            if not np.isfinite(v) or v < 0:
                raise CutSheetError(f"{flag} {v:g} (export.{name}): must be a length >= 0 mm")
        if self.bed_mm is not None and not (len(self.bed_mm) == 2 and min(self.bed_mm) > 0):
            raise CutSheetError(f"--bed {self.bed_mm}: the bed is two lengths > 0 mm, WIDTHxHEIGHT (e.g. 600x300)")

    @classmethod
    def from_config(cls, section: dict, **overrides) -> "SheetOptions":
        """From the config's ``export`` section (``kerf_mm``, ``seam_overlap_mm``, ``end_margin_mm``, ``labels``,
        ``bed_mm``), with keyword overrides."""
        bed = section.get("bed_mm")
        kw = dict(kerf_mm=float(section.get("kerf_mm", 0.0)), seam_mm=float(section.get("seam_overlap_mm", 0.0)),
                  margin_mm=float(section.get("end_margin_mm", 0.0)), labels=bool(section.get("labels", True)),
                  bed_mm=tuple(float(v) for v in bed) if bed else None)
        kw.update(overrides)
        return cls(**kw)


def parse_bed(text: str) -> tuple[float, float]:
    """``"600x300"`` -> ``(600.0, 300.0)`` mm."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d*)?)\s*[xX×]\s*(\d+(?:\.\d*)?)\s*", text or "")
    if not m or min(float(m.group(1)), float(m.group(2))) <= 0:
        raise CutSheetError(f"--bed {text!r}: give the bed as WIDTHxHEIGHT in mm, both > 0 (e.g. 600x300)")
    return float(m.group(1)), float(m.group(2))


@dataclass(frozen=True)
class SheetLabels:
    """What the labels say: the design's name, ``n_phi``, ``R`` (mm) and the rows' bottoms (mm, ``n + 1``)."""

    name: str
    n_phi: int | None = None
    R_mm: float | None = None
    row_edges: tuple[float, ...] = ()


@dataclass(frozen=True)
class Label:
    x: float
    y: float
    text: str
    height_mm: float
    anchor: str  # "left", "right" or "centre" (vertically centred on y)


def _vanishing_kerf(shape: SlitShape, void, kerf: float) -> float:
    """The kerf (bisected below ``kerf``) from which the outline of ``shape`` vanishes."""
    lo, hi = 0.0, kerf
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if len(shape.outline(0.5 * mid, void)) else (lo, mid)
    return lo


@dataclass
class CutSheet:
    """What a cutter gets: outline, slits (closed rings, or centre segments in centre-line mode), removed
    regions, labels, the material's extent ``(x0, y0, x1, y1)`` and what was counted on the way."""

    name: str
    width: float
    height: float
    options: SheetOptions
    outline: np.ndarray
    slits: list[np.ndarray]
    lines: list[np.ndarray]
    removed: list[np.ndarray]
    labels: list[Label]
    extent: tuple[float, float, float, float]
    counts: dict

    def drawing_extent(self) -> tuple[float, float, float, float]:
        """The extent of everything drawn, the labels' estimated boxes included (text 0.6 h wide a glyph)."""
        x0, y0, x1, y1 = self.extent
        for lb in self.labels:
            w = 0.6 * lb.height_mm * len(lb.text)
            lx = {"left": lb.x, "right": lb.x - w, "centre": lb.x - w / 2}[lb.anchor]
            x0, x1 = min(x0, lx), max(x1, lx + w)
            y0, y1 = min(y0, lb.y - lb.height_mm), max(y1, lb.y + lb.height_mm)
        return x0, y0, x1, y1


def _kerf_limit(shapes: list[SlitShape]) -> float:
    return min((s.kerf_limit() for s in shapes), default=np.inf)


def with_open_sides(shape: SlitShape, void) -> SlitShape:
    """``shape`` with each box side marked open when just beyond it lies ``void`` (outside the material or
    inside a removed region)."""
    if shape.box is None:
        return shape
    x0, y0, x1, y1 = shape.box
    xm, ym, d = 0.5 * (x0 + x1), 0.5 * (y0 + y1), 1e-4
    probes = [(x0 - d, ym), (xm, y0 - d), (x1 + d, ym), (xm, y1 + d)]
    return replace(shape, open_sides=tuple(bool(void.contains(shapely.Point(p))) for p in probes))


def sheet_labels(labels: SheetLabels, W: float, Ht: float, margin: float) -> list[Label]:
    """The title (name, ``n_phi``, ``R``, size) and one number per row left of the sheet."""
    bits = [labels.name]
    if labels.n_phi is not None:
        bits.append(f"n_phi = {labels.n_phi}")
    if labels.R_mm is not None:
        bits.append(f"R = {labels.R_mm:.2f} mm")
    bits.append(f"sheet {W:.1f} x {Ht:.1f} mm")
    if margin >= TITLE_MARGIN_MM:
        h = min(3.0, 0.5 * margin)
        out = [Label(2.0, -0.5 * margin, "   ".join(bits), h, "left")]
    else:
        out = [Label(0.0, -margin - 4.0, "   ".join(bits), 3.0, "left")]
    edges = np.asarray(labels.row_edges, float)
    for i in range(len(edges) - 1):
        h = float(min(2.0, 0.6 * (edges[i + 1] - edges[i])))
        out.append(Label(-1.0, 0.5 * (edges[i] + edges[i + 1]), str(i), h, "right"))
    return out


def _seam_copies(shapes, removed, W: float, s: float, y_range):
    """The slits and removed regions of the band ``[0, s]`` moved onto the flap ``[W, W + s]``."""
    flap = (W, y_range[0], W + s, y_range[1])
    copies = [c for c in (sh.moved(W, flap) for sh in shapes) if c is not None]
    moved = [affinity.translate(g, W).intersection(shp_box(*flap)) for g in removed]
    return copies, [g for g in moved if not g.is_empty and g.area > TOL]


def _polygon_rings(g, e: float) -> list[np.ndarray]:
    """The rings of the polygon(s) ``g`` eroded by ``e`` (mitred corners: straight edges stay straight)."""
    g = g.buffer(-e, join_style="mitre") if e > 0 else g
    polys = [g] if isinstance(g, Polygon) else list(getattr(g, "geoms", []))
    out = []
    for p in polys:
        for r in [p.exterior, *p.interiors]:
            xy = np.asarray(r.coords)[:-1]
            out.append(np.column_stack([xy, np.zeros(len(xy))]))
    return out


def build_cut_sheet(cut: dict, options: SheetOptions, labels: SheetLabels) -> CutSheet:
    """The fabrication sheet of the cut file ``cut`` (:func:`kirigami.geometry.cut_file.read_cut_paths`).

    Raises :class:`CutSheetError` before any output when the kerf would remove a slit or the sheet does
    not fit the bed."""
    W, Ht = float(cut["width"]), float(cut["height"])
    o = options
    e = 0.5 * o.kerf_mm
    if o.seam_mm >= W:
        raise CutSheetError(f"--seam {o.seam_mm:g} (export.seam_overlap_mm): the flap must be narrower than the "
                            f"sheet; allowed: 0 <= seam < {W:g} mm")
    x0, y0, x1, y1 = -e, -o.margin_mm - e, W + o.seam_mm + e, Ht + o.margin_mm + e
    check_bed((x1 - x0, y1 - y0), o.bed_mm)
    shapes = slit_shapes(cut["slit"], Ht)
    removed = removed_polygons(cut["removed"], Ht)
    n_model = len(shapes)
    if o.seam_mm > 0:
        copies, moved = _seam_copies(shapes, removed, W, o.seam_mm, (0.0, Ht))
        shapes, removed = shapes + copies, removed + moved
    material = shp_box(0.0, -o.margin_mm, W + o.seam_mm, Ht + o.margin_mm)
    void = material.buffer(10.0, join_style="mitre").difference(material).union(shapely.union_all(removed))
    shapes = [with_open_sides(sh, void) for sh in shapes]
    limit = _kerf_limit(shapes)
    if not o.centre_line and o.kerf_mm >= limit:
        raise CutSheetError(f"--kerf {o.kerf_mm:g} (export.kerf_mm): a kerf this wide would remove the slits "
                            f"narrower than it (the narrowest is {limit:.4g} mm); allowed: 0 <= kerf < {limit:.4g} mm")
    slits, lines = [], []
    for sh in shapes:
        if o.centre_line:
            line = sh.centre_line(e)
            if line is not None:
                lines.append(line)
            continue
        ring = sh.outline(e, void)
        if len(ring) == 0:
            limit = _vanishing_kerf(sh, void, o.kerf_mm)
            raise CutSheetError(f"--kerf {o.kerf_mm:g} (export.kerf_mm): a kerf this wide would remove a slit piece "
                                f"near ({sh.polygon[0, 0]:.1f}, {sh.polygon[0, 1]:.1f}) mm; allowed: 0 <= kerf < "
                                f"{limit:.3g} mm")
        slits.append(ring if ring_area(ring) > 0 else ring[::-1].copy())
    removed_rings = [r for g in removed for r in _polygon_rings(g, e)]
    if len(removed_rings) < len(removed):
        raise CutSheetError(f"--kerf {o.kerf_mm:g} (export.kerf_mm): a removed region would vanish")
    counts = {"model_slits": n_model, "seam_copies": len(shapes) - n_model, "slits": len(slits),
              "centre_lines": len(lines), "no_centre_line": len(shapes) - len(lines) if o.centre_line else 0,
              "polygon_pieces": sum(s.polygon is not None for s in shapes), "removed": len(removed_rings)}
    return CutSheet(labels.name, W, Ht, o, box_ring((x0, y0, x1, y1)), slits, lines, removed_rings,
                    sheet_labels(labels, W, Ht, o.margin_mm) if o.labels else [], (x0, y0, x1, y1), counts)


def check_bed(size: tuple[float, float], bed: tuple[float, float] | None) -> None:
    """Refuse a sheet of ``size`` (w, h) mm that does not fit the bed (w, h) as drawn."""
    if bed is None:
        return
    w, h = size
    if w <= bed[0] + TOL and h <= bed[1] + TOL:
        return
    turned = " (turned by 90 degrees it would fit: rotate the file in the cutter's software)" \
        if h <= bed[0] + TOL and w <= bed[1] + TOL else ""
    raise CutSheetError(f"--bed {bed[0]:g}x{bed[1]:g}: the sheet is {w:.1f} x {h:.1f} mm (with seam overlap, end "
                        f"margins and kerf) and does not fit the bed{turned}; allowed: a bed of at least "
                        f"{w:.1f} x {h:.1f} mm")
