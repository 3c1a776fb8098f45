"""`kirigami design` refuses bad input with one clear line and exit status 2 (issue 8, item 2).

Every case goes through :func:`kirigami.cli.main`, as a user would; the tables
are the analytic fixtures of ``design_tables`` (not FE results), so nothing
here runs the FE.  All but the last two cases fail before any optimiser runs.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd
import pytest
import yaml

from kirigami import cli

ROOT = Path(__file__).resolve().parents[1]
JAR = ROOT / "resources" / "targets" / "jar.csv"
HOOK = ROOT / "resources" / "targets" / "hook.csv"
L = 12.0


def run(capsys, tmp_path, config_file, tables, *, target=JAR, kind="axisymmetric", rows="3", n_phi="25", extra=()):
    cell, ring = tables
    argv = ["design", "--target", str(target), "--kind", kind, "--rows", rows, "--n-phi", n_phi,
            "--out", str(tmp_path / "out"), "--config", str(config_file), "--cell-table", str(cell),
            "--ring-table", str(ring), "--methods", "lbfgsb-multistart", *extra]
    rc = cli.main(argv)
    cap = capsys.readouterr()
    return rc, cap.err, cap.out


def target(tmp_path, text, name="t.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


BAD_TARGETS = [
    ("", "is empty"),
    ("# a note, nothing else\n", "is empty"),
    ("x,z\n50,0\n51,10\n", "missing: r"),
    ("r,z,w\n50,0,1\n51,10,1\n", "unexpected: w"),
    ("r,z\n50,0\n51,ten\n", "line 3: z = 'ten' is not a number"),
    ("r,z\n50,0\nnan,10\n", "line 3: r = nan is not finite"),
    ("r,z\n50,0\n", "a polyline needs at least 2"),
    ("r,z\n50,0\n51,10\n52,5\n", "does not increase"),
]


@pytest.mark.parametrize("text, words", BAD_TARGETS)
def test_malformed_target_file(capsys, tmp_path, config_file, tables, text, words):
    p = target(tmp_path, text)
    rc, err, _ = run(capsys, tmp_path, config_file, tables, target=p)
    assert rc == 2 and words in err and str(p) in err, err
    assert err.startswith("kirigami design: error:") and err.count("\n") == 1
    assert not (tmp_path / "out").exists()  # nothing written


def test_missing_target_file(capsys, tmp_path, config_file, tables):
    rc, err, _ = run(capsys, tmp_path, config_file, tables, target=tmp_path / "none.csv")
    assert rc == 2 and "target file" in err and "does not exist" in err


def test_missing_and_invalid_config(capsys, tmp_path, tables):
    rc, err, _ = run(capsys, tmp_path, tmp_path / "none.yaml", tables)
    assert rc == 2 and "config file" in err and "does not exist" in err
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["plastic"]["nu"] = 0.7
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    rc, err, _ = run(capsys, tmp_path, bad, tables)
    assert rc == 2 and "plastic.nu" in err and "[0, 0.5)" in err


def _table(tmp_path, frame: pd.DataFrame, name="cell.csv"):
    p = tmp_path / name
    frame.to_csv(p, index=False)
    return p


BAD_CELL_TABLES = [
    (lambda f: f.drop(columns="eps_phi"), "lacks the column(s) eps_phi"),
    (lambda f: f.assign(eps_z=f.eps_z.astype(object).where(f.index != 3, "oops")), "eps_z = 'oops' is not a number"),
    (lambda f: f.assign(eps_z=f.eps_z.where(f.index != 5)), "not finite at a point flagged converged"),
    (lambda f: f.assign(converged="maybe"), "is not a boolean"),
    (lambda f: f.iloc[:0], "no data lines"),
    (lambda f: f.iloc[1:], "is not full"),
    (lambda f: f.assign(converged=False, eps_z=float("nan"), eps_phi=float("nan")), "no grid point converged"),
]


@pytest.mark.parametrize("change, words", BAD_CELL_TABLES)
def test_bad_cell_table(capsys, tmp_path, config_file, tables, change, words):
    p = _table(tmp_path, change(pd.read_csv(tables[0])))
    rc, err, _ = run(capsys, tmp_path, config_file, (p, tables[1]))
    assert rc == 2 and words in err and "cell table" in err, err


def test_missing_and_empty_tables(capsys, tmp_path, config_file, tables):
    rc, err, _ = run(capsys, tmp_path, config_file, (tmp_path / "none.csv", tables[1]))
    assert rc == 2 and "cell table (--cell-table)" in err and "does not exist" in err
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    rc, err, _ = run(capsys, tmp_path, config_file, (empty, tables[1]))
    assert rc == 2 and "not a readable CSV" in err
    rc, err, _ = run(capsys, tmp_path, config_file, (tables[0], empty), target=HOOK, kind="path", n_phi="8")
    assert rc == 2 and "ring table" in err


def test_bad_ring_table(capsys, tmp_path, config_file, tables):
    f = pd.read_csv(tables[1])
    p = _table(tmp_path, f.assign(dtheta_rad=f.dtheta_rad[::-1].to_numpy()), "ring.csv")  # rises with d
    rc, err, _ = run(capsys, tmp_path, config_file, (tables[0], p), target=HOOK, kind="path", n_phi="8")
    assert rc == 2 and "must fall strictly" in err
    p = _table(tmp_path, f.assign(converged=[True] + [False] * (len(f) - 1)), "ring1.csv")
    rc, err, _ = run(capsys, tmp_path, config_file, (tables[0], p), target=HOOK, kind="path", n_phi="8")
    assert rc == 2 and "fewer than two converged points" in err


@pytest.mark.parametrize("args, words", [
    (["--rows", "2.5"], "'2.5' is not an integer"),
    (["--rows", "501"], "above the maximum 500"),
    (["--n-phi", "2"], "below the minimum 3"),
    (["--kind", "spiral"], "invalid choice"),
])
def test_bad_arguments_exit_2(capsys, tmp_path, config_file, tables, args, words):
    base = {"--rows": "3", "--n-phi": "25", "--kind": "axisymmetric"}
    base[args[0]] = args[1]
    argv = ["design", "--target", str(JAR), "--out", str(tmp_path / "o"), "--config", str(config_file),
            "--cell-table", str(tables[0])] + [x for kv in base.items() for x in kv]
    with pytest.raises(SystemExit) as e:
        cli.main(argv)
    assert e.value.code == 2 and words in capsys.readouterr().err


def test_out_is_a_file(capsys, tmp_path, config_file, tables):
    (tmp_path / "out").write_text("not a folder")
    rc, err, _ = run(capsys, tmp_path, config_file, tables)
    assert rc == 2 and "is not a folder" in err


def test_profile_entirely_out_of_reach_is_refused_with_the_n_phi_that_fits(capsys, tmp_path, config_file, tables):
    R = 25 * L / (2 * math.pi)  # 47.7 mm; the fixture reaches r in about [1.02, 1.5] R
    p = target(tmp_path, f"r,z\n{3 * R},0\n{3.2 * R},50\n{3 * R},100\n")
    rc, err, _ = run(capsys, tmp_path, config_file, tables, target=p)
    assert rc == 2 and "no point of the profile can be reached" in err
    assert "n_phi in [" in err and "would cover the whole profile" in err
    assert not (tmp_path / "out").exists()


def test_profile_partly_out_of_reach_warns_what_will_happen(capsys, tmp_path, config_file, tables):
    R = 25 * L / (2 * math.pi)
    p = target(tmp_path, f"r,z\n{1.1 * R},0\n{1.9 * R},25\n{1.1 * R},50\n")
    rc, err, out = run(capsys, tmp_path, config_file, tables, target=p, rows="3",
                       extra=["--log", str(tmp_path / "d.log")])
    assert rc == 0, err
    assert "warning" in err and "1 of 3 profile points lie outside" in err
    assert "closest fit" in err and "held at the radius limit" in err
    assert "lie outside" in (tmp_path / "d.log").read_text()
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["objective_terms"]["invalid_rows"] == 0
    # the rows are held inside the reachable band
    rows = pd.read_csv(tmp_path / "out" / "design.csv")
    assert rows["r_mm"].max() <= 1.5 * R + 1e-9


def test_path_length_out_of_reach_warns(capsys, tmp_path, config_file, tables):
    # 2 rows of h <= 6 (1 + 0.5) = 9 mm cannot follow a 40 mm path
    p = target(tmp_path, "x,z\n0,0\n0,40\n", "p.csv")
    rc, err, _ = run(capsys, tmp_path, config_file, tables, target=p, kind="path", rows="2", n_phi="8")
    assert rc == 0, err
    assert "length 40 mm is outside" in err and "change the number of rows" in err


def test_an_interrupted_design_leaves_the_previous_outputs_whole(capsys, tmp_path, config_file, tables, monkeypatch):
    from kirigami.plots import design as fig

    rc, err, _ = run(capsys, tmp_path, config_file, tables, rows="2")
    assert rc == 0, err
    out = tmp_path / "out"
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert {"design.csv", "summary.json", "cut_pattern.svg", "shape.vtp", "jar.png", "jar.pdf"} <= set(before)

    def interrupted(*a, **k):  # Ctrl-C after design.csv, summary.json, ... are written, before the figure
        raise KeyboardInterrupt

    monkeypatch.setattr(fig, "plot_design", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run(capsys, tmp_path, config_file, tables, rows="3")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # old set, whole; no hidden stage left

    def disk_full(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fig, "plot_design", disk_full)
    rc, err, _ = run(capsys, tmp_path, config_file, tables, rows="3")
    assert rc == 1 and "No space left on device" in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
