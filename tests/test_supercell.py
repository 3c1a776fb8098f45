"""Supercell FE of strip removal (Fig. S15) on a coarse mesh: the removed area, and a solve against Eq. 8."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from coarse import coarse
from kirigami.checks.supercell import compare
from kirigami.design.strip_rows import strip_hoop
from kirigami.geometry.mesh import MeshSizes, mesh_sheet
from kirigami.geometry.sheet import sheet_slits
from kirigami.models import supercell


@pytest.fixture
def ccfg(cfg):
    return coarse(cfg)


def _void_shapely(sheet, removed):
    dom = shapely.box(0, 0, sheet.width, sheet.height)
    slots = [shapely.LineString([(s.x0, s.y0), (s.x1, s.y1)]).buffer(s.b / 2, quad_segs=32) for s in sheet_slits(sheet)]
    return shapely.union_all(slots + [shapely.box(*r) for r in removed]).intersection(dom)


def test_supercell_mesh_removes_2_w_e_H(ccfg):
    H_over_L, d = 1.0, 0.06
    sheet, removed, w_e = supercell.case_geometry(ccfg, H_over_L, d, "pair")
    H, L = sheet.height, sheet.L
    (x0, y0, x1, y1), = removed
    assert (x1 - x0) * (y1 - y0) == pytest.approx(2 * w_e * H, rel=1e-12)
    assert w_e == pytest.approx((L / 2 - 2 * d * L) / 2)
    with_strip = supercell.build_mesh(ccfg, H_over_L, d, "pair")
    without = mesh_sheet(sheet, periodic_y=True, **MeshSizes.from_config(ccfg["mesh"]).as_kwargs())
    # the plastic taken away is the strip less the slits it covers (straight edges: exact up to the slits' arcs)
    strip = shapely.box(*removed[0])
    expected = strip.area - strip.intersection(_void_shapely(sheet, [])).area
    got = supercell.removed_area(with_strip) - supercell.removed_area(without)
    assert got == pytest.approx(expected, rel=2e-3)
    assert supercell.removed_area(with_strip) == pytest.approx(_void_shapely(sheet, removed).area, rel=2e-3)
    # the strip is elastomer only, and periodic: its nodes on y = 0 and y = H pair up
    m = with_strip.mesh
    void_nodes = np.unique(m.t[:, ~with_strip.plastic])
    xs = m.p[0, void_nodes]
    assert np.any((xs > x0 + 0.5) & (xs < x1 - 0.5))
    assert not np.any(with_strip.plastic[np.flatnonzero(
        (m.p[0, m.t].mean(0) > x0 + 1e-6) & (m.p[0, m.t].mean(0) < x1 - 1e-6))])


def test_supercell_strip_softens_the_cell_as_eq8_says_roughly(ccfg):
    recs = [supercell.solve_case(ccfg, 1.0, 0.06, c) for c in ("intact", "cell")]
    assert all(r["converged"] for r in recs)
    ccfg = {**ccfg, "removal": {**ccfg["removal"], "n_phi": 16}}
    frame = compare(recs, ccfg)
    r = frame.iloc[0]
    eps_e = float(strip_hoop(ccfg, 16 * 12.0 / (2 * np.pi))(r["eps_z_intact"]))
    # the strip stretches the cell far past the kirigami, towards (not past) the bare strip
    assert r["eps_phi_intact"] < r["eps_tot_eq8"] < r["eps_phi_cell"] < eps_e
    assert r["eps_z_cell"] > r["eps_z_intact"]  # the wider balloon pulls harder on its caps
