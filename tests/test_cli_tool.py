"""The design tool as a user meets it (issue 16): version, defaults, choices made for the user, preview,
strip removal, the notebook API.

The tables are the analytic fixtures of ``design_tables``; the sizing rules are checked against the
formulas of :mod:`kirigami.design.sizing` on those tables.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from kirigami import cli
from kirigami.design.sizing import suggest_sizing
from kirigami.inputs.tables import load_cell_table
from kirigami.inputs.targets import load_target
from kirigami.pipeline.balloon import design_balloon
from kirigami.pipeline.request import RequestError, infer_kind, resolve_request

ROOT = Path(__file__).resolve().parents[1]
JAR = ROOT / "resources" / "targets" / "jar.csv"
HOOK = ROOT / "resources" / "targets" / "hook.csv"
L = 12.0


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.startswith("kirigami ")


@pytest.mark.parametrize("command", ["design", "preview", "export"])
def test_every_subcommand_has_help_with_an_example(command, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main([command, "--help"])
    assert e.value.code == 0
    text = capsys.readouterr().out
    assert "example" in text and f"kirigami {command}" in text


def test_kind_from_the_columns(tmp_path):
    assert infer_kind(JAR) == "axisymmetric"
    assert infer_kind(HOOK) == "path"
    bad = tmp_path / "t.csv"
    bad.write_text("a,b\n1,2\n")
    with pytest.raises(RequestError, match="expected 'r,z'"):
        infer_kind(bad)
    svg = tmp_path / "t.svg"
    svg.write_text("<svg/>")
    with pytest.raises(RequestError, match="pass --kind"):
        infer_kind(svg)


def test_sizing_brackets_the_target(tables):
    """Every suggested count lies in its range, and the range's ends are the reach formulas' bounds."""
    cells = load_cell_table(tables[0])
    t = load_target(JAR, "axisymmetric")
    s = suggest_sizing(t, L, cells)
    ok = cells.converged
    ep, h = cells.eps_phi[ok], (cells.H_over_L[:, None] * L * (1 + cells.eps_z))[ok]
    r = t.points[:, 0]
    assert s.n_phi_range[0] == math.ceil(2 * math.pi * r.max() / (L * (1 + ep.max())) - 1e-9)
    assert s.n_phi_range[1] == math.floor(2 * math.pi * r.min() / (L * (1 + ep.min())) + 1e-9)
    assert s.rows_range == (math.ceil(t.height / h.max() - 1e-9), math.floor(t.height / h.min() + 1e-9))
    assert s.rows_range[0] <= s.rows <= s.rows_range[1] and s.n_phi_range[0] <= s.n_phi <= s.n_phi_range[1]
    # the suggested sizes pass the reach check: radii R (1 + eps_phi) cover the profile
    R = s.n_phi * L / (2 * np.pi)
    assert R * (1 + ep.min()) <= r.min() and r.max() <= R * (1 + ep.max())


def test_missing_sizes_are_chosen_and_said(tmp_path, config_file, tables, capsys):
    cell, ring = tables
    rc = cli.main(["design", "--target", str(JAR), "--out", str(tmp_path / "o"), "--config", str(config_file),
                   "--cell-table", str(cell), "--methods", "lbfgsb-multistart"])
    err = capsys.readouterr().err
    assert rc == 0, err
    summ = json.loads((tmp_path / "o" / "summary.json").read_text())
    s = suggest_sizing(load_target(JAR, "axisymmetric"), L, load_cell_table(cell))
    assert (summ["kind"], summ["n_rows"], summ["n_phi"]) == ("axisymmetric", s.rows, s.n_phi)
    assert f"using --rows {s.rows} --n-phi {s.n_phi}" in err


def test_path_kind_and_rows_from_the_ring(tmp_path, config_file, tables):
    cell, ring = tables
    req = resolve_request(HOOK, config=config_file, cell_table=cell, ring_table=ring)
    assert req.kind == "path" and req.n_phi == 8 and req.rows >= 1 and req.notes


def test_preview_of_a_design_folder(tmp_path, config_file, tables, capsys):
    cell, _ = tables
    assert cli.main(["design", "--target", str(JAR), "--rows", "4", "--n-phi", "25", "--out", str(tmp_path / "d"),
                     "--config", str(config_file), "--cell-table", str(cell), "--methods", "lbfgsb-multistart"]) == 0
    assert cli.main(["preview", str(tmp_path / "d"), "--config", str(config_file)]) == 0
    png = tmp_path / "d" / "render_jar.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    capsys.readouterr()
    assert cli.main(["preview", str(tmp_path)]) == 2
    assert "not a design folder" in capsys.readouterr().err


def test_removal_strips_writes_the_strip_design(tmp_path, config_file, tables, capsys):
    cell, _ = tables
    rc = cli.main(["design", "--target", str(JAR), "--rows", "4", "--n-phi", "22", "--out", str(tmp_path / "s"),
                   "--config", str(config_file), "--cell-table", str(cell), "--removal", "strips"])
    err = capsys.readouterr().err
    assert rc == 0, err
    for f in ("design.csv", "design_first.csv", "cut_pattern.svg", "shape.vtp", "summary.json", "jar.png"):
        assert (tmp_path / "s" / f).is_file(), f
    summ = json.loads((tmp_path / "s" / "summary.json").read_text())
    assert summ["name"] == "jar" and summ["strip_rows"]      # the fixture's cells cannot reach the jar's waist
    first, improved = summ["first"]["shape_mismatch_mm"], summ["improved"]["shape_mismatch_mm"]
    assert ("the strips made the fit worse" in err) == (improved > first)
    assert cli.main(["design", "--target", str(HOOK), "--out", str(tmp_path / "h"), "--config", str(config_file),
                     "--removal", "strips"]) == 2


def test_notebook_api(tmp_path, config_file, tables):
    cell, _ = tables
    b = design_balloon(JAR, rows=4, n_phi=25, config=config_file, cell_table=cell, methods="lbfgsb-multistart")
    assert len(b.table) == 4 and b.shape.n_points > 0
    assert b._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n" and "<svg" in b._repr_svg_()
    n = b.write_cut_file(tmp_path / "c.svg")
    assert n > 0 and (tmp_path / "c.svg").is_file()
    b.write_shape(tmp_path / "s.stl")
    assert (tmp_path / "s.stl").stat().st_size > 0
    b.save(tmp_path / "saved")
    rows = (tmp_path / "saved" / "design.csv").read_text()
    assert rows.count("\n") == 5
    assert json.loads((tmp_path / "saved" / "summary.json").read_text())["objective"] == pytest.approx(b.objective_mm)


SQUASH = ROOT / "resources" / "targets" / "squash.csv"


def test_removal_both_designs_a_bulb_and_neck(tmp_path, config_file, tables, capsys):
    cell, ring = tables
    rc = cli.main(["design", "--target", str(SQUASH), "--removal", "both", "--rows", "6", "--neck-rows", "8",
                   "--n-phi", "16", "--out", str(tmp_path / "sq"), "--config", str(config_file), "--cell-table",
                   str(cell), "--ring-table", str(ring), "--methods", "lbfgsb-multistart", "--name", "gourd"])
    out = capsys.readouterr()
    assert rc == 0, out.err
    for f in ("design.csv", "design_first.csv", "design_joint.csv", "cut_pattern.svg", "shape.vtp", "summary.json",
              "gourd.png"):
        assert (tmp_path / "sq" / f).is_file(), f
    summ = json.loads((tmp_path / "sq" / "summary.json").read_text())
    assert summ["name"] == "gourd" and (summ["bulb_rows"], summ["neck_rows"], summ["n_phi"]) == (6, 8, 16)
    mm = summ["mismatch_mm"]
    assert f"{mm['improved']['silhouette_mm']:.3g} mm with strips and removed cells" in out.out


@pytest.mark.parametrize("target, removal, words", [
    (SQUASH, "none", "pass --removal both"), (SQUASH, "strips", "pass --removal both"),
    (JAR, "both", "needs a bulb-and-neck target"), (JAR, "cells", "pass --removal both")])
def test_removal_that_does_not_fit_the_target_is_refused(tmp_path, config_file, target, removal, words, capsys):
    rc = cli.main(["design", "--target", str(target), "--removal", removal, "--out", str(tmp_path / "x"),
                   "--config", str(config_file)])
    err = capsys.readouterr().err
    assert rc == 2 and words in err and err.count("\n") == 1
    assert not (tmp_path / "x").exists()
