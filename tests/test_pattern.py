"""The SVG cut file: parses, true size in mm, the expected slits, stiff cells where they belong."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from design_tables import write_ring_table
from kirigami.design.designs import Design
from kirigami.design.optimisers import Run
from kirigami.design.problems import PathProblem
from kirigami.inputs.sections import Geometry
from kirigami.geometry.sheet import Sheet, Slit, sheet_slits
from kirigami.geometry.cut_file import slot_path, write_svg
from kirigami.inputs.tables import load_ring_table
from kirigami.inputs.targets import Target

NS = {"svg": "http://www.w3.org/2000/svg"}
L, B, D2 = 12.0, 0.3, 0.36
GEOMETRY = {"L_mm": L, "slit_width_mm": B, "delta2_over_L": 0.03}


def _sheet(H=(6.0, 9.0), n_cols=3, d1=1.2):
    return Sheet(L=L, b=B, delta2=D2, H=np.array(H), delta1=np.full((len(H), n_cols), d1))


def _coords(d: str) -> np.ndarray:
    return np.array([(float(a), float(b)) for a, b in re.findall(r"(-?\d+(?:\.\d+)?),(-?\d+(?:\.\d+)?)", d)])


def test_svg_parses_with_true_size_and_the_expected_slits(tmp_path):
    sheet = _sheet()
    n = write_svg(sheet, tmp_path / "cut.svg")
    root = ET.parse(tmp_path / "cut.svg").getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert root.get("width") == "36mm" and root.get("height") == "15mm"
    assert root.get("viewBox") == "0 0 36 15"
    slits = root.findall(".//svg:g[@id='slits']/svg:path", NS)
    # a sheet of n_r rows x n_c cells, clipped to itself, has (2 n_r + 1)(2 n_c + 1) slit pieces:
    # per row boundary n_c + 1 horizontal (the one on the seam x = 0 in two halves) and n_c vertical,
    # per row n_c interior horizontal and n_c + 1 vertical (the seam's again in two halves): 5 x 7 = 35
    assert n == len(slits) == (2 * 2 + 1) * (2 * 3 + 1) == 35
    assert len(root.findall(".//svg:g[@id='outline']/svg:path", NS)) == 1
    for p in slits:
        d = p.get("d")
        assert d.startswith("M") and d.endswith("Z")
        xy = _coords(d)
        assert (xy[:, 0] >= -1e-9).all() and (xy[:, 0] <= 36 + 1e-9).all()
        assert (xy[:, 1] >= -1e-9).all() and (xy[:, 1] <= 15 + 1e-9).all()
    # the interior horizontal slit of cell (row 0, column 0): tip centres x = b + delta1 = 1.5 and
    # L - 1.5 = 10.5 at y = H/2 = 3 (SVG Y = 15 - 3 = 12), half-width 0.15, semicircular tips
    want = "M1.5,12.15 L10.5,12.15 A0.15,0.15 0 0 0 10.5,11.85 L1.5,11.85 A0.15,0.15 0 0 0 1.5,12.15 Z"
    assert want in [p.get("d") for p in slits]
    arcs = sum("A" in p.get("d") for p in slits)
    assert arcs == len([s for s in sheet_slits(sheet, periodic_y=False)
                        if min(s.x0, s.x1) - B / 2 >= 0 and max(s.x0, s.x1) + B / 2 <= 36
                        and min(s.y0, s.y1) - B / 2 >= 0 and max(s.y0, s.y1) + B / 2 <= 15])


def test_slot_tip_arcs_bulge_outwards():
    # vertical slit from y = 2 to y = 5 at x = 1 in a sheet of height 10: SVG Y = 8 .. 5
    d = slot_path(Slit(1.0, 2.0, 1.0, 5.0, 0.4, "v"), 10.0)
    # t = (0, -1) in SVG, n = (1, 0): starts at (1.2, 8), tip arc from (1.2, 5) to (0.8, 5) via (1, 4.8):
    # angle from 0 to 180 degrees through -90: decreasing, sweep 0
    assert d == "M1.2,8 L1.2,5 A0.2,0.2 0 0 0 0.8,5 L0.8,8 A0.2,0.2 0 0 0 1.2,8 Z"


def test_removed_region_hook(tmp_path):
    sheet = _sheet()
    full = write_svg(sheet, tmp_path / "a.svg")
    fewer = write_svg(sheet, tmp_path / "b.svg", removed=[(12.5, 0.5, 23.5, 5.5)])
    assert fewer < full
    root = ET.parse(tmp_path / "b.svg").getroot()
    assert len(root.findall(".//svg:g[@id='removed']/svg:path", NS)) == 1


def test_path_design_sheet_has_its_stiff_cells(tmp_path):
    ring = load_ring_table(write_ring_table(tmp_path / "ring.csv"), 0.5, 0.18)
    t = Target("path", np.array([[0.0, 0.0], [0.0, 30.0]]))
    prob = PathProblem(t, ring, 4, 8, L)
    beta = np.array([0.1, -0.05, 0.02, -0.12])
    u = prob.encode(beta)
    des = Design("h", prob, {"x": Run("x", u, prob.objective(u), 1, 1, 0.0)})
    sheet = des.sheet(Geometry.from_config(GEOMETRY), 0.18)
    assert sheet.n_rows == 4 and sheet.n_cols == 8
    np.testing.assert_allclose(sheet.H, 6.0)
    cols = des.stiff_columns()
    np.testing.assert_array_equal(cols, [0, 4, 0, 4])
    d_soft = prob.predict(u)["delta1_over_L"] * L
    for j in range(4):
        assert sheet.delta1[j, cols[j]] == pytest.approx(0.18 * L)
        others = np.delete(sheet.delta1[j], cols[j])
        np.testing.assert_allclose(others, d_soft[j])
    n = write_svg(sheet, tmp_path / "hook.svg")
    assert n == (2 * 4 + 1) * (2 * 8 + 1)
    root = ET.parse(tmp_path / "hook.svg").getroot()
    assert root.get("width") == "96mm" and root.get("height") == "24mm"
