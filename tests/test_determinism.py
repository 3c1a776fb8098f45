"""Two runs of the same coarse config give the same numbers and byte-identical tables (issue 8, item 5).

Two tiny order-1 cells are meshed and solved twice through the package (as the workflow's
rules do: mesh, solve, gather); the records must agree to 1e-12 and the tables byte for byte.
A second process with one BLAS/PARDISO thread (the workflow's setting, workflow/rules/common.smk)
must write the same table as this one.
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

from kirigami.files import write_csv
from kirigami.geometry.mesh import load_mesh, save_mesh
from kirigami.models import cell, sweep_tables
from kirigami.pipeline.cells import write_solved

ROOT = Path(__file__).resolve().parents[1]
TINY_MESH = {"order": 1, "size_slit_mm": 0.3, "size_panel_mm": 4.0, "size_hinge_mm": 0.3}
POINTS = [(0.5, 0.18), (0.5, 0.14)]
#: fields of a record that measure the machine, not the result
TIMING = {"setup_s", "solve_s", "timing"}


def tiny_config() -> dict:
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["mesh"] = dict(TINY_MESH)
    return cfg


def sweep(cfg: dict, out: Path) -> list[dict]:
    """Mesh, solve and tabulate the tiny sweep into ``out`` as the workflow would (each mesh also saved, to compare)."""
    records = []
    for H, d in POINTS:
        tag = f"H{H:.3f}_d{d:.3f}"
        save_mesh(out / f"{tag}.npz", cell.build_mesh(cfg, H, d))
        solved = cell.point_state(cfg, H, d, load_mesh(out / f"{tag}.npz"))
        write_solved(solved, out / f"{tag}.json")
        records.append(solved.record)
    write_csv(out / "cell_strains.csv", sweep_tables.cell_table(records))
    return records


def _compare(a, b, where=""):
    if isinstance(a, dict):
        assert set(a) == set(b), where
        for k in a:
            if k not in TIMING:
                _compare(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for k, (x, y) in enumerate(zip(a, b)):
            _compare(x, y, f"{where}[{k}]")
    elif isinstance(a, float):
        assert abs(a - b) <= 1e-12 * max(1.0, abs(a)), f"{where}: {a!r} != {b!r}"
    else:
        assert a == b, where


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    cfg = tiny_config()
    dirs = [tmp_path_factory.mktemp(f"run{k}") for k in (1, 2)]
    return dirs, [sweep(cfg, d) for d in dirs]


def test_meshes_are_identical(two_runs):
    (a, b), _ = two_runs
    for H, d in POINTS:
        ma, mb = load_mesh(a / f"H{H:.3f}_d{d:.3f}.npz"), load_mesh(b / f"H{H:.3f}_d{d:.3f}.npz")
        np.testing.assert_array_equal(ma.mesh.p, mb.mesh.p)
        np.testing.assert_array_equal(ma.mesh.t, mb.mesh.t)


def test_records_agree_to_1e_12(two_runs):
    (a, b), (ra, rb) = two_runs
    for x, y in zip(ra, rb):
        assert x["converged"] and y["converged"]
        _compare(x, y)
    for H, d in POINTS:  # and the files on disk, which the table rule reads
        tag = f"H{H:.3f}_d{d:.3f}.json"
        _compare(json.loads((a / tag).read_text()), json.loads((b / tag).read_text()))


def test_tables_are_byte_identical(two_runs):
    (a, b), _ = two_runs
    assert (a / "cell_strains.csv").read_bytes() == (b / "cell_strains.csv").read_bytes()


def test_table_is_the_same_with_two_blas_threads(two_runs, tmp_path):
    # the runs above have one BLAS/PARDISO thread (tests/conftest.py); this process gets two
    (a, _), _ = two_runs
    env = {**os.environ, "MKL_NUM_THREADS": "2", "OMP_NUM_THREADS": "2", "OPENBLAS_NUM_THREADS": "2"}
    code = ("import sys; sys.path.insert(0, 'tests'); from pathlib import Path; import test_determinism as t; "
            f"t.sweep(t.tiny_config(), Path({str(tmp_path)!r}))")
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, check=True, capture_output=True, timeout=120)
    assert (tmp_path / "cell_strains.csv").read_bytes() == (a / "cell_strains.csv").read_bytes()
