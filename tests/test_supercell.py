"""Supercell FE of strip removal (Fig. S15) on a coarse mesh: the removed area, and a solve against Eq. 8; the strip
table's points: a zero-width strip is the intact cell, a grid point is the supercell table's S15b line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import shapely
import skfem

from coarse import coarse
from kirigami.checks.supercell import compare
from kirigami.models.strip_removal import strip_hoop
from kirigami.geometry.mesh import MeshSizes, SheetMesh, mesh_sheet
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


# --------------------------------------------------------------------------- the strip table (S15b over a grid)

SUPERCELL_CSV = Path(__file__).resolve().parents[1] / "results" / "tables" / "supercell_removal.csv"
STRIP_CSV = SUPERCELL_CSV.with_name("strip_strains.csv")


def _two_cells(one):
    """The one-cell periodic mesh ``one`` tiled twice around (the copy's left nodes merged with the right edge)."""
    m, W = one.mesh, one.width
    n = m.p.shape[1]
    right = np.flatnonzero(np.isclose(m.p[0], W, atol=1e-9))
    left = np.flatnonzero(np.isclose(m.p[0], 0.0, atol=1e-9))
    on_right = {round(float(y), 9): int(i) for i, y in zip(right, m.p[1, right])}
    keep = np.ones(n, bool)
    keep[left] = False
    idx = np.cumsum(keep) - 1 + n
    idx[left] = [on_right[round(float(y), 9)] for y in m.p[1, left]]
    p = np.hstack([m.p, (m.p + np.array([[W], [0.0]]))[:, keep]])
    sub = {k: np.concatenate([v, v + m.t.shape[1]]) for k, v in m.subdomains.items()}
    return SheetMesh(skfem.MeshTri1(p, np.hstack([m.t, idx[m.t]]), _subdomains=sub), 2 * W, one.height, one.periodic_y)


def test_zero_width_strip_supercell_is_the_intact_cell(ccfg):
    # two cells around and no strip: the periodic supercell of two identical cells is the cell itself
    one = supercell.build_mesh(ccfg, 1.0, 0.06, "intact")
    cell = supercell.solve_case(ccfg, 1.0, 0.06, "intact", sheet_mesh=one)
    tiled = supercell.solve_case(ccfg, 1.0, 0.06, "pair", sheet_mesh=_two_cells(one), two_w_e=0.0)
    assert cell["converged"] and tiled["converged"] and tiled["n_cells"] == 2 and tiled["removed"] == []
    # on the cell's own mesh tiled twice: the same discrete problem, the same strains
    assert tiled["eps_z"] == pytest.approx(cell["eps_z"], abs=1e-10)
    assert tiled["eps_phi"] == pytest.approx(cell["eps_phi"], abs=1e-10)
    # the strip table's own point (gmsh meshes the two cells anew): the same up to the mesh (0.13 % here)
    zero = supercell.strip_record(ccfg, 1.0, 0.06, two_w_e=0.0)
    assert zero["converged"] and zero["strip_width_mm"] == 0.0 and zero["removed"] == []
    assert zero["eps_z"] == pytest.approx(cell["eps_z"], rel=3e-3)
    assert zero["eps_phi"] == pytest.approx(cell["eps_phi"], rel=3e-3)


def test_strip_point_is_the_pair_case_of_the_supercell_table(cfg):
    # the study's supercell_removal.csv (default mesh): its S15b (pair) row at (1.0, 0.06) is a strip-table point
    ref = pd.read_csv(SUPERCELL_CSV).set_index(["H_over_L", "delta1_over_L"]).loc[(1.0, 0.06)]
    rec = supercell.strip_record(cfg, 1.0, 0.06)
    assert rec["converged"]
    assert rec["strip_width_mm"] == pytest.approx(ref["strip_width_pair_mm"], abs=1e-12)
    assert rec["eps_phi"] == pytest.approx(ref["eps_phi_pair"], abs=1e-8)
    assert rec["eps_z"] == pytest.approx(ref["eps_z_pair"], abs=1e-8)
    assert set(supercell.STRIP_FIELDS) <= set(rec)


@pytest.mark.skipif(not STRIP_CSV.is_file(), reason="results/tables/strip_strains.csv not built")
def test_strip_table_agrees_with_the_supercell_table_where_they_coincide():
    strip = pd.read_csv(STRIP_CSV).set_index(["H_over_L", "delta1_over_L"])
    sc = pd.read_csv(SUPERCELL_CSV).set_index(["H_over_L", "delta1_over_L"])
    common = strip.index.intersection(sc.index)
    assert len(common) >= 1
    for key in common:
        assert strip.loc[key, "strip_width_mm"] == pytest.approx(sc.loc[key, "strip_width_pair_mm"], abs=1e-9)
        assert strip.loc[key, "eps_phi"] == pytest.approx(sc.loc[key, "eps_phi_pair"], abs=1e-8)
        assert strip.loc[key, "eps_z"] == pytest.approx(sc.loc[key, "eps_z_pair"], abs=1e-8)
