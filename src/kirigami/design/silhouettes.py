"""The squash's outline in its bending plane (bulb profile mirrored, union the neck's tube) and its mismatch.

The mismatch compared (``silhouette_mm``): the mean of the two mean distances between the predicted and the
target outlines, each sampled every 0.5 mm; beside it the bulb profile's, the neck centre line's and the neck
radius' own distances and the outlines' intersection over union.
"""

from __future__ import annotations

import numpy as np
import shapely

from kirigami.design.forward import polyline_distance
from kirigami.design.neck import SquashShape
from kirigami.inputs.targets import SquashTarget


def _tube_polygon(line: np.ndarray, radius: np.ndarray) -> shapely.Geometry:
    """Planar silhouette of a tube: discs at the vertices and the trapezoids between them."""
    parts = [shapely.Point(p).buffer(r, quad_segs=16) for p, r in zip(line, radius)]
    for (a, b), (ra, rb) in zip(zip(line[:-1], line[1:]), zip(radius[:-1], radius[1:])):
        t = (b - a) / max(np.linalg.norm(b - a), 1e-12)
        n = np.array([-t[1], t[0]])
        parts.append(shapely.Polygon([a + ra * n, b + rb * n, b - rb * n, a - ra * n]))
    return shapely.union_all(parts)


def _profile_polygon(profile: np.ndarray) -> shapely.Polygon:
    r, z = profile.T
    return shapely.Polygon(np.vstack([np.column_stack([r, z]), np.column_stack([-r, z])[::-1]]))


def silhouette(profile: np.ndarray, neck_line: np.ndarray, neck_radius: np.ndarray) -> shapely.Geometry:
    """The squash's outline in the bending plane: the bulb's profile mirrored, union the neck's tube."""
    return shapely.union_all([_profile_polygon(profile), _tube_polygon(neck_line, neck_radius)])


def target_silhouette(t: SquashTarget) -> shapely.Geometry:
    """The target's outline (:func:`silhouette` of its bulb profile and neck)."""
    return silhouette(t.bulb.points, t.neck_in_frame, t.neck_radius)


def predicted_silhouette(s: SquashShape) -> shapely.Geometry:
    """A predicted squash's outline; the neck's first vertex (the bulb's top) has the first row's radius."""
    line = s.neck_centre_line()
    return silhouette(s.bulb_profile(), line, np.r_[s.neck_radius[0], s.neck_radius])


def _outline(poly: shapely.Geometry) -> shapely.LineString:
    g = poly if isinstance(poly, shapely.Polygon) else max(poly.geoms, key=lambda p: p.area)
    return shapely.LineString(g.exterior.coords)


def _mean_distance(src: shapely.LineString, dst: shapely.LineString, step: float) -> float:
    s = np.arange(0.0, src.length, step)
    return float(shapely.distance(shapely.line_interpolate_point(src, s), dst).mean())


def silhouette_mismatch(a: shapely.Geometry, b: shapely.Geometry, step: float = 0.5) -> float:
    """Mean of the mean distances, each outline sampled every ``step`` mm, to the other outline (mm)."""
    la, lb = _outline(a), _outline(b)
    return 0.5 * (_mean_distance(la, lb, step) + _mean_distance(lb, la, step))


def _two_way_mean(a: np.ndarray, b: np.ndarray) -> float:
    """Mean of the mean distances of ``a``'s points to polyline ``b`` and of ``b``'s to ``a`` (mm)."""
    return 0.5 * float(polyline_distance(a, b).mean() + polyline_distance(b, a).mean())


def mismatch_record(s: SquashShape, target: SquashTarget) -> dict:
    """The mismatch measures of a squash: silhouette (the one compared), bulb profile, neck radius."""
    tgt = target_silhouette(target)
    pred = predicted_silhouette(s)
    r_t = s.neck_target_radius(target)
    return {"silhouette_mm": silhouette_mismatch(pred, tgt),
            "bulb_profile_mm": _two_way_mean(target.bulb.points, s.bulb_profile()),
            "neck_centre_line_mm": _two_way_mean(target.neck_in_frame, s.neck_centre_line()),
            "neck_radius_mean_abs_mm": float(np.abs(s.neck_radius - r_t).mean()),
            "neck_radius_tip_error_mm": float(s.neck_radius[-1] - r_t[-1]),
            "height_error_mm": float(s.z_top - target.joint_z), "iou": float(pred.intersection(tgt).area / pred.union(tgt).area)}
