"""The sheet mesh: periodic node pairs, exact areas, slits resolved, ring/column sheets, I/O, determinism."""

from __future__ import annotations

import threading

import gmsh
import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, box

from kirigami.geometry import mesh as kmesh
from kirigami.geometry.sheet import Sheet, sheet_slits, unit_cell
from kirigami.geometry.mesh import load_mesh, mesh_sheet, save_mesh

L, B, D2 = 12.0, 0.3, 0.36
COARSE = dict(size_slit=0.15, size_panel=1.5, size_hinge=0.15)


def signed_areas(m) -> np.ndarray:
    x, y = m.p[:, m.t]
    return 0.5 * ((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]))


def edge_lengths(m) -> np.ndarray:
    """(3, n_elements) lengths of each triangle's edges."""
    return np.linalg.norm(m.p[:, m.t] - m.p[:, m.t[[1, 2, 0]]], axis=0)


def exact_void(sheet, periodic_y, removed=()) -> float:
    """Area of the slots (and removed rectangles) clipped to the sheet, by shapely."""
    shapes = [LineString([(s.x0, s.y0), (s.x1, s.y1)]).buffer(s.b / 2, quad_segs=64)
              for s in sheet_slits(sheet, periodic_y)]
    shapes += [box(*r) for r in removed]
    return shapely.union_all(shapes).intersection(box(0, 0, sheet.width, sheet.height)).area


def ring_sheet() -> Sheet:
    return Sheet(L=L, b=B, delta2=D2, H=np.array([6.0]), delta1=np.array([[2.16] + [0.36] * 7]))


def column_sheet() -> Sheet:
    return Sheet(L=L, b=B, delta2=D2, H=np.array([6.0, 12.0, 9.0]), delta1=np.array([[0.36], [1.2], [0.24]]))


@pytest.fixture(scope="module")
def cells():
    """Unit cells at the grid's corners (narrow and wide delta1), coarse sizes."""
    return {
        (H, d1): (unit_cell(L, H, d1, D2, B), mesh_sheet(unit_cell(L, H, d1, D2, B), **COARSE))
        for H, d1 in ((6.0, 0.24), (24.0, 2.16))
    }


def assert_periodic_pairs(sm, axis: int) -> None:
    """Every node on the low edge has a partner on the high edge at the same other coordinate."""
    p, length = sm.mesh.p, (sm.width, sm.height)[axis]
    other = p[1 - axis]
    low = np.sort(other[np.abs(p[axis]) < 1e-9])
    high = np.sort(other[np.abs(p[axis] - length) < 1e-9])
    assert low.size > 2 and low.size == high.size
    np.testing.assert_allclose(low, high, rtol=0, atol=1e-9)


def test_periodic_nodes(cells):
    for _, sm in cells.values():
        assert_periodic_pairs(sm, 0)
        assert_periodic_pairs(sm, 1)
        corners = [(0, 0), (sm.width, 0), (0, sm.height), (sm.width, sm.height)]
        for c in corners:
            assert np.min(np.hypot(sm.mesh.p[0] - c[0], sm.mesh.p[1] - c[1])) < 1e-12


def test_areas_and_orientation(cells):
    for (H, _), (sheet, sm) in cells.items():
        m = sm.mesh
        a = signed_areas(m)
        assert (a > 0).all(), "triangles must be counter-clockwise"
        assert np.unique(m.t).size == m.nvertices, "every node is used"
        assert a.sum() == pytest.approx(L * H, rel=1e-12)
        void = a[m.subdomains["void"]].sum()
        assert void == pytest.approx(exact_void(sheet, True), rel=0.01)
        plastic = a[m.subdomains["plastic"]].sum()
        assert plastic == pytest.approx(L * H - void, rel=1e-12)
        assert np.union1d(m.subdomains["plastic"], m.subdomains["void"]).size == m.nelements
        assert np.intersect1d(m.subdomains["plastic"], m.subdomains["void"]).size == 0


def test_slits_and_hinges_resolved(cells):
    """No edge spans a slit (so >= 2 elements across b) nor the narrowest hinge neck (delta1 = 0.24)."""
    for (H, d1), (_, sm) in cells.items():
        m = sm.mesh
        e = edge_lengths(m)
        assert e[:, m.subdomains["void"]].max() < B
        # neck of the middle horizontal slit's right tip: from its apex to the vertical slit on x = L
        apex = L - B / 2 - d1
        c = m.p[:, m.t].mean(axis=1)
        neck = sm.plastic & (c[0] > apex) & (c[0] < L - B / 2) & (np.abs(c[1] - H / 2) < B / 2)
        assert neck.sum() >= 2
        if d1 < 0.3:
            assert e[:, neck].max() < d1


@pytest.mark.parametrize("H, d1", [(6.0, 0.24), (24.0, 2.16)])
def test_hinge_necks_get_the_hinge_size(H, d1):
    """Every element in a neck (a short one, whose axis is its middle point, and a long one) is near
    ``size_hinge``, and the size grows with slope ``grading`` away from the necks."""
    fine = dict(size_slit=0.15, size_panel=1.5, size_hinge=0.05)
    sm = mesh_sheet(unit_cell(L, H, d1, D2, B), **fine)
    m, e = sm.mesh, edge_lengths(sm.mesh)
    c = m.p[:, m.t].mean(axis=1)
    apex = L - B / 2 - d1  # the middle horizontal slit's right tip, its neck to the vertical slit on x = L
    neck = sm.plastic & (c[0] > apex) & (c[0] < L - B / 2) & (np.abs(c[1] - H / 2) < B / 2)
    assert neck.sum() >= 4 and e[:, neck].max() < 2 * fine["size_hinge"]
    # a panel point 1 mm from every slit and neck: slit size + 0.5 per mm, not the hinge size
    panel = sm.plastic & (np.abs(c[0] - L / 2) < 0.3) & (np.abs(c[1] - (H / 2 + 1.0 + B / 2)) < 0.2)
    assert panel.any() and np.median(e[:, panel]) > 2 * fine["size_hinge"]


def test_ring_sheet():
    sheet = ring_sheet()
    sm = mesh_sheet(sheet, **COARSE)
    assert (sm.width, sm.height) == (8 * L, 6.0)
    assert_periodic_pairs(sm, 0)
    assert_periodic_pairs(sm, 1)
    a = signed_areas(sm.mesh)
    assert a[sm.mesh.subdomains["void"]].sum() == pytest.approx(exact_void(sheet, True), rel=0.01)


def test_column_sheet_with_removed_strip():
    sheet = column_sheet()
    removed = [(4.0, 8.0, 6.5, 15.0)]  # crosses the vertical slit on x = L/2 and the horizontal one on y = 12
    plain = mesh_sheet(sheet, periodic_y=False, **COARSE)
    cut = mesh_sheet(sheet, periodic_y=False, removed=removed, **COARSE)
    assert cut.height == plain.height == 27.0 and not cut.periodic_y
    assert_periodic_pairs(cut, 0)
    for sm, rects in ((plain, ()), (cut, removed)):
        a = signed_areas(sm.mesh)
        assert a.sum() == pytest.approx(L * 27.0, rel=1e-12)
        assert a[sm.mesh.subdomains["void"]].sum() == pytest.approx(exact_void(sheet, False, rects), rel=0.01)
    # the whole removed rectangle is void
    c = cut.mesh.p[:, cut.mesh.t].mean(axis=1)
    inside = (c[0] > 4.0) & (c[0] < 6.5) & (c[1] > 8.0) & (c[1] < 15.0)
    assert inside.any() and not cut.plastic[inside].any()


def test_removed_rectangle_wraps_around():
    sheet = unit_cell(L, 12.0, 0.36, D2, B)
    sm = mesh_sheet(sheet, removed=[(-1.0, 3.0, 1.0, 5.0)], **COARSE)
    assert_periodic_pairs(sm, 0)
    images = [(0.0, 3.0, 1.0, 5.0), (L - 1.0, 3.0, L, 5.0)]
    a = signed_areas(sm.mesh)
    assert a[sm.mesh.subdomains["void"]].sum() == pytest.approx(exact_void(sheet, True, images), rel=0.01)
    # a strip whose edges lie on the boundary (x = 0, y = 0 and y = H) still meshes periodically
    strip = [(0.0, 0.0, 2.0, 12.0)]
    sm = mesh_sheet(sheet, removed=strip, **COARSE)
    assert_periodic_pairs(sm, 0)
    assert_periodic_pairs(sm, 1)
    a = signed_areas(sm.mesh)
    assert a[sm.mesh.subdomains["void"]].sum() == pytest.approx(exact_void(sheet, True, strip), rel=0.01)


def test_save_load_round_trip(cells, tmp_path):
    _, sm = cells[(6.0, 0.24)]
    path = tmp_path / "sub" / "cell.npz"
    save_mesh(path, sm)
    back = load_mesh(path)
    np.testing.assert_array_equal(back.mesh.p, sm.mesh.p)
    np.testing.assert_array_equal(back.mesh.t, sm.mesh.t)
    for name in ("plastic", "void"):
        np.testing.assert_array_equal(back.mesh.subdomains[name], sm.mesh.subdomains[name])
    assert (back.width, back.height, back.periodic_y) == (sm.width, sm.height, sm.periodic_y)
    assert list(path.parent.iterdir()) == [path]  # no temporary left behind


def test_deterministic_and_thread_safe(cells):
    sheet, sm = cells[(6.0, 0.24)]
    again = mesh_sheet(sheet, **COARSE)
    out = {}
    worker = threading.Thread(target=lambda: out.setdefault("sm", mesh_sheet(sheet, **COARSE)))
    worker.start()
    worker.join()
    for other in (again, out["sm"]):
        assert other.mesh.p.tobytes() == sm.mesh.p.tobytes()
        assert other.mesh.t.tobytes() == sm.mesh.t.tobytes()
        np.testing.assert_array_equal(other.plastic, sm.plastic)


def test_gmsh_finalised_after_error(monkeypatch):
    sheet = unit_cell(L, 6.0, 0.36, D2, B)

    def broken(*args, **kwargs):
        raise RuntimeError("size field failed")

    monkeypatch.setattr(kmesh, "_set_sizes", broken)
    with pytest.raises(RuntimeError, match="size field failed"):
        mesh_sheet(sheet, **COARSE)
    assert not gmsh.isInitialized()
    monkeypatch.undo()
    assert mesh_sheet(sheet, **COARSE).mesh.nelements > 0  # and it works again
    assert not gmsh.isInitialized()


@pytest.mark.parametrize(
    "kwargs, word",
    [(dict(size_slit=0.0), "size_slit"), (dict(size_panel=np.nan), "size_panel"),
     (dict(removed=[(1.0, 1.0, 1.0, 2.0)]), "removed")],
)
def test_bad_input_refused(kwargs, word):
    sheet = unit_cell(L, 6.0, 0.36, D2, B)
    with pytest.raises(ValueError, match=word):
        mesh_sheet(sheet, **{**COARSE, **kwargs})
    assert not gmsh.isInitialized()
