"""The inflated shape a design predicts, as a closed pyvista surface.

* Axisymmetric: the surface of revolution about ``z`` through the profile
  ``(r^0, 0), (r^i, z^i)..., (r^{n-1}, z_top)`` (the rows' mid-heights, with
  the first and last rows' radii carried to the base and the top), capped at
  both ends.
* Path: a tube along the centre line ``(0, 0), (x^i, z^i)...`` in the
  ``x-z`` plane (``y = 0``), circular sections normal to the line, radius per
  point (the row's ``R (1 + eps_phi)``), capped at both ends.

Both carry the point array ``radius`` (mm) for colouring.  Built, not saved (the pipeline saves).
"""

from __future__ import annotations

import numpy as np
import pyvista as pv


def rings_to_polydata(rings: np.ndarray, radius: np.ndarray) -> pv.PolyData:
    """``rings[k, j]``: point ``j`` of section ``k``; quads between sections, n-gon caps."""
    n_sec, n_ang, _ = rings.shape
    pts = rings.reshape(-1, 3)
    k, j = np.meshgrid(np.arange(n_sec - 1), np.arange(n_ang), indexing="ij")
    a = k * n_ang + j
    b = k * n_ang + (j + 1) % n_ang
    quads = np.stack([np.full(a.size, 4), a.ravel(), b.ravel(), (b + n_ang).ravel(), (a + n_ang).ravel()], axis=1)
    bottom = np.r_[n_ang, np.arange(n_ang)[::-1]]
    top = np.r_[n_ang, (n_sec - 1) * n_ang + np.arange(n_ang)]
    faces = np.concatenate([quads.ravel(), bottom, top])
    mesh = pv.PolyData(pts, faces)
    mesh.point_data["radius"] = np.repeat(radius, n_ang)
    return mesh


def revolution_surface(r, z, n_theta: int = 72) -> pv.PolyData:
    """Surface of revolution of the profile ``(r_k, z_k)`` about the ``z`` axis."""
    r, z = np.asarray(r, float), np.asarray(z, float)
    t = np.linspace(0.0, 2 * np.pi, n_theta, endpoint=False)
    rings = np.stack([r[:, None] * np.cos(t), r[:, None] * np.sin(t), np.repeat(z[:, None], n_theta, 1)], axis=-1)
    return rings_to_polydata(rings, r)


def axisymmetric_shape(r_rows, z_rows, z_top: float, n_theta: int = 72) -> pv.PolyData:
    """The predicted balloon of an axisymmetric design, base at ``z = 0``."""
    r_rows, z_rows = np.asarray(r_rows, float), np.asarray(z_rows, float)
    r = np.r_[r_rows[0], r_rows, r_rows[-1]]
    z = np.r_[0.0, z_rows, z_top]
    return revolution_surface(r, z, n_theta)


def tube_surface(x, z, radius, n_sides: int = 48) -> pv.PolyData:
    """Tube along the planar centre line ``(x_k, 0, z_k)`` with section radius ``radius_k``."""
    c = np.stack([np.asarray(x, float), np.zeros(len(x)), np.asarray(z, float)], axis=1)
    radius = np.broadcast_to(np.asarray(radius, float), (len(c),))
    tang = np.gradient(c, axis=0)
    tang /= np.linalg.norm(tang, axis=1, keepdims=True)
    e_y = np.array([0.0, 1.0, 0.0])
    nrm = np.cross(e_y, tang)  # in the x-z plane, normal to the line
    t = np.linspace(0.0, 2 * np.pi, n_sides, endpoint=False)
    rings = c[:, None, :] + radius[:, None, None] * (np.cos(t)[None, :, None] * nrm[:, None, :]
                                                     + np.sin(t)[None, :, None] * e_y[None, None, :])
    return rings_to_polydata(rings, radius)


def path_shape(x_rows, z_rows, radius_rows, n_sides: int = 48) -> pv.PolyData:
    """The predicted balloon of a path design: the tube from the base ``(0, 0)`` through the rows' tops."""
    x = np.r_[0.0, np.asarray(x_rows, float)]
    z = np.r_[0.0, np.asarray(z_rows, float)]
    radius_rows = np.asarray(radius_rows, float)
    return tube_surface(x, z, np.r_[radius_rows[0], radius_rows], n_sides)
