"""Off-screen renders (kirigami.plots.render): the cut file read back, wrapped on the cylinder, a picture that is not blank."""

import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from kirigami.design import shapes as shape
from kirigami.geometry import cut_file as pattern
from kirigami.pipeline import render as stage
from kirigami.pipeline.design import save_polydata
from kirigami.plots import render
from kirigami.geometry.sheet import Sheet
from kirigami.inputs.targets import Target


@pytest.fixture
def sheet():
    return Sheet(L=12.0, b=0.3, delta2=0.36, H=np.array([6.0, 9.0, 12.0]),
                 delta1=np.array([[0.36] * 8, [0.6] * 8, [1.2] * 8]))


def test_cut_file_read_back(sheet, tmp_path):
    n = pattern.write_svg(sheet, tmp_path / "cut.svg")
    cut = pattern.read_cut_file(tmp_path / "cut.svg")
    assert cut["slits"].shape == (n, 2, 2)
    assert np.isclose(cut["width"], sheet.width) and np.isclose(cut["height"], sheet.height)
    xy = cut["slits"].reshape(-1, 2)
    assert xy[:, 0].min() >= -1e-6 and xy[:, 0].max() <= sheet.width + 1e-6
    assert xy[:, 1].min() >= -1e-6 and xy[:, 1].max() <= sheet.height + 1e-6
    # an inner horizontal slit of row 1 (delta1 = 0.6): centre segment L - b - 2 delta1 - b long
    seg = cut["slits"]
    length = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1)
    horiz = np.abs(seg[:, 1, 1] - seg[:, 0, 1]) < 1e-6
    mid_row = horiz & np.isclose(seg[:, 0, 1], 6.0 + 9.0 / 2, atol=1e-3)
    assert mid_row.any() and np.allclose(length[mid_row], 12.0 - 0.3 - 2 * 0.6 - 0.3, atol=1e-3)


def test_wrap_puts_column_zero_at_angle_zero():
    p = render.wrap([[6.0, 1.0], [6.0 + 24.0, 2.0]], W=96.0, L=12.0, radius=2.0)
    assert np.allclose(p[0], [2.0, 0.0, 1.0]) and np.allclose(p[1], [0.0, 2.0, 2.0])


def test_render_is_not_blank(sheet, tmp_path):
    R = sheet.width / (2 * np.pi)
    r = R * np.array([1.05, 1.3, 1.1])
    z = np.array([3.5, 13.0, 26.0])
    pattern.write_svg(sheet, tmp_path / "cut.svg")
    target = Target("axisymmetric", np.column_stack([[r[0], r[1], r[2], r[2]], [0.0, 13.0, 26.0, 33.0]]), "t")
    img = render.render_design(shape.axisymmetric_shape(r, z, 33.0), pattern.read_cut_file(tmp_path / "cut.svg"),
                               12.0, target, title="test", window=(640, 400))
    stage.save_png(img, tmp_path / "r.png")
    assert img.shape[:2] == (400, 640)
    assert 0.05 < render.nonblank_fraction(img) < 0.9
    assert img.std() > 10
    from PIL import Image

    png = np.asarray(Image.open(tmp_path / "r.png"))
    assert png.shape[:2] == (400, 640) and render.nonblank_fraction(png) > 0.05
    # the cuts are drawn: the cut colour appears
    red = np.array([0xb2, 0x18, 0x2b])
    assert (np.abs(png[..., :3].astype(int) - red).max(axis=-1) < 60).sum() > 20


def test_render_named_reads_the_design_folder(sheet, tmp_path):
    d = tmp_path / "designs" / "hooky"
    x, z = np.array([0.0, 2.0, 8.0]), np.array([6.0, 12.0, 17.0])
    save_polydata(shape.path_shape(x, z, np.full(3, 16.0)), d / "shape.vtp")
    pattern.write_svg(Sheet(L=12.0, b=0.3, delta2=0.36, H=np.full(3, 6.0), delta1=np.full((3, 8), 0.36)),
                      d / "cut_pattern.svg")
    (d / "summary.json").write_text(json.dumps({"name": "hooky", "kind": "balloon", "n_rows": 3, "n_phi": 8,
                                                "P_kPa": 20.0}))
    img = stage.design_picture("hooky", d, 12.0)
    stage.save_png(img, tmp_path / "render_hooky.png")
    assert render.nonblank_fraction(img) > 0.05 and (tmp_path / "render_hooky.png").is_file()


def test_git_commit_is_the_head_or_none_outside_a_repository(tmp_path):
    head = stage.git_commit(Path(__file__).parent)
    assert head is not None and len(head) == 40 and all(c in "0123456789abcdef" for c in head)
    assert stage.git_commit(tmp_path) is None


def test_provenance_names_each_file_and_its_rule(tmp_path):
    out = tmp_path / "results"
    (out / "tables").mkdir(parents=True)
    (out / "logs").mkdir()
    (out / "tables" / "t.csv").write_text("a\n1\n")
    (out / "logs" / "x.log").write_text("log")
    rules = {"table": {"outputs": [f"{out}/tables/t.csv"], "output_regex": [f"^{out}/tables/t\\.csv$"],
                       "config_sections": ["geometry"]}}
    smk = SimpleNamespace(params=SimpleNamespace(out_dir=str(out), config={"geometry": {}}, rules=rules),
                          output=SimpleNamespace(json=str(out / "provenance.json")), scriptdir=str(Path(__file__).parent))
    stage.provenance(smk)
    rec = json.loads((out / "provenance.json").read_text())
    assert list(rec["files"]) == [f"{out}/tables/t.csv"]
    assert rec["files"][f"{out}/tables/t.csv"]["rule"] == "table"
    assert rec["rules"]["table"] == {"outputs": [f"{out}/tables/t.csv"], "config_sections": ["geometry"]}
    assert rec["git_commit_at_run"] == stage.git_commit(Path(__file__).parent)
