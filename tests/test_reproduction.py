"""The proof of reproduction (issue 15): the comparison, two runs from scratch, and a fresh clone's state.

- the comparison of tables and records: tolerance, NaN, text columns, timing keys left out;
- a tiny copy of the workflow (three order-1 cells and their table) run twice from scratch: the second
  run reproduces the first within tolerance; a value edited by hand is reported with its file and column;
- a fresh clone of this repository, after ``workflow/mark_current.sh`` (the step of ``make setup``), has nothing to do,
  and a changed config value plans only the rules that read it.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, copy_workflow
from kirigami.checks.reproduction import (Tolerance, compare_record, compare_table, compared, design_distances,
                                          distances_agree, table_distances_agree, tally, verdict)
from kirigami.pipeline import reproduction

TOL = Tolerance(rtol=1e-6, atol=1e-9)
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
ENV = {**os.environ, "MKL_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


# --------------------------------------------------------------------------- the comparison


def test_table_within_and_out_of_tolerance():
    ref = b"H_over_L,eps_z,status\n0.5,0.1,ok\n1.0,,ok\n"
    same = b"H_over_L,eps_z,status\n0.5,0.10000001,ok\n1.0,,ok\n"
    off = b"H_over_L,eps_z,status\n0.5,0.11,ok\n1.0,,failed\n"
    r = compare_table(same, ref, TOL)
    assert r["ok"] and r["columns"]["eps_z"]["max_abs_diff"] == pytest.approx(1e-8)
    r = compare_table(off, ref, TOL)
    assert not r["ok"]
    assert r["columns"]["eps_z"]["max_rel_diff"] == pytest.approx(0.1)
    assert r["columns"]["status"] == {"ok": False, "cells_differing": 1}
    assert r["columns"]["H_over_L"]["ok"]
    assert not compare_table(b"a,b\n1,2\n", b"a,c\n1,2\n", TOL)["ok"]
    assert not compare_table(b"a\n1\n", b"a\n1\n2\n", TOL)["ok"]


def test_a_relative_change_is_compared_as_the_ratio_it_was_made_from():
    """``rel_eps = eps / eps_ref - 1`` near zero: 4e-9 on it is the strains' 1e-8 round-off (reproduced), 1e-5 is
    not, though both are far over 1e-6 of the value itself."""
    ref = b"size_factor,eps,rel_eps\n1,0.06238,-0.00121\n"
    near = b"size_factor,eps,rel_eps\n1,0.06238,-0.001209996\n"
    off = b"size_factor,eps,rel_eps\n1,0.06238,-0.00120\n"
    assert compare_table(near, ref, TOL)["ok"]
    r = compare_table(off, ref, TOL)
    assert not r["ok"] and r["columns"]["rel_eps"]["max_abs_diff"] == pytest.approx(1e-5)


def test_record_leaves_and_run_properties():
    ref = {"eps_phi": 0.4, "rows": [{"H": 1.0}, {"H": 2.0}], "wall_time_s": 3.0, "target": {"path": "a.csv"},
           "status": "converged"}
    now = {"eps_phi": 0.4 + 1e-12, "rows": [{"H": 1.0}, {"H": 2.0}], "wall_time_s": 99.0,
           "target": {"path": "/elsewhere/a.csv"}, "status": "converged"}
    assert compare_record(json.dumps(now).encode(), json.dumps(ref).encode(), TOL)["ok"]
    now["rows"][1]["H"] = 2.5
    now["status"] = "failed"
    r = compare_record(json.dumps(now).encode(), json.dumps(ref).encode(), TOL)
    assert not r["ok"] and r["n_faults"] == 2
    assert any(f.startswith("rows[1].H: 2.5 vs 2.0") for f in r["faults"])
    assert not compared("wall_time_s") and not compared("fe_loop_s") and not compared("full_study_commit")
    assert compared("eps_phi") and compared("shape_mismatch_mm") and compared("n_rows") and compared("objective")


def test_tally_counts_units():
    files = {"cells/a.json": {"ok": True}, "cells/b.json": {"ok": False}, "designs/jar/design.csv": {"ok": True},
             "designs/jar/summary.json": {"ok": False}, "designs/hook/design.csv": {"ok": True},
             "tables/ring.csv": {"ok": True}}
    counts = tally(files)
    assert counts["cells"] == {"reproduced": 1, "total": 2, "failed": ["cells/b.json"]}
    assert counts["designs"] == {"reproduced": 1, "total": 2, "failed": ["jar"], "by_distances": []}
    assert verdict(counts) == "reproduced: 1/2 cells, 1/2 designs, 1/1 tables within tolerance"
    counts = tally(files, by_distances=frozenset({"jar", "cells/b.json"}))  # the tier is for designs only
    assert counts["designs"] == {"reproduced": 2, "total": 2, "failed": [], "by_distances": ["jar"]}
    assert counts["cells"]["failed"] == ["cells/b.json"]


def write_design(folder: Path, H_mm: float, fe_max_mm: float) -> None:
    d = folder / "designs" / "jar"
    d.mkdir(parents=True, exist_ok=True)
    (d / "design.csv").write_text(f"row,H_mm\n0,{H_mm}\n")
    (d / "summary.json").write_text(json.dumps({"objective": 1e-5 * H_mm, "shape_mismatch_mm": 0.336,
                                                "fe_target_max_mm": fe_max_mm, "fe_target_rms_mm": 0.44}))


def test_a_design_moved_in_its_flat_valley_is_reproduced_by_its_distances_only(tmp_path):
    """Variables moved 1e-3 relative (an optimiser's flat valley): reproduced when every distance to the target
    agrees within design_mm, not when one distance moved more, nor with the tier off."""
    write_design(tmp_path / "ref", 20.0, 0.855)
    write_design(tmp_path / "near", 20.02, 0.821)
    write_design(tmp_path / "far", 20.02, 1.155)
    ref = reproduction.FolderReference(tmp_path / "ref")
    tier = Tolerance(rtol=1e-6, atol=1e-9, design_mm=0.25)
    near = reproduction.compare_results(tmp_path / "near", ref, tier)
    assert near["ok"] and not near["files"]["designs/jar/design.csv"]["ok"]
    assert near["counts"]["designs"]["by_distances"] == ["jar"] and near["designs"]["jar"]["distances_agree"]
    assert near["verdict"] == "reproduced: 1/1 designs (1 by their distances within 0.25 mm) within tolerance"
    assert reproduction.out_of_tolerance(near) == []
    far = reproduction.compare_results(tmp_path / "far", ref, tier)
    assert not far["ok"] and far["counts"]["designs"]["failed"] == ["jar"]
    assert any(line.startswith("designs/jar/summary.json: fe_target_max_mm") for line in reproduction.out_of_tolerance(far))
    assert not reproduction.compare_results(tmp_path / "near", ref, TOL)["ok"]  # the tier off (design_mm = 0)


def test_a_two_pressure_design_counts_its_states_distances():
    """A design at two pressures (the two-shape balloon) holds its distances per state and per state's column
    check: they are what its distances tier compares, and one moved too far fails it."""
    def summary(fe_b: float) -> dict:
        return {"objective": 0.675, "states": {
            "A": {"shape_mismatch_mm": 0.028, "column_check": {"fe_target_max_mm": 1.08, "column_check_rms_mm": 0.78}},
            "B": {"shape_mismatch_mm": 0.057, "column_check": {"fe_target_max_mm": fe_b}}}}

    assert set(design_distances(summary(0.95))) == {
        "states.A.shape_mismatch_mm", "states.A.column_check.fe_target_max_mm",
        "states.A.column_check.column_check_rms_mm", "states.B.shape_mismatch_mm",
        "states.B.column_check.fe_target_max_mm"}
    tier = Tolerance(design_mm=0.25)
    assert distances_agree(summary(1.10), summary(0.95), tier)
    assert not distances_agree(summary(1.30), summary(0.95), tier)
    assert not distances_agree(summary(0.95), summary(0.95), Tolerance())  # the tier off


def test_a_table_of_designs_is_reproduced_by_its_rows_distances():
    """jar_resolution.csv's rows are designs: their distances (mm, and over R) within design_mm, their keys
    exactly, the optimisers' evaluation counts not compared."""
    head = "n_z,n_phi,R_mm,optimiser,objective_mm,max_distance_over_R,evaluations\n"
    ref = (head + "4,15,28.6,lbfgsb,3.6,0.10,3108\n5,20,38.2,lbfgsb,4.1,0.20,3992\n").encode()
    moved = (head + "4,15,28.6,lbfgsb,3.7,0.105,4108\n5,20,38.2,lbfgsb,4.0,0.201,2992\n").encode()
    tier = Tolerance(rtol=1e-6, atol=1e-9, design_mm=0.25)
    assert not compare_table(moved, ref, tier)["ok"] and table_distances_agree(moved, ref, tier)
    far = moved.replace(b"0.105", b"0.12")  # 0.02 x 28.6 mm = 0.57 mm
    assert not table_distances_agree(far, ref, tier)
    rekeyed = moved.replace(b"5,20,38.2", b"6,20,38.2")
    assert not table_distances_agree(rekeyed, ref, tier)
    assert not table_distances_agree(moved, ref, Tolerance())


# --------------------------------------------------------------------------- two runs from scratch

POINTS = [0.10, 0.14, 0.18]  # stiff, quick cells
TINY = {"out_dir": "out", "mesh": {"order": 1, "size_slit_mm": 0.3, "size_panel_mm": 4.0, "size_hinge_mm": 0.3},
        "cell_grid": {"H_over_L": [0.5], "delta1_over_L": POINTS, "fields_for": []}}


def run_tiny(cwd: Path) -> None:
    out = subprocess.run(SNAKEMAKE + ["-c2", "--configfile", "tiny.yaml", "--forceall", "-q", "--nocolor",
                                      "out/tables/cell_strains.csv"], cwd=cwd, env=ENV, capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]


def test_two_runs_from_scratch_reproduce_and_an_edit_is_caught(tmp_path, capsys):
    copy_workflow(tmp_path, TINY)
    run_tiny(tmp_path)
    shutil.copytree(tmp_path / "out", tmp_path / "first")
    shutil.rmtree(tmp_path / "out")
    run_tiny(tmp_path)
    args = ["--results", str(tmp_path / "out"), "--reference-dir", str(tmp_path / "first"),
            "--config", str(tmp_path / "config.yaml"), "--out", str(tmp_path / "report.json")]
    assert reproduction.main(args) == 0
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["ok"] and report["counts"]["cells"] == {"reproduced": 3, "total": 3, "failed": []}
    assert report["counts"]["tables"]["total"] == 2   # cell_strains.csv and its load path, cell_strains_path.csv
    assert "reproduced: 3/3 cells, 2/2 tables within tolerance" in capsys.readouterr().out

    table = tmp_path / "first" / "tables" / "cell_strains.csv"  # a committed value edited by hand
    text = table.read_text().splitlines()
    head = text[0].split(",")
    row = text[1].split(",")
    col = head.index("eps_phi")
    row[col] = repr(float(row[col]) * 1.01)
    table.write_text("\n".join([text[0], ",".join(row), *text[2:]]) + "\n")
    assert reproduction.main(args) == 1
    printed = capsys.readouterr().out
    assert "out of tolerance: tables/cell_strains.csv: column eps_phi" in printed
    assert "NOT reproduced: 3/3 cells, 1/2 tables" in printed
    report = json.loads((tmp_path / "report.json").read_text())
    assert not report["files"]["tables/cell_strains.csv"]["columns"]["eps_phi"]["ok"]
    assert report["files"]["tables/cell_strains.csv"]["columns"]["eps_z"]["ok"]


# --------------------------------------------------------------------------- a fresh clone


def planned(cwd: Path) -> list[tuple[str, str]]:
    """``(rule, wildcards)`` of every job ``snakemake -n`` plans in ``cwd``."""
    out = subprocess.run(SNAKEMAKE + ["-n", "--nocolor"], cwd=cwd, env=ENV, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    text = out.stdout + out.stderr
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", text):
        m = re.match(r"(?:local)?rule (\w+):", block.strip())
        if m:
            w = re.search(r"^\s+wildcards: (.*)$", block, re.M)
            jobs.append((m.group(1), w.group(1) if w else ""))
    return jobs


def test_fresh_clone_is_in_a_known_state(tmp_path):
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True, timeout=300)
    # the step of make setup, with the running environment's snakemake; not `make state`, whose install
    # rule would see the clone's newer pyproject.toml and reinstall this environment from the clone
    snakemake = Path(sys.executable).with_name("snakemake")
    out = subprocess.run(["sh", "workflow/mark_current.sh"], cwd=clone, env={**ENV, "SNAKEMAKE": str(snakemake)},
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "marking the committed results current" in out.stdout
    assert planned(clone) == []
    assert subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=clone, capture_output=True,
                          text=True).stdout == ""  # marking current changes no tracked file

    config = clone / "config.yaml"
    text = config.read_text()
    config.write_text(re.sub(r"(?m)^(  Jm_sensitivity: \[.*?)25\.0\]", r"\g<1>26.0]", text))
    assert {r for r, _ in planned(clone)} == {"strip_calibration", "strip_gent", "provenance", "all"}

    jar = re.sub(r"(?m)^(  jar:\n(?:    .*\n)*?    rows: )10\b", r"\g<1>11", text, count=1)
    assert jar != text
    config.write_text(jar)
    jobs = planned(clone)
    rules = {r for r, _ in jobs}
    assert {"design", "column_check", "fe_loop", "jar_resolution"} <= rules
    assert not rules & {"cell_point", "ring_point", "squash", "calabash", "balloon", "strip_calibration"}
    names = {re.search(r"name=(\w+)", w).group(1) for _, w in jobs if "name=" in w}
    assert names == {"jar"}, jobs
