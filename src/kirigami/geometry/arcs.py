"""Closed outlines of straight lines and circular arcs ("bulge rings"), exact, in mm.

A ring is an ``(n, 3)`` array of vertices ``(x, y, bulge)``: segment ``i`` runs from vertex ``i`` to
vertex ``i + 1`` (the last back to the first) and is straight when ``bulge = 0``, else a circular arc
of signed included angle ``theta = 4 atan(bulge)`` (counter-clockwise positive) -- the DXF
``LWPOLYLINE`` convention, so a ring is written to DXF as it is.  A semicircle has ``bulge = +-1``.

For an arc of chord ``c`` from ``p`` to ``q``: radius ``r = c / (2 |sin(theta/2)|)``, centre
``m + (c/2) cot(theta/2) n`` (``m`` the chord's midpoint, ``n`` its left normal).  The area of a ring
is the shoelace sum over its chords plus, per arc, the signed circular segment
``r^2 (theta - sin theta) / 2``.

The rings here are the cut outlines of :mod:`kirigami.geometry.cut_sheet`: the slot of a slit
(:func:`slot_ring`), clipped exactly by half-planes (:func:`clip_halfplane`, for a convex ring) and
by a box (:func:`clip_box`).
"""

from __future__ import annotations

import re

import numpy as np

TOL = 1e-9
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def arc_of(p, q, bulge: float) -> tuple[np.ndarray, float, float, float]:
    """``(centre, radius, start angle, theta)`` of the arc from ``p`` to ``q`` with ``bulge`` (non-zero)."""
    p, q = np.asarray(p, float), np.asarray(q, float)
    theta = 4.0 * np.arctan(bulge)
    c = np.linalg.norm(q - p)
    t = (q - p) / c
    n = np.array([-t[1], t[0]])
    centre = 0.5 * (p + q) + 0.5 * c * np.cos(theta / 2) / np.sin(theta / 2) * n
    r = 0.5 * c / abs(np.sin(theta / 2))
    return centre, float(r), float(np.arctan2(p[1] - centre[1], p[0] - centre[0])), float(theta)


def ring_area(ring: np.ndarray) -> float:
    """Signed area (counter-clockwise positive): shoelace over the chords plus each arc's circular segment."""
    p, q = ring[:, :2], np.roll(ring[:, :2], -1, axis=0)
    area = 0.5 * float(np.sum(p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]))
    for i in np.flatnonzero(np.abs(ring[:, 2]) > TOL):
        _, r, _, theta = arc_of(p[i], q[i], ring[i, 2])
        area += 0.5 * r * r * (theta - np.sin(theta))
    return area


def ring_points(ring: np.ndarray, max_angle: float = np.pi / 64) -> np.ndarray:
    """The ring as a closed polyline (first point repeated), arcs in steps of at most ``max_angle``."""
    out = []
    n = len(ring)
    for i in range(n):
        p, q, bulge = ring[i, :2], ring[(i + 1) % n, :2], ring[i, 2]
        out.append(p)
        if abs(bulge) > TOL:
            c, r, a0, theta = arc_of(p, q, bulge)
            k = max(2, int(np.ceil(abs(theta) / max_angle)))
            a = a0 + theta * np.arange(1, k) / k
            out.extend(np.column_stack([c[0] + r * np.cos(a), c[1] + r * np.sin(a)]))
    out.append(ring[0, :2])
    return np.asarray(out)


def slot_ring(p0, p1, a: float) -> np.ndarray:
    """Counter-clockwise ring of the slot of half-width ``a`` around the segment ``p0 p1``: two sides, two
    semicircular tips (bulge +1)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    L = np.linalg.norm(p1 - p0)
    t = (p1 - p0) / L if L > TOL else np.array([1.0, 0.0])
    n = np.array([-t[1], t[0]])
    pts = [p0 - a * n, p1 - a * n, p1 + a * n, p0 + a * n]
    bulges = [0.0, 1.0, 0.0, 1.0]
    if L <= TOL:  # a circle: two semicircles
        pts, bulges = [p0 - a * n, p0 + a * n], [1.0, 1.0]
    return np.column_stack([np.asarray(pts), bulges])


def _split_arc(p, q, bulge, n, h):
    """Pieces ``(start, end, bulge)`` of the arc p->q on the side ``n . x <= h``."""
    c, r, a0, theta = arc_of(p, q, bulge)
    cuts = [0.0, 1.0]
    nn = np.linalg.norm(n)
    cos_arg = (h - float(n @ c)) / (r * nn)
    if abs(cos_arg) < 1.0:
        alpha = np.arctan2(n[1], n[0])
        for phi in (alpha + np.arccos(cos_arg), alpha - np.arccos(cos_arg)):
            s = (np.sign(theta) * (phi - a0)) % (2 * np.pi) / abs(theta)
            if TOL < s < 1 - TOL:
                cuts.append(float(s))
    cuts = sorted(cuts)
    pieces = []
    for s0, s1 in zip(cuts[:-1], cuts[1:]):
        a_mid = a0 + theta * 0.5 * (s0 + s1)
        if n @ (c + r * np.array([np.cos(a_mid), np.sin(a_mid)])) <= h + TOL:
            e0 = c + r * np.array([np.cos(a0 + theta * s0), np.sin(a0 + theta * s0)])
            e1 = c + r * np.array([np.cos(a0 + theta * s1), np.sin(a0 + theta * s1)])
            pieces.append((p if s0 == 0.0 else e0, q if s1 == 1.0 else e1, float(np.tan(theta * (s1 - s0) / 4))))
    return pieces


def clip_halfplane(ring: np.ndarray, n, h: float) -> np.ndarray:
    """The part of a convex ring with ``n . x <= h``, exact (lines cut as lines, arcs as arcs); the cut is
    closed by a straight segment along the line.  An empty ring ``(0, 3)`` when nothing is left."""
    n = np.asarray(n, float)
    pieces = []
    m = len(ring)
    for i in range(m):
        p, q, bulge = ring[i, :2], ring[(i + 1) % m, :2], ring[i, 2]
        if abs(bulge) > TOL:
            pieces += _split_arc(p, q, bulge, n, h)
            continue
        dp, dq = float(n @ p) - h, float(n @ q) - h
        if dp <= TOL and dq <= TOL:
            pieces.append((p, q, 0.0))
        elif dp <= TOL or dq <= TOL:
            x = p + (q - p) * dp / (dp - dq)
            pieces.append((p, x, 0.0) if dp <= TOL else (x, q, 0.0))
    out = []
    for k, (s, e, b) in enumerate(pieces):
        if np.linalg.norm(e - s) <= TOL:
            continue
        out.append((*s, b))
        nxt = pieces[(k + 1) % len(pieces)][0]
        if np.linalg.norm(nxt - e) > 1e-7:
            out.append((*e, 0.0))
    ring_out = np.asarray(out, float).reshape(-1, 3)
    return ring_out if len(ring_out) >= 2 and abs(ring_area(ring_out)) > TOL else np.zeros((0, 3))


def clip_box(ring: np.ndarray, box) -> np.ndarray:
    """The part of a convex ring inside the box ``(x0, y0, x1, y1)``, exact."""
    x0, y0, x1, y1 = box
    for n, h in (((-1.0, 0.0), -x0), ((1.0, 0.0), x1), ((0.0, -1.0), -y0), ((0.0, 1.0), y1)):
        if len(ring) == 0:
            break
        ring = clip_halfplane(ring, n, h)
    return tidy(ring)


def tidy(ring: np.ndarray, digits: int = 9) -> np.ndarray:
    """The ring with coordinates rounded to ``10^-digits`` mm and zero-length segments dropped."""
    ring = np.round(ring, digits) + 0.0  # + 0.0: no negative zeros
    keep = np.linalg.norm(np.roll(ring[:, :2], -1, axis=0) - ring[:, :2], axis=1) > 10.0 ** -digits
    return ring[keep] if keep.sum() >= 2 else np.zeros((0, 3))


def box_ring(box) -> np.ndarray:
    """Counter-clockwise ring of the rectangle ``(x0, y0, x1, y1)``."""
    x0, y0, x1, y1 = box
    return np.array([[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]])


SVG_COMMAND = re.compile(r"([MLAZmlaz])([^MLAZmlaz]*)")


def svg_path_rings(d: str, height: float) -> list[np.ndarray]:
    """The closed subpaths of an SVG path of absolute ``M, L, A, Z`` commands as rings in sheet coordinates
    (``y = height - Y``).  An ``A r,r rot large sweep x,y`` becomes the bulge of its included angle
    ``|theta| = 2 asin(c / 2r)`` (``2 pi - `` that with the large-arc flag); SVG's ``Y`` runs down, so
    ``sweep = 1`` is clockwise in the sheet: ``theta < 0``."""
    rings, cur = [], []
    last = None
    for cmd, args in SVG_COMMAND.findall(d):
        v = [float(x) for x in NUMBER.findall(args)]
        if cmd in "mlaz":
            raise ValueError(f"relative SVG command {cmd!r}: the cut files are written with absolute ones")
        if cmd == "M":
            if cur:
                rings.append(cur)
            cur, last = [[v[0], height - v[1], 0.0]], (v[0], height - v[1])
            v = v[2:]
            cmd = "L"
        if cmd == "L":
            for i in range(0, len(v) - 1, 2):
                cur.append([v[i], height - v[i + 1], 0.0])
        elif cmd == "A":
            for i in range(0, len(v) - 6, 7):
                r, large, sweep, q = v[i], v[i + 3], v[i + 4], (v[i + 5], height - v[i + 6])
                c = float(np.hypot(q[0] - cur[-1][0], q[1] - cur[-1][1]))
                theta = 2.0 * np.arcsin(min(1.0, c / (2.0 * r)))
                theta = 2 * np.pi - theta if large else theta
                cur[-1][2] = float(np.tan((-theta if sweep else theta) / 4.0))
                cur.append([q[0], q[1], 0.0])
        elif cmd == "Z" and cur:
            if len(cur) > 1 and np.hypot(cur[-1][0] - last[0], cur[-1][1] - last[1]) < 1e-9:
                cur.pop()  # the closing point repeats the first
            rings.append(cur)
            cur = []
    if cur:
        rings.append(cur)
    return [np.asarray(r, float) for r in rings if len(r) >= 2]


def svg_path_data(ring: np.ndarray, top: float) -> str:
    """SVG path data of a ring (``Y = top - y``); arcs as ``A`` commands with their radius and flags."""
    def pt(p):
        return f"{p[0]:.4f},{top - p[1]:.4f}"
    parts = [f"M{pt(ring[0])}"]
    n = len(ring)
    for i in range(n):
        q = ring[(i + 1) % n]
        if abs(ring[i, 2]) > TOL:
            _, r, _, theta = arc_of(ring[i, :2], q[:2], ring[i, 2])
            parts.append(f"A{r:.4f},{r:.4f} 0 {int(abs(theta) > np.pi)} {int(theta < 0)} {pt(q)}")
        elif i < n - 1:
            parts.append(f"L{pt(q)}")
    return " ".join(parts) + " Z"
