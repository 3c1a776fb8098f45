"""Predicted shapes: a closed surface of revolution and a closed tube, saved as VTP."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from kirigami.design.shapes import axisymmetric_shape, path_shape
from kirigami.pipeline.design import save_polydata as save


def test_surface_of_revolution_through_the_rows(tmp_path):
    r, z = np.array([50.0, 60.0, 55.0]), np.array([5.0, 20.0, 40.0])
    m = axisymmetric_shape(r, z, 50.0, n_theta=36)
    assert m.n_points == 5 * 36
    assert m.n_open_edges == 0                       # closed: capped at base and top
    rad = np.hypot(m.points[:, 0], m.points[:, 1])
    np.testing.assert_allclose(np.sort(np.unique(np.round(rad, 9))), [50.0, 55.0, 60.0])
    assert m.bounds[4] == 0.0 and m.bounds[5] == 50.0
    assert m.volume > 0                              # outward normals
    save(m, tmp_path / "s.vtp")
    back = pv.read(tmp_path / "s.vtp")
    assert back.n_points == m.n_points and "radius" in back.point_data


def test_tube_along_the_centre_line(tmp_path):
    x, z = np.array([0.0, 1.0, 3.0]), np.array([10.0, 20.0, 29.0])
    m = path_shape(x, z, np.array([5.0, 6.0, 6.0]), n_sides=24)
    assert m.n_points == 4 * 24 and m.n_open_edges == 0
    c = np.array([[0, 0, 0], [0.0, 0, 10], [1, 0, 20], [3, 0, 29]])
    sec = m.points.reshape(4, 24, 3)
    dist = np.linalg.norm(sec - c[:, None, :], axis=-1)
    np.testing.assert_allclose(dist, np.array([5.0, 5, 6, 6])[:, None].repeat(24, 1), rtol=1e-12)
    np.testing.assert_allclose(sec.mean(axis=1), c, atol=1e-9)   # sections centred on the line
    assert np.abs(m.points[:, 1]).max() == pytest.approx(6.0, rel=1e-3)
    save(m, tmp_path / "t.vtp")
    assert pv.read(tmp_path / "t.vtp").n_cells == m.n_cells
