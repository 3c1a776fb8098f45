"""Triangle mesh of a kirigami sheet: gmsh (OCC kernel) to a scikit-fem ``MeshTri1``.

The mesh covers the whole rectangle ``[0, W] x [0, H]`` of a
:class:`~kirigami.geometry.sheet.Sheet`.  The slits (slots of width ``b`` with
semicircular tips, periodic images included, clipped to the rectangle) and the
``removed`` rectangles form the subdomain ``"void"`` (elastomer only); the rest
is ``"plastic"``.  Nodes on ``x = 0`` and ``x = W`` match after a shift by
``W`` (and ``y = 0``, ``y = H`` after a shift by ``H`` if ``periodic_y``), so a
periodic constraint can pair them node by node.

Element size: ``size_slit`` inside the slits and on their edges,
``size_hinge`` within ``b/2`` of every ligament's neck axis (the segment from a
slit tip's apex straight to the neighbouring slit: the slit-wide neck and the
plastic flanking the slit tip) outside the slits' interiors, each growing
linearly with slope ``grading`` (default ``GRADING``) to ``size_panel`` in the
panels (and in the ``removed`` rectangles, away from slits).  Both are gmsh
``Distance`` fields (to the slit edges, to the neck axes: free curves of the
model, meshed in 1D but in no surface) under a ``Threshold``, so the size costs
gmsh one nearest-point search per query however many hinges the sheet has.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import gmsh
import numpy as np
import skfem

from kirigami.geometry.sheet import Sheet, Slit, sheet_slits
from kirigami.files import atomic_path

GRADING = 0.5  # growth of the element size per unit distance from slits and hinges


@dataclass
class SheetMesh:
    """A sheet's mesh; ``mesh.subdomains`` holds ``"plastic"`` and ``"void"`` element indices."""

    mesh: skfem.MeshTri1
    width: float
    height: float
    periodic_y: bool

    @property
    def plastic(self) -> np.ndarray:
        """Boolean mask over elements: True on the plastic."""
        mask = np.zeros(self.mesh.nelements, dtype=bool)
        mask[self.mesh.subdomains["plastic"]] = True
        return mask


@dataclass(frozen=True)
class MeshSizes:
    """Element sizes (mm) of the config's ``mesh`` section, scaled by ``factor`` (mesh convergence, the column)."""

    size_slit: float
    size_panel: float
    size_hinge: float

    @classmethod
    def from_config(cls, mesh: dict, factor: float = 1.0) -> "MeshSizes":
        """``factor x (size_slit_mm, size_panel_mm, size_hinge_mm)`` of the ``mesh`` section."""
        return cls(size_slit=factor * mesh["size_slit_mm"], size_panel=factor * mesh["size_panel_mm"],
                   size_hinge=factor * mesh["size_hinge_mm"])

    def as_kwargs(self) -> dict[str, float]:
        """The keyword arguments of :func:`mesh_sheet`."""
        return {"size_slit": self.size_slit, "size_panel": self.size_panel, "size_hinge": self.size_hinge}


def mesh_sheet(
    sheet: Sheet,
    size_slit: float,
    size_panel: float,
    size_hinge: float,
    periodic_y: bool = True,
    removed: list[tuple[float, float, float, float]] = (),
    *,
    grading: float = GRADING,
) -> SheetMesh:
    """Mesh ``sheet`` (sizes in mm); see the module docstring.

    ``removed`` are rectangles ``(x0, y0, x1, y1)`` whose plastic is cut away
    (they become ``"void"``); like the slits they repeat periodically, so one
    crossing ``x = 0`` also cuts at ``x = W``.  ``grading`` is the growth of
    the element size per mm of distance from the slit edges and hinge necks.
    """
    sizes = (size_slit, size_panel, size_hinge, grading)
    for name, value in zip(("size_slit", "size_panel", "size_hinge", "grading"), sizes):
        if not (np.isfinite(value) and value > 0):
            raise ValueError(f"{name} = {value} is not allowed: it must be positive and finite")
    for rect in removed:
        x0, y0, x1, y1 = rect
        if not (np.all(np.isfinite(rect)) and x1 > x0 and y1 > y0):
            raise ValueError(f"removed rectangle {rect} is not allowed: it must be (x0, y0, x1, y1), "
                             "x0 < x1, y0 < y1")
    W, Ht = sheet.width, sheet.height
    slits = sheet_slits(sheet, periodic_y)
    cuts = _periodic_images(removed, W, Ht, periodic_y)
    with _gmsh_session():
        occ = gmsh.model.occ
        domain = occ.addRectangle(0.0, 0.0, 0.0, W, Ht)
        slots = [_add_slot(occ, s) for s in slits]
        rects = [occ.addRectangle(x0, y0, 0.0, x1 - x0, y1 - y0) for x0, y0, x1, y1 in cuts]
        _, children = occ.fragment([(2, domain)], [(2, tag) for tag in slots + rects])
        inside = {tag for _, tag in children[0]}
        void = {tag for piece in children[1:] for _, tag in piece} & inside
        slit_faces = {tag for piece in children[1 : 1 + len(slots)] for _, tag in piece} & inside
        occ.remove([(2, tag) for _, tag in occ.getEntities(2) if tag not in inside], recursive=True)
        necks = [occ.addLine(occ.addPoint(x0, y0, 0.0), occ.addPoint(x1, y1, 0.0))
                 for x0, y0, x1, y1 in _neck_axes(slits)]
        occ.synchronize()
        edges = _set_periodic(W, Ht, periodic_y, exclude=set(necks))
        slit_curves = sorted(
            {abs(c) for _, c in gmsh.model.getBoundary([(2, s) for s in sorted(slit_faces)], oriented=False)}
            - edges
        )
        _set_sizes(sorted(slit_faces), slit_curves, necks, slits[0].b / 2, *sizes)
        gmsh.model.addPhysicalGroup(2, sorted(inside - void), name="plastic")
        gmsh.model.addPhysicalGroup(2, sorted(void), name="void")
        gmsh.model.mesh.generate(2)
        p, t, plastic = _triangles()
    mesh = skfem.MeshTri1(p, t, sort_t=False)  # keep the counter-clockwise node order
    mesh = mesh.with_subdomains({"plastic": np.flatnonzero(plastic), "void": np.flatnonzero(~plastic)})
    return SheetMesh(mesh=mesh, width=W, height=Ht, periodic_y=periodic_y)


def save_mesh(path, sm: SheetMesh) -> None:
    """Write ``sm`` as ``.npz`` (``p``, ``t``, ``plastic`` mask, ``width``, ``height``, ``periodic_y``)."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(
                f, p=sm.mesh.p, t=sm.mesh.t, plastic=sm.plastic,
                width=sm.width, height=sm.height, periodic_y=sm.periodic_y,
            )


def load_mesh(path) -> SheetMesh:
    """Read a mesh written by :func:`save_mesh`."""
    with np.load(path) as d:
        plastic = d["plastic"]
        mesh = skfem.MeshTri1(d["p"], d["t"], sort_t=False).with_subdomains(
            {"plastic": np.flatnonzero(plastic), "void": np.flatnonzero(~plastic)}
        )
        return SheetMesh(mesh, float(d["width"]), float(d["height"]), bool(d["periodic_y"]))


@contextlib.contextmanager
def _gmsh_session():
    """A fresh gmsh model, quiet and single-threaded; gmsh is finalised on the way out, error or not.

    If the caller already holds a gmsh session it is reused (only the model is removed).
    """
    owner = not gmsh.isInitialized()
    if owner:
        gmsh.initialize(readConfigFiles=False, interruptible=False)  # no SIGINT handler
    try:
        for name, value in (
            ("General.Terminal", 0), ("General.NumThreads", 1), ("Mesh.MeshSizeFromPoints", 0),
            ("Mesh.MeshSizeExtendFromBoundary", 0), ("Mesh.MeshSizeFromCurvature", 0),
        ):
            gmsh.option.setNumber(name, value)
        gmsh.model.add("kirigami_sheet")
        yield
    finally:
        if owner:
            gmsh.finalize()
        else:
            gmsh.model.remove()


def _add_slot(occ, s: Slit) -> int:
    """A slot: two straight sides and two semicircular tips (through their apex points)."""
    r = s.b / 2
    p0, p1 = np.array([s.x0, s.y0]), np.array([s.x1, s.y1])
    d = (p1 - p0) / np.linalg.norm(p1 - p0)
    n = np.array([-d[1], d[0]])

    def point(q):
        return occ.addPoint(q[0], q[1], 0.0)

    a, b_, e, f = point(p0 - r * n), point(p1 - r * n), point(p1 + r * n), point(p0 + r * n)
    apex1, apex0 = point(p1 + r * d), point(p0 - r * d)
    curves = [
        occ.addLine(a, b_), occ.addCircleArc(b_, apex1, e, center=False),
        occ.addLine(e, f), occ.addCircleArc(f, apex0, a, center=False),
    ]
    occ.remove([(0, apex1), (0, apex0)])  # construction points only
    return occ.addPlaneSurface([occ.addCurveLoop(curves)])


def _periodic_images(rects, W: float, Ht: float, periodic_y: bool) -> list[tuple[float, float, float, float]]:
    """The rectangles and their periodic images that overlap or touch the domain (so cuts match across edges)."""
    shifts_y = (-Ht, 0.0, Ht) if periodic_y else (0.0,)
    out = []
    for x0, y0, x1, y1 in rects:
        for dx in (-W, 0.0, W):
            for dy in shifts_y:
                if x1 + dx >= 0 and x0 + dx <= W and y1 + dy >= 0 and y0 + dy <= Ht:
                    out.append((x0 + dx, y0 + dy, x1 + dx, y1 + dy))
    return out


def _set_periodic(W: float, Ht: float, periodic_y: bool, exclude: set[int] = frozenset()) -> set[int]:
    """Pair each boundary curve on ``x = W`` (``y = H``) with its translate on ``x = 0`` (``y = 0``).

    Returns the tags of all curves on the domain's edges; the curves ``exclude`` (the free neck axes)
    are never edges.
    """
    eps = 1e-6 * max(W, Ht)

    def on_line(x0, y0, x1, y1):
        box = (x0 - eps, y0 - eps, -eps, x1 + eps, y1 + eps, eps)
        return [tag for _, tag in gmsh.model.getEntitiesInBoundingBox(*box, dim=1) if tag not in exclude]

    pairs = [
        ((W, 0.0), on_line(0, 0, 0, Ht), on_line(W, 0, W, Ht)),
        ((0.0, Ht), on_line(0, 0, W, 0), on_line(0, Ht, W, Ht)),
    ]
    edges = {tag for _, masters, slaves in pairs for tag in masters + slaves}
    for (dx, dy), masters, slaves in pairs[: 2 if periodic_y else 1]:
        if len(masters) != len(slaves):
            raise RuntimeError(f"{len(masters)} boundary curves cannot pair with {len(slaves)} "
                               f"(shift {dx:g}, {dy:g})")
        boxes = {m: np.array(gmsh.model.getBoundingBox(1, m)) for m in masters}
        matched = []
        for s in slaves:
            target = np.array(gmsh.model.getBoundingBox(1, s)) - [dx, dy, 0.0, dx, dy, 0.0]
            hits = [m for m, box in boxes.items() if np.allclose(box, target, rtol=0.0, atol=eps)]
            if len(hits) != 1:
                raise RuntimeError(f"boundary curve {s} has no periodic partner (shift {dx:g}, {dy:g})")
            matched.append(hits[0])
        affine = [1, 0, 0, dx, 0, 1, 0, dy, 0, 0, 1, 0, 0, 0, 0, 1]
        gmsh.model.mesh.setPeriodic(1, slaves, matched, affine)
    return edges


def _neck_axes(slits: list[Slit]) -> list[tuple[float, float, float, float]]:
    """The ligament necks' axes ``(x0, y0, x1, y1)``: from each slit tip's apex straight on to the nearest
    other slit (every point of the slit-wide neck is within ``b/2`` of its axis)."""
    P0 = np.array([[s.x0, s.y0] for s in slits])
    P1 = np.array([[s.x1, s.y1] for s in slits])
    r = slits[0].b / 2
    axes = []
    for k in range(len(slits)):
        d = (P1[k] - P0[k]) / np.linalg.norm(P1[k] - P0[k])
        for tip, sign in ((P1[k], 1.0), (P0[k], -1.0)):
            apex = tip + sign * r * d
            gap = _distance_to_segments(apex, P0, P1) - r
            gap[k] = np.inf
            axes.append((*apex, *(apex + sign * gap.min() * d)))
    return axes


def _distance_to_segments(q: np.ndarray, P0: np.ndarray, P1: np.ndarray) -> np.ndarray:
    seg = P1 - P0
    s = np.clip(np.einsum("ij,ij->i", q - P0, seg) / np.einsum("ij,ij->i", seg, seg), 0.0, 1.0)
    return np.linalg.norm(q - (P0 + s[:, None] * seg), axis=1)


def _set_sizes(slit_faces, slit_curves, neck_curves, neck_radius, size_slit, size_panel, size_hinge, grading) -> None:
    """Background size: the min of ``size_slit`` in the slits, a distance threshold on their edges
    (``size_slit`` on them, ``+ grading`` per mm off), and, outside the slits' interiors, one on the neck
    axes (``size_hinge`` within ``neck_radius``, ``+ grading`` per mm beyond), all capped at ``size_panel``.

    Within ``neck_radius`` of the axis lie the neck's rectangle, the slit edge where it meets it and the
    plastic flanking each slit tip; the half-discs beyond the axis ends reach into the slit tips, where
    ``Max`` with a constant ``size_slit`` in the slits' interiors (0 elsewhere) keeps ``size_slit``."""
    field = gmsh.model.mesh.field

    def add(kind, **values):
        tag = field.add(kind)
        for name, value in values.items():
            (field.setNumbers if isinstance(value, list) else field.setNumber)(tag, name, value)
        return tag

    def sampling(curves, size):
        return int(np.ceil(4 * max(gmsh.model.occ.getMass(1, c) for c in curves) / size)) + 1

    slit_dist = add("Distance", CurvesList=slit_curves, Sampling=sampling(slit_curves, size_slit))
    neck_dist = add("Distance", CurvesList=list(neck_curves), Sampling=sampling(neck_curves, size_hinge))
    neck = add("Threshold", InField=neck_dist, SizeMin=size_hinge, SizeMax=size_panel, DistMin=neck_radius,
               DistMax=neck_radius + max(size_panel - size_hinge, 0.0) / grading)
    fields = [
        add("Constant", SurfacesList=slit_faces, VIn=size_slit, VOut=size_panel, IncludeBoundary=1),
        add("Threshold", InField=slit_dist, SizeMin=size_slit, SizeMax=size_panel, DistMin=0.0,
            DistMax=max(size_panel - size_slit, 0.0) / grading),
        add("Max", FieldsList=[neck, add("Constant", SurfacesList=slit_faces, VIn=size_slit, VOut=0.0,
                                           IncludeBoundary=0)]),
    ]
    field.setAsBackgroundMesh(add("Min", FieldsList=fields))


def _triangles() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nodes ``p`` (2, n) used by triangles, counter-clockwise triangles ``t`` (3, m), plastic mask (m,).

    Plastic triangles come first, then void; nodes in gmsh's (deterministic) tag order.
    """
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    order = np.argsort(tags)
    tags, xyz = tags[order], xyz.reshape(-1, 3)[order, :2]
    groups = {gmsh.model.getPhysicalName(2, g): g for _, g in gmsh.model.getPhysicalGroups(2)}
    conn, plastic = [], []
    for name in ("plastic", "void"):
        for surface in gmsh.model.getEntitiesForPhysicalGroup(2, groups[name]):
            _, nodes = gmsh.model.mesh.getElementsByType(2, surface)  # 3-node triangles
            conn.append(nodes.reshape(-1, 3))
            plastic.append(np.full(len(conn[-1]), name == "plastic"))
    conn = np.concatenate(conn)
    used = np.unique(conn)
    p = xyz[np.searchsorted(tags, used)].T.copy()
    t = np.ascontiguousarray(np.searchsorted(used, conn).T)
    x, y = p[:, t]
    area2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
    t[1:, area2 < 0] = t[2:0:-1, area2 < 0]
    return p, t, np.concatenate(plastic)
