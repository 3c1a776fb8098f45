"""Figure rules apart from data rules (issue 13, item 3): touching a plot module reruns only its figure.

A copy of the project (its tracked and new, not ignored, files; no results) in a scratch folder gets
every output of the workflow as an up-to-date file: each missing output is created empty, then
``snakemake --touch --forceall`` stamps them all in the order of the DAG.  Then a plot module of the
COPY is touched and ``snakemake -n`` must plan only the figure rule(s) drawing with it, plus the
report/provenance/all rules that gather every target.  The copy's ``src`` comes first on
``PYTHONPATH``, so the workflow's ``plot_code()`` (paths of the imported ``kirigami.plots``) names
the copy's plot modules, and the repository under test is never touched.
"""

from __future__ import annotations

import contextlib
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
GATHERING = {"all", "report", "provenance"}  # rules whose input is every target: they follow any change
RING_FIGURE = "results/figures/fig3b_ring.png"


def project_files() -> list[str]:
    """The tracked and the new (not ignored) files of the working tree, as it is now, without results/."""
    out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"], cwd=ROOT,
                         capture_output=True, text=True, check=True)
    return [f for f in out.stdout.split("\0") if f and not f.startswith("results/") and (ROOT / f).is_file()]


def snakemake(cwd: Path, *args: str) -> str:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(cwd / "src"), os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run(SNAKEMAKE + ["--nocolor", *args], cwd=cwd, env=env, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, f"snakemake {' '.join(args)}:\n{out.stdout[-3000:]}\n{out.stderr[-3000:]}"
    return out.stdout + out.stderr


def planned_jobs(log: str) -> dict[str, set[str]]:
    """``{rule: outputs of its planned jobs}`` from a dry run's job blocks (each block may be printed twice)."""
    jobs: dict[str, set[str]] = {}
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", log):
        head = re.match(r"(?:local)?rule (\w+):", block)
        if head:
            outputs = re.search(r"^\s+output: (.*)$", block, re.M)
            jobs.setdefault(head.group(1), set()).update(outputs.group(1).split(", ") if outputs else [])
    return jobs


@pytest.fixture(scope="module")
def stamped() -> Iterator[Path]:
    """The project copy with every workflow output present and up to date (a folder of its own, removed after)."""
    with tempfile.TemporaryDirectory(prefix="figure_rules_") as tmp:
        yield stamp(Path(tmp))


def stamp(dest: Path) -> Path:
    for f in project_files():
        (dest / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / f, dest / f)
    summary = snakemake(dest, "--forceall", "--summary", "-q", "all")
    rows = [r for r in csv.reader(summary.splitlines(), delimiter="\t") if len(r) > 2 and r[0] != "output_file"]
    assert len(rows) > 100, summary[-3000:]
    for r in rows:
        out = dest / r[0]
        out.parent.mkdir(parents=True, exist_ok=True)
        out.touch()
    time.sleep(0.05)
    snakemake(dest, "-c1", "--touch", "--forceall", "-q")
    assert "Nothing to be done" in snakemake(dest, "-n"), "the stamped copy is not up to date"
    return dest


@contextlib.contextmanager
def edited(root: Path, modules: list[str]):
    """Change the code of plot modules of the copy (a comment line appended), restore them after.

    A real edit, not a bare ``touch``: Snakemake 9 reruns a job for an input newer than its outputs only
    if the input's checksum differs from the one recorded; the restored file (same bytes) plans nothing.
    """
    paths = [root / "src" / "kirigami" / "plots" / f"{m}.py" for m in modules]
    saved = [(p, p.read_bytes(), p.stat()) for p in paths]
    for p in paths:
        p.write_text(p.read_text() + "\n# restyled\n")
    try:
        yield
    finally:
        for p, data, st in saved:
            p.write_bytes(data)
            os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))


def test_the_stamped_copy_plans_nothing(stamped):
    assert planned_jobs(snakemake(stamped, "-n")) == {}


def test_changing_the_ring_plot_reruns_only_the_ring_figure(stamped):
    with edited(stamped, ["ring"]):
        jobs = planned_jobs(snakemake(stamped, "-n"))
    figure = {rule for rule, outs in jobs.items() if RING_FIGURE in outs}
    assert len(figure) == 1, f"no single rule draws {RING_FIGURE} after a change of plots/ring.py: {jobs}"
    (rule,) = figure
    assert jobs[rule] == {RING_FIGURE, RING_FIGURE.replace(".png", ".pdf")}, jobs[rule]
    others = set(jobs) - figure - GATHERING
    assert not others, f"a change of plots/ring.py also reruns {sorted(others)}: {jobs}"


#: plot modules drawn only by on-demand rules, outside ``all`` (the 3D check, ``snakemake check_3d``)
ON_DEMAND = {"cell_3d"}
PLOT_MODULES = sorted(p.stem for p in (ROOT / "src" / "kirigami" / "plots").glob("*.py") if p.stem != "__init__")


def test_changing_every_plot_module_reruns_figures_only(stamped):
    """Every plot module at once: each job planned writes figures only (no table, design or record), and
    each module is drawn with by some figure rule."""
    with edited(stamped, PLOT_MODULES):
        log = snakemake(stamped, "-n")
    jobs = planned_jobs(log)
    data = {rule: sorted(outs) for rule, outs in jobs.items()
            if rule not in GATHERING and not all("/figures/" in o for o in outs)}
    assert not data, f"a change of the plot modules reruns rules that write data: {data}"
    unused = [m for m in PLOT_MODULES if f"src/kirigami/plots/{m}.py" not in log and m not in ON_DEMAND]
    assert not unused, f"plot modules no figure rule lists as an input (plot_code): {unused}"
    rules = "".join(f.read_text() for f in (ROOT / "workflow" / "rules").glob("*.smk"))
    assert all(f'plot_code("{m}")' in rules for m in ON_DEMAND), ON_DEMAND  # drawn by an on-demand rule
