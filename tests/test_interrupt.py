"""Interrupting the workflow mid-sweep loses nothing and leaves nothing half-written (issue 8, item 4).

A copy of the workflow (Snakefile, workflow/, config.yaml, resources/) in a scratch folder runs a
sweep of three tiny order-1 cells with one core.  As soon as the first cell's record exists and
the next cell's solve has begun, the whole process group gets SIGINT (Ctrl-C).  Then: every file left parses, no temporary survives;
a rerun completes the sweep without recomputing the finished points (their files keep their
mtime and bytes).  The study's own folder and its .snakemake/ are never touched.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import copy_workflow

SNAKEMAKE = [sys.executable, "-m", "snakemake"]
POINTS = [0.02, 0.04, 0.06]  # the softer cells: a solve of a second or more, to land the signal in
TARGETS = [f"out/cells/cell_H0.500_d{d:.3f}.json" for d in POINTS]


TINY = {
    "out_dir": "out",
    "mesh": {"order": 1, "size_slit_mm": 0.3, "size_panel_mm": 4.0, "size_hinge_mm": 0.3},
    "cell_grid": {"H_over_L": [0.5], "delta1_over_L": POINTS, "fields_for": []},
}


def snakemake(cwd: Path, log: Path, *extra: str, **kw) -> subprocess.Popen:
    """Start Snakemake on the tiny sweep; its output goes to ``log`` (a pipe could fill and stall it)."""
    env = {**os.environ, "MKL_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    with open(log, "w") as f:
        return subprocess.Popen(SNAKEMAKE + ["-c1", "--configfile", "tiny.yaml", "--nocolor", *extra, *TARGETS], cwd=cwd,
                                env=env, stdout=f, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                preexec_fn=_default_sigint, **kw)


def _default_sigint() -> None:
    """Let Ctrl-C through: a test run started in the background (CI) inherits SIGINT ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


JOB = re.compile(r"rule cell_point:\n(?:\s+\w+: .*\n)*?\s+output: (\S+)\n(?:\s+\w+: .*\n)*?\s+jobid: (\d+)")


def finished(log: str) -> set[str]:
    """The cell records whose cell_point job Snakemake reports finished in ``log``."""
    outputs = {jobid: out for out, jobid in JOB.findall(log)}
    return {outputs[j] for j in re.findall(r"Finished jobid: (\d+) \(Rule: cell_point\)", log) if j in outputs}


def mid_solve(root: Path, log: Path) -> bool:
    """One cell finished (as Snakemake sees it) and the solve of another begun (its log exists)."""
    done = finished(log.read_text())
    started = {f"out/cells/cell_{p.stem}.json" for p in (root / "out" / "logs" / "cell_point").glob("*.log")}
    return bool(done) and bool(started - done)


def leftovers(out: Path) -> list[str]:
    """Temporaries and half-written files under ``out``: hidden files, ``*.tmp``, unparsable JSON."""
    bad = []
    for p in out.rglob("*"):
        if p.is_file() and (p.name.startswith(".") or p.suffix == ".tmp" or ".tmp" in p.name):
            bad.append(f"temporary {p}")
        elif p.suffix == ".json":
            try:
                json.loads(p.read_text())
            except ValueError:
                bad.append(f"unparsable {p}")
    return bad


def test_interrupted_sweep_resumes_without_recomputing_or_partial_files(tmp_path):
    copy_workflow(tmp_path, TINY)
    cells = tmp_path / "out" / "cells"
    log1, log2 = tmp_path / "run1.log", tmp_path / "run2.log"
    proc = snakemake(tmp_path, log1, start_new_session=True)  # its own process group: the signal reaches its jobs
    t0 = time.monotonic()
    try:
        while not mid_solve(tmp_path, log1):
            if proc.poll() is not None:
                pytest.fail("the workflow ended before the first cell was written:\n" + log1.read_text()[-3000:])
            if time.monotonic() - t0 > 90:
                pytest.fail("no cell record after 90 s:\n" + log1.read_text()[-3000:])
            time.sleep(0.05)
        time.sleep(0.2)  # into the solve of the next point
        # Ctrl-C, repeated until Snakemake gives up (a single one can land while it is between jobs)
        deadline = time.monotonic() + 60
        while proc.poll() is None and time.monotonic() < deadline:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(timeout=0.5)
            except subprocess.TimeoutExpired:
                pass
    finally:
        if proc.poll() is None:  # only the group this test started
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    log1 = log1.read_text()
    assert proc.returncode != 0, "the interrupt did not stop the workflow:\n" + log1

    done = {t: ((tmp_path / t).stat().st_mtime_ns, (tmp_path / t).read_bytes()) for t in finished(log1)}
    assert 1 <= len(done) < len(POINTS), f"the interrupt came too late to test anything: {sorted(done)}\n{log1}"
    assert not leftovers(tmp_path / "out"), leftovers(tmp_path / "out")

    # resume; --rerun-incomplete recomputes a point whose job was killed after it had written its file
    # (Snakemake cannot know that file is whole, and refuses to go on without the flag)
    rerun = snakemake(tmp_path, log2, "--rerun-incomplete", start_new_session=True)
    try:
        rerun.wait(timeout=120)
    finally:
        if rerun.poll() is None:
            os.killpg(rerun.pid, signal.SIGKILL)
            rerun.wait()
    log2 = log2.read_text()
    assert rerun.returncode == 0, log2
    assert sorted(p.name for p in cells.glob("*.json")) == sorted(Path(t).name for t in TARGETS)
    for name, (mtime, data) in done.items():
        p = tmp_path / name
        assert p.stat().st_mtime_ns == mtime and p.read_bytes() == data, f"{name} was recomputed"
    assert not leftovers(tmp_path / "out"), leftovers(tmp_path / "out")
    for t in TARGETS:
        rec = json.loads((tmp_path / t).read_text())
        assert rec["converged"] and rec["eps_phi"] is not None
    # the rerun ran only what was missing
    assert log2.count("rule cell_point") == len(POINTS) - len(done), log2
