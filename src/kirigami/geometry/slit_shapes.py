"""The slits of a cut file as exact shapes: axis-aligned slots clipped to boxes (see :mod:`kirigami.geometry.cut_sheet`).

A cut file writes whole slots as two lines and two semicircles and the slots the sheet's edge or a removed
region cuts as polygons.  :func:`slit_shapes` gives each path back as a :class:`SlitShape`: the slot
``p0 p1`` of half-width ``a`` clipped to a box (the candidate matching the polygon within :data:`MATCH_MM`),
or the polygon itself when no candidate does.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import Polygon, box as shp_box

from kirigami.geometry.arcs import clip_box, ring_area, ring_points, slot_ring, svg_path_rings

MATCH_MM = 0.005       # a polygon piece is its slot-in-a-box when their outlines lie this close (Hausdorff)
TOL = 1e-7


@dataclass(frozen=True)
class SlitShape:
    """A slit piece: the slot ``p0 p1`` of half-width ``a`` clipped to ``box`` (None: the whole slot), or
    ``polygon`` (a ring) when no slot matched the file's outline."""

    p0: tuple[float, float] = (0.0, 0.0)
    p1: tuple[float, float] = (0.0, 0.0)
    a: float = 0.0
    box: tuple[float, float, float, float] | None = None
    polygon: np.ndarray | None = field(default=None, compare=False)
    open_sides: tuple[bool, bool, bool, bool] = (False, False, False, False)  # box sides x0, y0, x1, y1

    def kerf_box(self, e: float) -> tuple[float, float, float, float]:
        """The box offset by the kerf: a side on a void (the sheet's edge, a removed region) moves out by ``e``
        to meet that void's own cut, the others in by ``e``."""
        d = [e if o else -e for o in self.open_sides]
        x0, y0, x1, y1 = self.box
        return (x0 - d[0], y0 - d[1], x1 + d[2], y1 + d[3])

    def kerf_limit(self) -> float:
        """The kerf at which the piece vanishes: ``2a`` for a whole slot, less where a box cuts it narrow."""
        if self.polygon is not None:  # found by trying (outline), not here
            return float("inf")
        limit = 2 * self.a
        if self.box is None:
            return float(limit)
        lo = np.minimum(self.p0, self.p1) - self.a
        hi = np.maximum(self.p0, self.p1) + self.a
        for k in (0, 1):
            # extent(e) = min(upper lines) - max(lower lines), each line c + m e: it vanishes at the first
            # root among the differences; the slot's ends move in by e, a box side in (-e) or out (+e)
            uppers = [(hi[k], -1.0), (self.box[2 + k], 1.0 if self.open_sides[2 + k] else -1.0)]
            lowers = [(lo[k], 1.0), (self.box[k], -1.0 if self.open_sides[k] else 1.0)]
            for (cu, mu), (cl, ml) in ((u, w) for u in uppers for w in lowers):
                if mu - ml < 0:
                    limit = min(limit, 2 * (cu - cl) / (ml - mu))
        return float(max(limit, 0.0))

    def outline(self, e: float = 0.0, void=None) -> np.ndarray:
        """The closed cut offset inwards by ``e`` (exact for a slot in a box; its sides on ``void`` move out);
        empty when nothing is left.  A polygon piece is eroded with the void it adjoins added first."""
        if self.polygon is not None:
            g = Polygon(self.polygon[:, :2])
            if e > 0:
                grown = g.union(void.intersection(g.buffer(2 * e, join_style="mitre"))) if void is not None else g
                g = grown.buffer(-e, join_style="mitre").intersection(g.buffer(e, join_style="mitre"))
            parts = [g] if isinstance(g, Polygon) else [q for q in getattr(g, "geoms", []) if isinstance(q, Polygon)]
            parts = [q for q in parts if q.area > TOL]
            if not parts:
                return np.zeros((0, 3))
            # a neck narrower than the kerf splits the piece: the beam cuts the largest part, the rest is kerf
            xy = np.asarray(max(parts, key=lambda q: q.area).exterior.coords)[:-1]
            return np.column_stack([xy, np.zeros(len(xy))])
        if self.a - e <= TOL:
            return np.zeros((0, 3))
        ring = slot_ring(self.p0, self.p1, self.a - e)
        return ring if self.box is None else clip_box(ring, self.kerf_box(e))

    def centre_line(self, e: float = 0.0) -> np.ndarray | None:
        """The slit's tip-to-tip centre segment shortened by ``e`` at each end and clipped to its box eroded
        by ``e``, ``(2, 2)``; None when nothing of it lies inside (a piece cut lengthwise by the sheet's edge)."""
        if self.polygon is not None:
            return _polygon_centre_line(Polygon(self.polygon[:, :2]), e)
        p0, p1 = np.asarray(self.p0, float), np.asarray(self.p1, float)
        L = np.linalg.norm(p1 - p0)
        t = (p1 - p0) / L if L > TOL else np.array([1.0, 0.0])
        seg = np.array([p0 - (self.a - e) * t, p1 + (self.a - e) * t])
        if self.box is None:
            return seg if np.linalg.norm(seg[1] - seg[0]) > TOL else None
        x0, y0, x1, y1 = self.kerf_box(e)
        k = 0 if abs(t[0]) > abs(t[1]) else 1  # along the axis
        lo, hi = (x0, x1) if k == 0 else (y0, y1)
        across = seg[0, 1 - k]
        if not ((y0 if k == 0 else x0) + TOL < across < (y1 if k == 0 else x1) - TOL):
            return None
        a, b = sorted(seg[:, k])
        a, b = max(a, lo), min(b, hi)
        if b - a <= TOL:
            return None
        out = seg.copy()
        out[:, k] = [a, b]
        return out

    def moved(self, dx: float, clip: tuple[float, float, float, float]) -> "SlitShape | None":
        """This piece moved by ``dx`` along ``x`` and clipped to the box ``clip`` (the seam flap)."""
        if self.polygon is not None:
            g = affinity.translate(Polygon(self.polygon[:, :2]), dx).intersection(shp_box(*clip))
            if g.is_empty or not isinstance(g, Polygon) or g.area <= TOL:
                return None
            xy = np.asarray(g.exterior.coords)[:-1]
            return SlitShape(polygon=np.column_stack([xy, np.zeros(len(xy))]))
        p0, p1 = (self.p0[0] + dx, self.p0[1]), (self.p1[0] + dx, self.p1[1])
        lo = np.minimum(p0, p1) - self.a
        hi = np.maximum(p0, p1) + self.a
        own = (lo[0], lo[1], hi[0], hi[1]) if self.box is None else (self.box[0] + dx, *self.box[1:2],
                                                                     self.box[2] + dx, self.box[3])
        b = (max(own[0], clip[0]), max(own[1], clip[1]), min(own[2], clip[2]), min(own[3], clip[3]))
        if b[2] - b[0] <= TOL or b[3] - b[1] <= TOL:
            return None
        return SlitShape(p0, p1, self.a, b)


def _polygon_centre_line(poly: Polygon, e: float) -> np.ndarray | None:
    """The longest piece of the polygon's middle line (along its longer side) inside it eroded by ``e``."""
    x0, y0, x1, y1 = poly.bounds
    axis = shapely.LineString([(x0 - 1, 0.5 * (y0 + y1)), (x1 + 1, 0.5 * (y0 + y1))]) if x1 - x0 >= y1 - y0 \
        else shapely.LineString([(0.5 * (x0 + x1), y0 - 1), (0.5 * (x0 + x1), y1 + 1)])
    inner = poly.buffer(-e, join_style="mitre") if e > 0 else poly
    parts = [g for g in getattr(axis.intersection(inner), "geoms", [axis.intersection(inner)])
             if isinstance(g, shapely.LineString) and g.length > TOL]
    if not parts:
        return None
    return np.asarray(max(parts, key=lambda g: g.length).coords)[[0, -1]]


def _slot_of_ring(ring: np.ndarray) -> SlitShape | None:
    """The whole slot a ring of (line, semicircle, line, semicircle) is, else None."""
    if len(ring) != 4 or not np.allclose(np.abs(ring[:, 2]), [0, 1, 0, 1], atol=1e-6):
        return None
    tip1 = 0.5 * (ring[1, :2] + ring[2, :2])
    tip0 = 0.5 * (ring[3, :2] + ring[0, :2])
    return SlitShape(tuple(tip0), tuple(tip1), 0.5 * float(np.linalg.norm(ring[2, :2] - ring[1, :2])))


def _candidates(bounds, a: float):
    """Slots of half-width ``a`` whose part inside ``bounds`` could be a piece with these bounds: along
    ``x`` or ``y``, centred across or on one side, each tip inside (a visible arc) or cut by the box."""
    x0, y0, x1, y1 = bounds
    for k in (0, 1):
        lo, hi = (x0, x1) if k == 0 else (y0, y1)
        c_lo, c_hi = (y0, y1) if k == 0 else (x0, x1)
        across = [0.5 * (c_lo + c_hi)] if abs((c_hi - c_lo) - 2 * a) < 2e-3 else [c_lo + a, c_hi - a]
        for c in across:
            for s0 in (lo + a, lo - a):
                for s1 in (hi - a, hi + a):
                    if s1 >= s0 - TOL:
                        yield ((s0, c), (s1, c)) if k == 0 else ((c, s0), (c, s1))


def match_piece(ring: np.ndarray, a: float) -> SlitShape:
    """The slot-in-a-box (half-width ``a``) whose outline lies within :data:`MATCH_MM` of the polygon
    ``ring``, the best of :func:`_candidates`; the polygon itself when none does."""
    poly = Polygon(ring[:, :2])
    bounds = poly.bounds
    best, best_d = None, MATCH_MM
    for p0, p1 in _candidates(bounds, a):
        shape = SlitShape(p0, p1, a, bounds)
        cand = shape.outline()
        if len(cand) < 2:
            continue
        d = shapely.hausdorff_distance(Polygon(ring_points(cand)).exterior, poly.exterior, densify=0.1)
        if d < best_d:
            best, best_d = shape, d
    if best is None:
        return SlitShape(polygon=ring if ring_area(ring) > 0 else ring[::-1].copy())
    return best


def slit_shapes(slit_paths: list[str], height: float) -> list[SlitShape]:
    """One :class:`SlitShape` per slit path of the cut file (the outer ring of each)."""
    rings = [svg_path_rings(d, height)[0] for d in slit_paths]
    slots = [_slot_of_ring(r) for r in rings]
    widths = [s.a for s in slots if s is not None]
    a = float(np.median(widths)) if widths else None
    return [s if s is not None else (match_piece(r, a) if a else SlitShape(polygon=r)) for s, r in zip(slots, rings)]


def removed_polygons(removed_paths: list[str], height: float):
    """The removed regions of the cut file as shapely polygons (a path's first ring outside, the others holes)."""
    out = []
    for d in removed_paths:
        rings = [ring_points(r)[:, :2] for r in svg_path_rings(d, height)]
        out.append(Polygon(rings[0], rings[1:]).buffer(0))
    return out
