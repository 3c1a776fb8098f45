"""The whole study from scratch on a fresh clone: ``make setup``, then ``make reproduce``.

``make reproduce`` reruns every job of the clone of this checkout's ``HEAD`` (``snakemake -c2
--forceall``) and compares what it computed with the committed results (``results/reproduction.json``).
``full_study_s`` is the ``make reproduce`` wall time (the comparison included, about a second),
``reproduce_setup_s`` the set-up before it, ``study_job_minutes`` the sum of every job's own wall time
(``results/benchmarks/**/*.tsv`` of the jobs it ran; per rule in ``study_job_minutes_by_rule``), ``study_job_cpu_minutes`` their CPU time (the figure that
holds when other work shares the cores), ``study_snakemake_cpu_s`` the CPU time of the ``snakemake``
process itself (its scheduling, not its jobs; sampled from ``/proc`` every 5 s, so up to 5 s short, and
absent where there is no ``/proc``), ``full_study_reproduced`` the report's verdict.  The report is copied
to this checkout's ``results/reproduction.json``: the proof that the committed results reproduce.  It
takes as long as the study, so ``python -m benchmarks`` runs it only when named: ``study``.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import pandas as pd

from .common import ROOT, record, summary


def job_seconds(clone: Path, since: float) -> tuple[float, float, dict[str, float]]:
    """Wall and CPU seconds summed over the jobs the run ran, and the wall minutes per rule: the
    benchmark files (``s``, ``cpu_time``; ``<rule>/<job>.tsv`` or ``<rule>.tsv``) written after ``since`` (the
    on-demand rules' committed files, such as the 3D check's, are not rerun)."""
    bench = clone / "results" / "benchmarks"
    files = [f for f in sorted(bench.rglob("*.tsv")) if f.stat().st_mtime >= since]
    rows = [pd.read_csv(f, sep="\t").iloc[-1] for f in files]
    by_rule: dict[str, float] = {}
    for f, r in zip(files, rows):
        rule = f.parent.name if f.parent != bench else f.stem
        by_rule[rule] = by_rule.get(rule, 0.0) + float(r["s"]) / 60.0
    return sum(float(r["s"]) for r in rows), sum(float(r["cpu_time"]) for r in rows), by_rule


def process_cpu_s(pid: int) -> float | None:
    """User plus system CPU seconds of process ``pid`` (``/proc/<pid>/stat`` fields 14 and 15), None if gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def snakemake_pid(clone: Path) -> int | None:
    """The pid of the ``snakemake`` command (not one of its jobs' scripts) working in ``clone``, or None."""
    for proc in Path("/proc").glob("[0-9]*"):
        try:
            args = (proc / "cmdline").read_bytes().split(b"\0")
            if any(a.endswith(b"bin/snakemake") for a in args) and Path(proc / "cwd").resolve() == clone:
                return int(proc.name)
        except OSError:
            continue
    return None


def watch_snakemake_cpu(clone: Path, done: threading.Event, seen: dict) -> None:
    """Sample the CPU of the clone's ``snakemake`` process into ``seen["cpu_s"]`` until ``done``."""
    pid = None
    while not done.wait(5.0):
        pid = pid or snakemake_pid(clone)
        cpu = process_cpu_s(pid) if pid else None
        if cpu is not None:
            seen["cpu_s"] = cpu


def main(workdir: str | None = None) -> dict:
    base = Path(workdir or tempfile.mkdtemp(prefix="kirigami-fresh-"))
    clone = base / "clone"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    t0 = time.perf_counter()
    subprocess.run(["make", "setup"], cwd=clone, check=True, stdout=subprocess.DEVNULL)
    t1, start = time.perf_counter(), time.time()
    seen, finished = {}, threading.Event()
    watcher = threading.Thread(target=watch_snakemake_cpu, args=(clone.resolve(), finished, seen), daemon=True)
    watcher.start()
    with open(base / "reproduce.log", "w") as log:
        done = subprocess.run(["make", "reproduce"], cwd=clone, stdout=log, stderr=subprocess.STDOUT)
    t2 = time.perf_counter()
    finished.set()
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=clone, capture_output=True, text=True).stdout.strip()
    report = clone / "results" / "reproduction.json"
    verdict = json.loads(report.read_text())["verdict"] if report.is_file() else None
    if report.is_file():
        shutil.copy2(report, ROOT / "results" / "reproduction.json")
    job_s, job_cpu_s, by_rule = job_seconds(clone, since=start)
    out = {"full_study_s": t2 - t1, "full_study_s_stats": summary([t2 - t1]), "reproduce_setup_s": t1 - t0,
           "reproduce_setup_s_stats": summary([t1 - t0]),
           "full_study_ok": done.returncode == 0, "full_study_commit": commit, "full_study_reproduced": verdict,
           "study_job_minutes": job_s / 60, "study_job_cpu_minutes": job_cpu_s / 60,
           "study_job_minutes_by_rule": by_rule,
           **({"study_snakemake_cpu_s": seen["cpu_s"]} if "cpu_s" in seen else {}),
           "full_study_how": "fresh clone of HEAD, make setup, then make reproduce (snakemake -c2 --forceall and the "
                             "comparison with the committed results); the steps of benchmarks/full_study.py"}
    print(f"make reproduce from scratch: {out['full_study_s'] / 60:.1f} min (set-up before it {t1 - t0:.0f} s), "
          f"{'ok' if out['full_study_ok'] else 'FAILED, see ' + str(base / 'reproduce.log')}; clone in {clone}")
    record(out)
    return out


if __name__ == "__main__":
    main(*sys.argv[1:2])
