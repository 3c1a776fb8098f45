"""Removal: Eq. 8 by hand, strip geometry and its refusals, the squash target, the joint objective, the designs."""

from __future__ import annotations

import copy
import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
import shapely
import yaml

from design_tables import fast_config, mark_failed, write_cell_table, write_ring_table
from kirigami.design import joint_squash, neck, strip_rows
from kirigami.design.forward import polyline_distance
from kirigami.design.problems import AxisymmetricProblem, PathProblem
from kirigami.geometry import strips
from kirigami.geometry.cut_file import write_svg
from kirigami.geometry.sheet import Sheet
from kirigami.inputs import targets
from kirigami.inputs.config import ConfigError, validate
from kirigami.inputs.tables import TableError, load_cell_table, load_ring_table, load_strip_table
from kirigami.inputs.targets import Target, TargetError, load_target
from kirigami.models.strip_removal import eps_total, strip_hoop
from kirigami.pipeline import removal as stage

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ROOT / "resources" / "targets"
L, B = 12.0, 0.3
NS = {"svg": "http://www.w3.org/2000/svg"}


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    return write_cell_table(d / "cell.csv"), write_ring_table(d / "ring.csv")


@pytest.fixture(scope="module")
def cfg():
    with open(ROOT / "config.yaml") as f:
        c = yaml.safe_load(f)
    c["designs"]["optimisers"] = {**fast_config()["designs"]["optimisers"], "methods": ["lbfgsb-multistart"],
                                  "lbfgsb_starts": 1, "lbfgsb_maxiter": 100}
    return c


@pytest.fixture(scope="module")
def hoop(cfg):
    return strip_hoop(cfg, 16 * L / (2 * np.pi))


# --------------------------------------------------------------------------- Eq. 8 and the strip rule


def test_eq8_by_hand():
    # the paper's example: L = 12, w_e = 2.64 mm (delta1/L = 0.03), eps_phi = 0.428, eps_phi_e = 3.59
    assert eps_total(0.428, 3.59, 2.64, L) == pytest.approx((9.36 * 0.428 + 2.64 * 3.59) / 12, abs=1e-14)
    assert eps_total(0.428, 3.59, 2.64, L) == pytest.approx(1.123640, abs=1e-6)
    assert strips.strip_width(0.36, L, B, "paper") == pytest.approx(5.28)
    assert strips.strip_width(0.36, L, B, "tip_to_tip") == pytest.approx(4.98)
    # a ring row of 16 with one cell removed on each side: (14 * 0.03 + 2 * 3.6) / 16
    assert neck.ring_hoop(0.03, 3.6, 16, 1) == pytest.approx(0.47625)
    assert neck.ring_hoop(0.03, 3.6, 16, 0) == pytest.approx(0.03)


def test_strip_hoop_is_the_strip_model(cfg, hoop):
    # P = Pbar / R = 10 kPa at n_phi = 16, the worked example's strip: eps_phi_e = 3.59 at eps_z = 0.054
    assert hoop.P_MPa == pytest.approx(0.01, rel=1e-3)
    assert float(hoop(0.054)) == pytest.approx(3.589, abs=2e-3)
    assert np.isnan(hoop(5.0))


def test_strip_rows_follow_eq8(tables, hoop):
    cells = load_cell_table(tables[0])
    t = Target("axisymmetric", np.array([[50.0, 0.0], [50.0, 100.0]]))
    strips = np.array([True, False, True])
    p = strip_rows.StripAxisymmetricProblem(t, cells, 3, 16, L, strips, hoop, B, "paper")
    base = AxisymmetricProblem(t, cells, 3, 16, L)
    u = np.array([0.2, 0.5, 0.9, 0.1, 0.4, 0.7])
    a, b = p.predict(u), base.predict(u)
    d1 = b["delta1_over_L"] * L
    w_e = (L / 2 - 2 * d1) / 2
    hand = ((L - w_e) * b["eps_phi"] + w_e * hoop(b["eps_z"])) / L
    np.testing.assert_allclose(a["eps_phi"], np.where(strips, hand, b["eps_phi"]), rtol=1e-13)
    np.testing.assert_allclose(a["w_e_mm"], np.where(strips, w_e, 0.0))
    np.testing.assert_allclose(a["z_mm"], b["z_mm"])  # strips do not change the rows' heights
    assert np.all(a["r_mm"][strips] > 1.3 * base.R)


def test_removal_never_makes_an_infeasible_pattern():
    with pytest.raises(strips.RemovalError, match="not narrower than the cell"):
        strips.check_strip(12.0, L, 0.24)
    with pytest.raises(strips.RemovalError, match="not narrower than the cell"):
        strips.strip_rect(0, 0.0, 6.0, L, 13.0, 0.24)
    with pytest.raises(strips.RemovalError, match="delta1 hinges"):
        strips.check_strip(5.6, L, 0.36)          # L/2 - 2 delta1 = 5.28
    with pytest.raises(strips.RemovalError, match="must be > 0"):
        strips.check_strip(0.0, L, 0.36)
    with pytest.raises(strips.RemovalError, match="strip rule"):
        strips.strip_width(0.36, L, B, "wide")
    with pytest.raises(strips.RemovalError, match="even number"):
        strips.strip_cells(15)
    with pytest.raises(strips.RemovalError, match="delta1 hinges"):
        strips.check_strip(5.28 + 1e-3, L, 0.36)  # a micrometre-scale rounding passes, a tenth of a millimetre not


def test_a_strip_of_the_paper_rule_read_back_from_its_design_table_is_cut():
    """2 w_e = L/2 - 2 delta1 exactly, both rounded to 10 significant digits (design.csv): the strip still
    fits (the calabash's supercell design was refused by the column check for a 1e-9 mm excess)."""
    d1 = 0.1569583211 * L
    two_w_e = float(f"{L / 2 - 2 * d1 + 4e-9:.10g}")
    assert two_w_e > L / 2 - 2 * d1
    strips.check_strip(two_w_e, L, d1)
    assert strips.strip_rect(0, 0.0, 6.0, L, two_w_e, d1)[2] > 0
    with pytest.raises(strips.RemovalError, match="m <="):
        neck.removed_columns(0, 16, 4)
    # every delta1 of the design range leaves room for the per-row strip
    for rule in strips.STRIP_RULES:
        w = strips.strip_width(np.linspace(0.02, 0.18, 9) * L, L, B, rule)
        assert np.all((w > 0) & (w < L / 2))


def test_constant_w_e_bounds_the_strip_rows_hinges(tables, hoop):
    cells = load_cell_table(tables[0])
    t = Target("axisymmetric", np.array([[50.0, 0.0], [50.0, 100.0]]))
    p = strip_rows.StripAxisymmetricProblem(t, cells, 2, 16, L, [True, False], hoop, B, "paper", w_e_const=2.53)
    assert p.hi[2] == pytest.approx((6 - 5.06) / 2 / L) and p.hi[3] == pytest.approx(0.18)
    with pytest.raises(strips.RemovalError, match="fits no cell"):
        strip_rows.StripAxisymmetricProblem(t, cells, 2, 16, L, [True, False], hoop, B, "paper", w_e_const=2.9)


def test_removed_cells_are_symmetric_about_the_bending_plane():
    for stiff in (0, 8):
        for m in (1, 2, 3):
            cols = neck.removed_columns(stiff, 16, m)
            assert len(cols) == 2 * m and stiff not in cols
            # reflection about the stiff cell's centre maps column c to 2 stiff - c
            assert sorted((2 * stiff - c) % 16 for c in cols) == cols
    assert neck.removed_columns(0, 16, 1) == [4, 12]


# --------------------------------------------------------------------------- cut file


def _path_polygons(d: str) -> list[np.ndarray]:
    out = []
    for sub in re.split(r"(?=M)", d.strip()):
        pts = re.findall(r"(-?\d+(?:\.\d+)?),(-?\d+(?:\.\d+)?)", sub)
        if pts:
            out.append(np.array(pts, dtype=float))
    return out


def test_svg_cuts_out_the_strips(tmp_path):
    H = np.array([12.0, 18.0, 9.0])
    d1 = np.array([0.24, 0.6, 1.2])
    n_phi = 4
    sheet = Sheet(L=L, b=B, delta2=0.36, H=H, delta1=np.repeat(d1[:, None], n_phi, 1))
    w_e = strips.strip_width(d1, L, B) / 2
    with_strips = np.array([True, False, True])
    rects = strip_rows.strip_rects(H, d1, w_e, with_strips, n_phi, L, B)
    assert len(rects) == 2 * len(strips.strip_cells(n_phi))
    write_svg(sheet, tmp_path / "cut.svg", removed=rects)
    root = ET.parse(tmp_path / "cut.svg").getroot()
    Ht = sheet.height
    polys = [shapely.Polygon(np.column_stack([p[:, 0], Ht - p[:, 1]]))
             for e in root.findall(".//svg:g[@id='removed']/svg:path", NS) for p in _path_polygons(e.get("d"))]
    area = sum(p.area for p in polys)
    assert area == pytest.approx(sum(len(strips.strip_cells(n_phi)) * 2 * w_e[i] * H[i] for i in np.flatnonzero(with_strips)),
                                 rel=1e-6)
    # each removed strip is 2 w_e wide, its row tall, centred at L/4 of an even cell
    for p in polys:
        x0, y0, x1, y1 = p.bounds
        i = int(np.searchsorted(sheet.row_bottoms, y0 + 1e-6) - 1)
        assert x1 - x0 == pytest.approx(2 * w_e[i], abs=1e-3) and y1 - y0 == pytest.approx(H[i], abs=1e-3)
        assert ((x0 + x1) / 2 - L / 4) / L == pytest.approx(round(((x0 + x1) / 2 - L / 4) / L)) and \
            round(((x0 + x1) / 2 - L / 4) / L) % 2 == 0
    # no slit is left inside a removed strip
    cut = shapely.union_all([shapely.box(*r) for r in rects]).buffer(-1e-3)
    for e in root.findall(".//svg:g[@id='slits']/svg:path", NS):
        for p in _path_polygons(e.get("d")):
            pts = shapely.points(np.column_stack([p[:, 0], Ht - p[:, 1]]))
            assert not np.any(shapely.contains(cut, pts))


# --------------------------------------------------------------------------- targets


def test_squash_and_calabash_targets_load():
    t = targets.load_squash_target(TARGETS / "squash.csv")
    R = 16 * L / (2 * np.pi)
    assert t.joint_z == pytest.approx(130.0) and t.bulb.points[:, 0].max() / R == pytest.approx(1.95, abs=0.01)
    assert np.allclose(t.neck.points[0], 0.0) and t.neck_radius[-1] / R == pytest.approx(1.45, abs=1e-3)
    np.testing.assert_allclose(t.neck_in_frame[0], [0.0, 130.0])
    c = load_target(TARGETS / "calabash.csv", "axisymmetric")
    assert c.points[:, 0].max() / R > 1.45 and c.height == pytest.approx(200.0)


def test_make_targets_reproduces_squash_and_calabash(tmp_path):
    subprocess.run([sys.executable, str(TARGETS / "make_targets.py"), str(tmp_path)], check=True, capture_output=True)
    for name in ("squash.csv", "calabash.csv", "jar.csv", "hook.csv"):
        assert (tmp_path / name).read_bytes() == (TARGETS / name).read_bytes(), name


@pytest.mark.parametrize("text, match", [
    ("x,z,r\n", "header"),
    ("part,x,z,r\nbulb,0,0,40\nbulb,0,10,50\nneck,0,12,31\nneck,5,20,31\n", "must start at the bulb's top"),
    ("part,x,z,r\nbulb,0,0,40\nbulb,1,10,50\nneck,0,10,31\nneck,5,20,31\n", "axisymmetric"),
    ("part,x,z,r\nbulb,0,0,40\nbulb,0,10,50\nstem,0,10,31\n", "not 'bulb' or 'neck'"),
    ("part,x,z,r\nneck,0,0,31\nneck,0,5,31\nbulb,0,0,40\nbulb,0,10,50\n", "followed by neck"),
    ("part,x,z,r\nbulb,0,0,40\nbulb,0,10,50\nneck,0,10,-1\nneck,5,20,31\n", "r = -1"),
    ("part,x,z,r\nbulb,0,0,40\nbulb,0,10,50\nneck,0,10,31\nneck,0,10,31\n", "repeats"),
])
def test_squash_target_refuses_bad_files(tmp_path, text, match):
    (tmp_path / "s.csv").write_text(text)
    with pytest.raises(TargetError, match=match):
        targets.load_squash_target(tmp_path / "s.csv")


# --------------------------------------------------------------------------- the joint objective


def test_joint_objective_reduces_to_the_two_separate_ones(tables, hoop):
    cells = load_cell_table(tables[0])
    ring = load_ring_table(tables[1], 0.5, 0.18)
    t = targets.load_squash_target(TARGETS / "squash.csv")
    bulb = strip_rows.StripAxisymmetricProblem(t.bulb, cells, 4, 16, L, [False, True, True, False], hoop, B)
    path = PathProblem(t.neck, ring, 5, 16, L, cells)
    rng = np.random.default_rng(0)
    U = rng.uniform(size=(7, bulb.n_var + path.n_var))
    dec = joint_squash.JointSquashProblem(bulb, path, coupled=False)
    np.testing.assert_allclose(dec.objective(U), bulb.objective(U[:, :8]) + path.objective(U[:, 8:]), rtol=1e-14)
    np.testing.assert_allclose(dec.objective(U, 0.1), bulb.objective(U[:, :8], 0.1) + path.objective(U[:, 8:], 0.1),
                               rtol=1e-13)
    # coupled: the neck at the bulb's predicted top, one size term for the whole length
    joint = joint_squash.JointSquashProblem(bulb, path, coupled=True)
    for u in U:
        pa, pp = bulb.predict(u[:8]), path.predict(u[8:])
        da = polyline_distance(np.column_stack([pa["r_mm"], pa["z_mm"]]), bulb.polyline).sum()
        dp = polyline_distance(np.column_stack([pp["x_mm"], pp["z_mm"] + pa["z_top_mm"]]), t.neck_in_frame).sum()
        size = abs(pa["z_top_mm"] + pp["length_mm"] - t.bulb.height - t.neck.length)
        assert joint.objective(u) == pytest.approx(da + dp + size, rel=1e-12)
        # when the bulb lands on its height the two frames agree: the coupled distances are the separate ones
    sa, sp = bulb.terms(U[0, :8]), path.terms(U[0, 8:])
    assert joint.terms(U[0])["bulb"] == sa and joint.terms(U[0])["neck"] == sp


# --------------------------------------------------------------------------- designs end to end (fixture tables)


class Files(dict):
    """Snakemake's named file lists, as far as the stage functions use them (``x.name`` and ``x["name"]``)."""

    __getattr__ = dict.__getitem__


def _job(inputs: dict, outputs: dict, cfg: dict | None = None) -> SimpleNamespace:
    return SimpleNamespace(input=Files(inputs), output=Files(outputs), params=SimpleNamespace(cfg=cfg))


def test_squash_and_calabash_end_to_end(tables, cfg, tmp_path):
    c = {**cfg, "removal": {**cfg["removal"], "squash": {**cfg["removal"]["squash"], "bulb_rows": 6, "neck_rows": 23},
                             "calabash": {**cfg["removal"]["calabash"], "rows": 10}}}
    sq, ca = tmp_path / "squash", tmp_path / "calabash"
    sq_out = {"design": sq / "design.csv", "first": sq / "design_first.csv", "joint": sq / "design_joint.csv",
              "summary": sq / "summary.json", "pattern": sq / "cut_pattern.svg",
              "pattern_first": sq / "cut_pattern_first.svg", "shape": sq / "shape.vtp",
              "shape_first": sq / "shape_first.vtp", "figure": sq / "figure.json"}
    stage.squash(_job({"target": TARGETS / "squash.csv", "cell_table": tables[0], "ring_table": tables[1]}, sq_out, c))
    for f in sq_out.values():
        assert f.is_file(), f
    stage.squash_figure(_job({"target": TARGETS / "squash.csv", "figure": sq_out["figure"]},
                             {"png": tmp_path / "squash.png", "pdf": tmp_path / "squash.pdf"}))
    assert (tmp_path / "squash.png").is_file() and (tmp_path / "squash.pdf").is_file()
    s = json.loads(sq_out["summary"].read_text())
    mm = s["mismatch_mm"]
    assert s["strip_rows"], "the bulb is twice R wide: it needs strips"
    assert mm["improved"]["silhouette_mm"] < mm["first"]["silhouette_mm"]
    assert s["neck_removed_rows"] and max(s["neck_removed_rows"]) == 22  # the bulge is at the tip
    assert s["joint"]["objective_mm"] <= s["joint"]["two_step_objective_mm"] + 1e-9
    ET.parse(sq_out["pattern"])
    ca_out = {"design": ca / "design.csv", "first": ca / "design_first.csv", "summary": ca / "summary.json",
              "pattern": ca / "cut_pattern.svg", "shape": ca / "shape.vtp", "figure": ca / "figure.json"}
    stage.calabash(_job({"target": TARGETS / "calabash.csv", "cell_table": tables[0]}, ca_out, c))
    stage.calabash_figure(_job({"target": TARGETS / "calabash.csv", "figure": ca_out["figure"]},
                               {"png": tmp_path / "calabash.png", "pdf": tmp_path / "calabash.pdf"}))
    assert (tmp_path / "calabash.png").is_file()
    k = json.loads(ca_out["summary"].read_text())
    assert k["strip_rows"] and k["improved"]["shape_mismatch_mm"] < k["first"]["shape_mismatch_mm"]
    assert k["n_phi"] == 16 and k["n_rows"] == 10


# --------------------------------------------------------------------------- the strip table (removal.strip_model: supercell)


def _strip_fn(H, d):
    """A synthetic strip table, bilinear in (H/L, delta1/L) so that its interpolation is exact."""
    return 0.1 + 0.2 * H - 0.5 * d + 0.3 * H * d, 1.0 + 0.1 * H - 2.0 * d + 0.4 * H * d


def write_strip_table(path: Path, failed=(), Hs=(0.5, 0.75, 1.0), ds=(0.02, 0.06, 0.10, 0.14, 0.18)) -> Path:
    H, D = np.meshgrid(np.array(Hs), np.array(ds), indexing="ij")
    ez, ep = _strip_fn(H, D)
    df = pd.DataFrame({"H_over_L": H.ravel(), "delta1_over_L": D.ravel(),
                       "strip_width_mm": strips.strip_width(D.ravel() * L, L, B, "paper"),
                       "eps_z": ez.ravel(), "eps_phi": ep.ravel(), "converged": True})
    mark_failed(df, failed).to_csv(path, index=False)
    return Path(path)


def test_strip_table_interpolates_bilinearly(tmp_path):
    t = load_strip_table(write_strip_table(tmp_path / "s.csv", failed=[(1.0, 0.18)]))
    assert t.bounds == ((0.5, 1.0), (0.02, 0.18))
    H, d = np.array([0.5, 0.61, 0.9, 0.77]), np.array([0.02, 0.033, 0.11, 0.179])
    ez, ep = t.strains(H, d)
    hz, hp = _strip_fn(H, d)
    np.testing.assert_allclose(ez[:3], hz[:3], rtol=1e-12)
    np.testing.assert_allclose(ep[:3], hp[:3], rtol=1e-12)
    assert np.isnan(ez[3]) and np.isnan(ep[3])           # in the rectangle of the failed point
    assert np.all(np.isnan(t.strains([1.1, 0.7], [0.1, 0.19])))   # outside the grid: nothing extrapolated
    np.testing.assert_allclose(t.strip_width_mm[0], strips.strip_width(np.array([0.02, 0.06, 0.1, 0.14, 0.18]) * L, L, B))


@pytest.mark.parametrize("edit, match", [
    (lambda df: df.drop(columns="strip_width_mm"), "lacks the column"),
    (lambda df: df.iloc[1:], "not full"),
    (lambda df: df.assign(strip_width_mm=-1.0), "strip_width_mm = -1 < 0"),
    (lambda df: df.assign(eps_phi=df["eps_phi"].astype(object).where(df.index != 2, "x")), "is not a number"),
    (lambda df: df.assign(converged="maybe"), "not a boolean"),
    (lambda df: df[df["H_over_L"] == 0.5], "at least two H/L"),
])
def test_strip_table_refuses_a_malformed_file(tmp_path, edit, match):
    path = write_strip_table(tmp_path / "s.csv")
    edit(pd.read_csv(path)).to_csv(path, index=False)
    with pytest.raises(TableError, match=match) as err:
        load_strip_table(path)
    assert "strip table" in str(err.value)


@pytest.mark.parametrize("path, value, field", [
    (("removal", "strip_model"), "fe", "removal.strip_model"),
    (("removal", "strip_table", "H_over_L"), [0.5, 2.5], "removal.strip_table.H_over_L[1]"),
    (("removal", "strip_table", "delta1_over_L"), [0.1], "removal.strip_table.delta1_over_L"),
])
def test_strip_model_config_is_validated(cfg, path, value, field):
    c = copy.deepcopy(cfg)
    node = c
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    with pytest.raises(ConfigError, match=re.escape(f"config field '{field}'")):
        validate(c)
    assert cfg["removal"]["strip_model"] == "eq8"   # the study's default: the paper's Eq. 8


def test_strip_rows_read_the_strip_table(tables, hoop, tmp_path):
    cells = load_cell_table(tables[0])
    st = load_strip_table(write_strip_table(tmp_path / "s.csv"))
    t = Target("axisymmetric", np.array([[50.0, 0.0], [50.0, 100.0]]))
    flags = np.array([True, False, True])
    eq8 = strip_rows.StripAxisymmetricProblem(t, cells, 3, 16, L, flags, hoop, B, "paper")
    fe = strip_rows.StripAxisymmetricProblem(t, cells, 3, 16, L, flags, hoop, B, "paper", strip_table=st)
    # the strip rows' bounds are the strip table's grid, the other rows keep the cell table's
    np.testing.assert_allclose(fe.hi, [1.0, 2.0, 1.0, 0.18, 0.18, 0.18])
    Hl, d = np.array([0.6, 1.4, 0.9]), np.array([0.05, 0.1, 0.13])
    a, b = fe.predict(fe.encode(Hl, d)), eq8.predict(eq8.encode(Hl, d))
    ez, ep = _strip_fn(Hl, d)
    np.testing.assert_allclose(a["eps_phi"], np.where(flags, ep, b["eps_phi"]), rtol=1e-12)
    np.testing.assert_allclose(a["eps_z"], np.where(flags, ez, b["eps_z"]), rtol=1e-12)
    np.testing.assert_allclose(a["h_mm"], Hl * L * (1 + a["eps_z"]), rtol=1e-12)  # the supercell's eps_z sets h
    np.testing.assert_allclose(a["w_e_mm"], b["w_e_mm"])
    np.testing.assert_allclose(a["r_mm"], fe.R * (1 + a["eps_phi"]), rtol=1e-12)
    with pytest.raises(strips.RemovalError, match="constant w_e"):
        strip_rows.StripAxisymmetricProblem(t, cells, 3, 16, L, flags, hoop, B, "paper", 2.0, strip_table=st)
    with pytest.raises(strips.RemovalError, match="tip_to_tip"):
        strip_rows.StripAxisymmetricProblem(t, cells, 3, 16, L, flags, hoop, B, "tip_to_tip", strip_table=st)


def test_calabash_with_the_supercell_strip_model(tables, cfg, tmp_path):
    st = write_strip_table(tmp_path / "s.csv")
    c = {**cfg, "removal": {**cfg["removal"], "strip_model": "supercell",
                             "calabash": {**cfg["removal"]["calabash"], "rows": 10}}}
    out = {k: tmp_path / f for k, f in (("design", "design.csv"), ("first", "design_first.csv"),
                                        ("summary", "summary.json"), ("pattern", "cut.svg"), ("shape", "shape.vtp"),
                                        ("figure", "figure.json"))}
    stage.calabash(_job({"target": TARGETS / "calabash.csv", "cell_table": tables[0], "strip_table": st}, out, c))
    k = json.loads(out["summary"].read_text())
    assert k["strip_model"] == "supercell" and k["tables"]["strip"]["path"] == str(st) and k["strip_rows"]
    rows = pd.read_csv(out["design"])
    s = rows[rows["strip_removed"]]
    ez, ep = _strip_fn(s["H_over_L"].to_numpy(), s["delta1_over_L"].to_numpy())
    np.testing.assert_allclose(s["eps_phi"], ep, rtol=1e-9)
    np.testing.assert_allclose(s["eps_z"], ez, rtol=1e-9)
    assert s["H_over_L"].max() <= 1.0 + 1e-12
