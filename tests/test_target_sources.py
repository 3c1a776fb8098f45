"""Targets from real sources (issue 22): dense digitised profiles, smoothing, drawn SVG silhouettes.

The designs here run on the analytic fixture tables of ``design_tables`` with fast optimiser settings
(no FE); the timing of a dense design against its 50-point version is the ``dense_target`` benchmark.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from benchmarks.dense_target import row_difference, sine_profile, write_profile
from design_tables import fast_config, write_cell_table, write_ring_table
from kirigami import cli
from kirigami.design.designs import build_design
from kirigami.design.forward import polyline_distance
from kirigami.design.settings import DesignSpec
from kirigami.inputs.resample import douglas_peucker, prepare, smoothed
from kirigami.inputs.tables import load_cell_table
from kirigami.inputs.targets import TargetError, TargetSettings, load_target, read_csv_points

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ROOT / "resources" / "targets"


def _dense_segments(poly: np.ndarray, per: int = 5) -> np.ndarray:
    """Points along every segment of ``poly`` (its vertices and ``per - 1`` between each pair)."""
    t = np.linspace(0.0, 1.0, per, endpoint=False)[:, None]
    inner = (poly[:-1, None, :] + t * (poly[1:, None, :] - poly[:-1, None, :])).reshape(-1, 2)
    return np.vstack([inner, poly[-1:]])


def _two_way(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance from points along polyline ``a`` to ``b`` and along ``b`` to ``a``."""
    return float(max(polyline_distance(_dense_segments(a), b).max(), polyline_distance(_dense_segments(b), a).max()))


# --------------------------------------------------------------------------- resampling


@pytest.mark.parametrize("tol", [0.05, 0.5])
def test_resampled_polyline_stays_within_the_tolerance_both_ways_and_keeps_the_endpoints(tol):
    z = np.linspace(0.0, 150.0, 3001)
    pts = np.column_stack([57 + 5 * np.sin(z / 20) + 0.02 * np.sin(7.31 * z), z])   # with a scan's jitter
    used = douglas_peucker(pts, tol)
    assert len(used) < len(pts) / 5
    np.testing.assert_array_equal(used[[0, -1]], pts[[0, -1]])
    assert np.all(np.diff(used[:, 1]) > 0)                                     # still a function r(z)
    assert _two_way(pts, used) <= tol * (1 + 1e-9)
    assert _two_way(pts, douglas_peucker(pts, tol / 10)) < tol                  # and it converges


def test_study_targets_are_used_as_written_at_the_default_settings():
    for name, kind in (("jar", "axisymmetric"), ("hook", "path"), ("calabash", "axisymmetric")):
        path = TARGETS / f"{name}.csv"
        t = load_target(path, kind)
        np.testing.assert_array_equal(t.points, read_csv_points(path, kind))
        assert t.preparation["resampled"] is False and t.preparation["points_used"] == len(t.points)
        assert t.length == pytest.approx(float(np.sum(np.hypot(*np.diff(t.points, axis=0).T))), abs=0)


def test_a_dense_target_is_resampled_on_loading_and_reports_it(tmp_path):
    path = write_profile(tmp_path / "dense.csv", sine_profile(200_000))
    t = load_target(path, "axisymmetric")
    p = t.preparation
    assert p["points_read"] == 200_000 and p["resampled"] and 10 < p["points_used"] < 60
    assert 0 < p["max_deviation_mm"] <= 0.05 + 1e-12
    assert t.height == 150.0 and t.points[0, 1] == 0.0
    exact = load_target(path, "axisymmetric", TargetSettings(exact_up_to_points=10**6))
    assert exact.preparation["resampled"] is False and len(exact.points) == 200_000


def test_a_path_keeps_its_start_and_its_length_through_the_resampling(tmp_path):
    s = np.linspace(0.0, 2.5, 5001)
    pts = np.column_stack([100 * (1 - np.cos(s)), 100 * np.sin(s)])     # an arc of radius 100 mm from (0, 0)
    path = tmp_path / "arc.csv"
    path.write_text("x,z\n" + "\n".join(f"{x:.9f},{z:.9f}" for x, z in pts) + "\n")
    t = load_target(path, "path")
    assert t.preparation["resampled"] and len(t.points) < 100
    np.testing.assert_array_equal(t.points[0], [0.0, 0.0])
    chord = float(np.sum(np.hypot(*np.diff(t.points, axis=0).T)))
    assert t.length == pytest.approx(float(np.sum(np.hypot(*np.diff(pts, axis=0).T))), rel=1e-9)
    assert t.length - chord > 1e-4                                          # the chords alone would be short
    assert t.scaled(2.0).length == pytest.approx(2 * t.length)


def test_smoothing_removes_a_scans_jitter_keeps_the_ends_and_reports_its_effect():
    raw = read_csv_points(TARGETS / "bottle_scan.csv", "axisymmetric")
    s = smoothed(raw, "axisymmetric", 1.0)
    np.testing.assert_array_equal(s[[0, -1]], raw[[0, -1]])
    error = [np.abs(p[:, 0] - (57 + 5 * np.sin(p[:, 1] / 20))).max() for p in (raw, s)]   # from the clean profile
    assert 0.02 < error[0] and error[1] < 0.3 * error[0]
    t = load_target(TARGETS / "bottle_scan.csv", "axisymmetric", TargetSettings(smooth_mm=1.0))
    plain = load_target(TARGETS / "bottle_scan.csv", "axisymmetric")
    sm = t.preparation["smoothing"]
    assert sm["sigma_mm"] == 1.0 and 0.02 < sm["max_change_mm"] < 0.05 and 0 < sm["rms_change_mm"] < sm["max_change_mm"]
    assert len(t.points) < len(plain.points) / 2 and t.height == 150.0
    line = np.column_stack([np.linspace(0, 3, 50), np.linspace(0, 40, 50)])     # a straight path is kept
    np.testing.assert_allclose(smoothed(line, "path", 2.0)[:, 0] * 40 / 3, smoothed(line, "path", 2.0)[:, 1], atol=1e-9)


def test_bad_settings_and_too_wide_a_smoothing_are_refused_naming_the_option():
    with pytest.raises(TargetError, match=r"--target-tolerance.*\(0, 10\]"):
        load_target(TARGETS / "jar.csv", "axisymmetric", TargetSettings(tolerance_mm=0.0))
    with pytest.raises(TargetError, match=r"--smooth"):
        TargetSettings.from_config({"smooth_mm": -1})
    with pytest.raises(TargetError, match=r"jar.csv: smoothing width 50 mm must be in \(0, 35\] mm"):
        load_target(TARGETS / "jar.csv", "axisymmetric", TargetSettings(smooth_mm=50.0))
    with pytest.raises(ValueError, match="smoothing width"):
        prepare(np.array([[1.0, 0.0], [1.0, 1.0]]), "axisymmetric", 0.05, 500, smooth=1.0)


# --------------------------------------------------------------------------- drawn targets

SVG = """<svg xmlns="http://www.w3.org/2000/svg" {size}>
  <path id="axis" d="M 20,195 V 15"/>
  <path id="side" d="{d}"/>
</svg>
"""
RELATIVE = "m 75,180 c 6,-15 8,-35 8,-45 s -12,-45 -12,-65 l 3,-20 q 4,-10 4,-20 a 30,30 0 0 1 2,-4"
ABSOLUTE = "M 75,180 C 81,165 83,145 83,135 C 83,125 71,90 71,70 L 74,50 Q 78,40 78,30 A 30,30 0 0 1 80,26"


def _svg(tmp_path, d, name="t.svg", size='width="120mm" height="200mm" viewBox="0 0 120 200"', text=None):
    p = tmp_path / name
    p.write_text(text if text is not None else SVG.format(size=size, d=d))
    return p


def test_an_svg_with_relative_commands_reads_as_its_absolute_equivalent(tmp_path):
    rel = load_target(_svg(tmp_path, RELATIVE, "rel.svg"), "axisymmetric")
    ab = load_target(_svg(tmp_path, ABSOLUTE, "abs.svg"), "axisymmetric")
    np.testing.assert_allclose(rel.points, ab.points, atol=1e-9)
    np.testing.assert_allclose(rel.points[[0, -1]], [[55.0, 0.0], [60.0, 154.0]], atol=1e-9)
    p = rel.preparation
    assert p["format"] == "svg" and p["path"] == "<path id='side'>" and p["axis_x"] == 20.0
    assert p["scale_mm_per_unit"] == 1.0 and p["max_deviation_mm"] <= 0.05
    # in cm: the same drawing is ten times larger; a --scale overrides the document
    cm = load_target(_svg(tmp_path, RELATIVE, "cm.svg", size='width="120cm" viewBox="0 0 120 200"'), "axisymmetric")
    assert cm.height == pytest.approx(1540.0)
    given = load_target(_svg(tmp_path, RELATIVE, "g.svg", size=""), "axisymmetric", TargetSettings(scale_mm_per_unit=0.5))
    assert given.height == pytest.approx(77.0) and given.preparation["scale_from"] == "given"


def test_a_closed_half_silhouette_takes_its_leftmost_x_as_the_axis(tmp_path):
    d = "M 20,180 H 75 C 81,165 83,145 83,135 C 83,115 71,90 71,70 L 74,50 L 74,40 H 20 Z"
    text = ('<svg xmlns="http://www.w3.org/2000/svg" width="120mm" viewBox="0 0 120 200">'
            f'<g transform="translate(5,0)"><path id="half" d="{d}"/></g></svg>')
    t = load_target(_svg(tmp_path, "", text=text), "axisymmetric")
    assert t.preparation["axis_from"] == "the outline's leftmost x" and t.preparation["axis_x"] == 25.0
    np.testing.assert_allclose(t.points[[0, -1]], [[55.0, 0.0], [54.0, 140.0]], atol=1e-9)


@pytest.mark.parametrize("d, text, words", [
    ("M 75,180 C 100,150 100,100 60,110 L 70,40", None, ["not a function r(z)", "overhang", "<path id='side'>"]),
    ("M 75,180 L 5,100 L 70,40", None, ["crosses the axis"]),
    ("", '<svg xmlns="http://www.w3.org/2000/svg" width="10mm"><circle id="c" cx="5" cy="5" r="0"/>'
         '<line id="axis" x1="1" y1="0" x2="1" y2="9"/></svg>', ["no path to read as the outline", "<line id='axis'>"]),
    ("", '<svg xmlns="http://www.w3.org/2000/svg"><text>hi</text></svg>', ["no path", "found: no path, line or shape"]),
    ("", '<svg xmlns="http://www.w3.org/2000/svg" width="100"><path d="M 9,9 L 8,1"/></svg>',
     ["width '100' has no physical unit", "--scale MM_PER_UNIT"]),
    ("", "<svg xmlns='http://www.w3.org/2000/svg' width='1mm'><path d='M 1,1'/>", ["not a readable SVG"]),
])
def test_a_drawing_that_is_no_profile_is_refused_naming_what_was_found(tmp_path, d, text, words):
    with pytest.raises(TargetError) as e:
        load_target(_svg(tmp_path, d, text=text), "axisymmetric")
    msg = str(e.value)
    assert "t.svg" in msg and all(w in msg for w in words), msg


def test_an_svg_path_target_is_its_centre_line_from_the_lower_end(tmp_path):
    text = ('<svg xmlns="http://www.w3.org/2000/svg" width="200mm" viewBox="0 0 200 200">'
            '<path id="hook" d="M 150,20 A 100,100 0 0 0 50,120 V 190"/></svg>')
    t = load_target(_svg(tmp_path, "", text=text), "path")
    np.testing.assert_allclose(t.points[0], [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(t.points[-1], [100.0, 170.0], atol=1e-9)
    assert t.length == pytest.approx(70.0 + 100 * np.pi / 2, rel=1e-6)


# --------------------------------------------------------------------------- designs


@pytest.fixture(scope="module")
def cell_table(tmp_path_factory):
    return write_cell_table(tmp_path_factory.mktemp("sources_tables") / "cell_strains.csv")


def _fast_cfg() -> dict:
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["designs"]["optimisers"].update(fast_config()["designs"]["optimisers"])
    cfg["designs"]["optimisers"].update({"methods": ["lbfgsb-multistart"], "lbfgsb_starts": 1, "lbfgsb_maxiter": 300})
    return cfg


def test_a_dense_target_and_its_50_point_version_give_the_same_design(tmp_path, cell_table):
    spec = DesignSpec.from_config("sine", "axisymmetric", 10, 25, _fast_cfg())
    cells = load_cell_table(cell_table)
    designs = [build_design(spec, load_target(write_profile(tmp_path / f"s{n}.csv", sine_profile(n)), "axisymmetric",
                                              spec.target), cells, None) for n in (200_000, 50)]
    assert designs[0].problem.polyline.shape[0] < 60
    assert row_difference(*designs) < 0.01


def test_kirigami_design_reads_the_drawn_vase_and_the_scan_from_outside_the_repository(tmp_path, cell_table, capsys):
    cfg = _fast_cfg()
    cfg["out_dir"] = str(tmp_path / "results")
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    here = Path.cwd()
    os.chdir(tmp_path)
    try:
        for target, extra in (("vase.svg", []), ("bottle_scan.csv", ["--smooth", "1"])):
            rc = cli.main(["design", "--target", str(TARGETS / target), "--kind", "axisymmetric", "--rows", "8",
                           "--n-phi", "25", "--out", target.split(".")[0], "--cell-table", str(cell_table), *extra])
            assert rc == 0, capsys.readouterr().err
    finally:
        os.chdir(here)
    vase = json.loads((tmp_path / "vase" / "summary.json").read_text())
    assert vase["target"]["preparation"]["format"] == "svg" and vase["target"]["height_mm"] == pytest.approx(150.0)
    assert vase["objective"] < 5.0 and (tmp_path / "vase" / "vase.png").is_file()
    scan = json.loads((tmp_path / "bottle_scan" / "summary.json").read_text())["target"]["preparation"]
    assert scan["points_read"] == 7501 and scan["points_used"] < 60 and scan["smoothing"]["sigma_mm"] == 1.0


def test_the_cli_options_reach_the_target_and_the_help_shows_an_svg_example(tmp_path, cell_table, capsys):
    with pytest.raises(SystemExit):
        cli.main(["design", "--help"])
    out = capsys.readouterr().out
    assert ".svg" in out and "--target-tolerance" in out and "--scale MM_PER_UNIT" in out
    rc = cli.main(["design", "--target", str(TARGETS / "jar.csv"), "--kind", "axisymmetric", "--rows", "3",
                   "--n-phi", "25", "--out", str(tmp_path / "o"), "--cell-table", str(cell_table),
                   "--target-tolerance", "-1"])
    assert rc == 2 and "--target-tolerance" in capsys.readouterr().err


def test_make_targets_reproduces_the_drawn_vase_and_the_scan(tmp_path):
    subprocess.run([sys.executable, str(TARGETS / "make_targets.py"), str(tmp_path)], check=True, capture_output=True)
    for name in ("vase.svg", "bottle_scan.csv"):
        assert (tmp_path / name).read_text() == (TARGETS / name).read_text()
