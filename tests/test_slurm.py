"""The smoke study through a real one-node Slurm (issue 21): submitted, queued, run, collected, retried.

``tests/cluster/start_slurm.sh`` starts a Slurm private to a temp folder (munged, slurmctld, slurmd; no
accounting database, so the SLURM plugin reads job states from ``squeue``).  The test runs a target set
of the smoke study through ``--profile profiles/slurm`` in a copy of the workflow, and the same targets
locally at the same time, then checks:

- every job went through Slurm and both runs' tables and records agree to ``|a - b| <= 1e-12 |b| + 1e-14``
  (:func:`kirigami.pipeline.reproduction.compare_results`, the comparison of ``make reproduce``);
- the cell meshes and points ran as one Slurm job of the group ``cell_sweep``;
- the ring job whose first Slurm job had its step killed (state FAILED) was resubmitted once and completed;
- every job's ``max_rss`` is under its rule's ``mem_mb`` and its time under its ``runtime``; Slurm's own
  record of each job (state, elapsed against its time limit, ``--mem``) goes into the evidence log
  (:data:`EVIDENCE`, ``$TMPDIR/kirigami-slurm-evidence.log``).

The target set, not the whole smoke study: 66 jobs through Slurm plus a local run do not fit the test's
four minutes on two cores, so it is one grouped cell sweep, a ring, the cell table, a design and its
column check: every kind of resource the profile sets.  Skipped, with the reason, when Slurm cannot be
started (not root and no Slurm installed, no Linux); ``KIRIGAMI_SLURM_REQUIRED=1`` (``.ci/run``) turns
that skip into a failure.
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from importlib.util import find_spec
from pathlib import Path

import pandas as pd
import pytest
import yaml

from conftest import ROOT, copy_workflow
from kirigami.checks.reproduction import Tolerance
from kirigami.pipeline.reproduction import FolderReference, compare_results, out_of_tolerance

pytestmark = pytest.mark.slurm

SNAKEMAKE = Path(sys.executable).with_name("snakemake")
CLUSTER = ROOT / "tests" / "cluster"
REQUIRED = os.environ.get("KIRIGAMI_SLURM_REQUIRED") == "1"
TARGETS = ("tables/cell_strains.csv", "rings/ring_d0.020.json", "designs/jar/column_check.csv")
FAIL_ONCE = "rule_ring_point_wildcards_0.020"  # the Slurm comment of the job made to fail on its first try
SQUEUE = "%i|%k|%T|%M|%l|%m|%C|%N"              # id, comment, state, elapsed, time limit, --mem, CPUs, node
TOL = Tolerance(rtol=1e-12, atol=1e-14)
TIMEOUT = 600
#: the test's evidence (squeue, sstat, slurmctld's job records, the run's log), kept after the test's temp folders go
EVIDENCE = Path(tempfile.gettempdir()) / "kirigami-slurm-evidence.log"


def unavailable(reason: str):
    """Skip (fail when Slurm is required, as in CI) with the reason Slurm cannot run here."""
    (pytest.fail if REQUIRED else pytest.skip)(reason)


def slurm_cmd(env: dict, *args: str) -> str:
    out = subprocess.run(list(args), env=env, capture_output=True, text=True, timeout=60)
    return out.stdout


@pytest.fixture(scope="module")
def slurm():
    """A running one-node Slurm: ``{"state": dir, "env": environment with its SLURM_CONF}``; stopped after."""
    if not sys.platform.startswith("linux"):
        unavailable("Slurm's daemons need Linux")
    if find_spec("snakemake_executor_plugin_slurm") is None:
        unavailable("snakemake-executor-plugin-slurm is not installed (pip install -e '.[cluster]')")
    if shutil.which("slurmctld", path=os.environ.get("PATH", "") + ":/usr/sbin") is None and os.geteuid() != 0:
        unavailable("Slurm is not installed and installing it (apt-get) needs root")
    state = Path(tempfile.mkdtemp(prefix="kslurm-", dir="/tmp"))  # a short path: munge's socket name is limited
    try:
        out = subprocess.run(["bash", str(CLUSTER / "start_slurm.sh"), str(state)], capture_output=True,
                             text=True, timeout=600)
        if out.returncode != 0:
            unavailable(f"the one-node Slurm did not start: {(out.stdout + out.stderr).strip()[-800:]}")
        env = {**os.environ, "SLURM_CONF": str(state / "slurm.conf"),
               "PATH": f"{state / 'bin'}:{os.environ.get('PATH', '')}:/usr/sbin"}
        yield {"state": state, "env": env}
    finally:
        subprocess.run(["bash", str(CLUSTER / "stop_slurm.sh"), str(state)], capture_output=True, timeout=120)
        shutil.rmtree(state, ignore_errors=True)


def kilobytes(rss: str) -> int:
    """sstat's ``115672K`` / ``1.5G`` / ``0`` in kB."""
    m = re.fullmatch(r"([\d.]+)([KMG]?)", rss.strip())
    return int(float(m.group(1)) * {"": 1 / 1024, "K": 1, "M": 1024, "G": 1024**2}[m.group(2)]) if m else 0


def fail_first_try(env: dict, comment: str, done: threading.Event, seen: dict):
    """Kill the job step of the first Slurm job with ``comment`` once it runs (its batch script then exits
    non-zero: state FAILED), and keep the largest MaxRSS ``sstat`` reports of every running job's steps."""
    killed = None
    while not done.wait(0.5):
        for line in slurm_cmd(env, "squeue", "-h", "-t", "R", "-o", "%i|%k").splitlines():
            jid, _, com = line.partition("|")
            for row in slurm_cmd(env, "sstat", "-a", "-n", "-P", "-j", jid, "--format=JobID,MaxRSS").splitlines():
                step, _, rss = row.partition("|")
                seen[step] = max(seen.get(step, 0), kilobytes(rss))
            if killed is None and com == comment and f"{jid}.0" in seen:
                subprocess.run(["scancel", "--signal=KILL", f"{jid}.0"], env=env, timeout=60)
                killed = jid
    seen["killed"] = killed


def job_resources(log: str) -> dict:
    """``{benchmark file: (rule, mem_mb, runtime)}`` of every job Snakemake's log announces."""
    found = {}
    for block in re.split(r"\n\s*\[[^\]]+\]\n", log):
        rule = re.search(r"^\s*rule (\w+):", block, re.M)
        bench = re.search(r"^\s*benchmark: (\S+)", block, re.M)
        res = re.search(r"^\s*resources: .*\bmem_mb=(\d+).*\bruntime=(\d+)", block, re.M)
        if rule and bench and res:
            found[bench.group(1)] = (rule.group(1), int(res.group(1)), int(res.group(2)))
    return found


def run_both(works: dict[str, Path], env: dict, cores: str) -> dict:
    """The targets through Slurm (the profile) and locally, at the same time, each in its own copy of the
    workflow with the same relative ``out_dir`` (so that the paths a record holds agree); returns their
    outputs and logs."""
    runs = {}
    for name, work in works.items():
        args = ["--configfile", "smoke.yaml", "--config", "out_dir=out", "--"] + [f"out/{t}" for t in TARGETS]
        pre = (["--profile", str(ROOT / "profiles" / "slurm"), "--cores", cores, "--slurm-no-account",
                "--slurm-status-command", "squeue", "--slurm-init-seconds-before-status-checks", "1"]
               if name == "slurm" else ["-c1", "-q"])
        log = (work / f"{name}.log").open("w")
        runs[name] = {"out": work / "out", "log": work / f"{name}.log",
                      "proc": subprocess.Popen([str(SNAKEMAKE), *pre, *args], cwd=work, env=env, stdout=log,
                                               stderr=subprocess.STDOUT)}
    for r in runs.values():
        try:
            r["rc"] = r["proc"].wait(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            r["proc"].kill()
            r["rc"] = "timeout"
    return runs


def test_smoke_targets_through_one_node_slurm(slurm, tmp_path):
    env, state = slurm["env"], slurm["state"]
    node = slurm_cmd(env, "sinfo", "-h", "-N", "-o", "%N|%c|%m").split()[0].split("|")
    if int(node[2]) < 7000:
        unavailable(f"the node has {node[2]} MB; the column check asks 7000 MB (workflow/rules/column.smk)")
    works = {name: tmp_path / name for name in ("slurm", "local")}
    for w in works.values():
        w.mkdir()
        copy_workflow(w, yaml.safe_load((ROOT / "tests" / "smoke.yaml").read_text()), "smoke.yaml")
    work = works["slurm"]
    done, seen = threading.Event(), {}
    watcher = threading.Thread(target=fail_first_try, args=(env, FAIL_ONCE, done, seen), daemon=True)
    t0 = time.monotonic()
    watcher.start()
    runs = run_both(works, env, node[1])
    wall = time.monotonic() - t0
    done.set()
    watcher.join(timeout=60)

    jobs = sorted((ln.split("|") for ln in slurm_cmd(env, "squeue", "--states=all", "-h", "-o", SQUEUE).splitlines()),
                  key=lambda j: int(j[0]))
    slog = runs["slurm"]["log"].read_text()
    resources = job_resources(slog)
    rows = []
    for bench, (rule, mem_mb, runtime) in sorted(resources.items()):
        bench = work / bench  # the log names it relative to the workflow's copy
        b = pd.read_csv(bench, sep="\t").iloc[-1] if bench.is_file() else {"max_rss": float("nan"), "s": float("nan")}
        rows.append({"rule": rule, "job": Path(bench).stem, "max_rss_MB": b["max_rss"], "mem_mb": mem_mb,
                     "s": b["s"], "runtime_s": 60 * runtime})
    table = pd.DataFrame(rows)
    # what Slurm counted for each job: the batch step (the job's Snakemake) plus its CPUs' largest steps
    used = {j[0]: (seen.get(f"{j[0]}.batch", 0) + sum(sorted((v for k, v in seen.items() if k.startswith(f"{j[0]}.")
                                                               and k[len(j[0]) + 1:].isdigit()), reverse=True)[:int(j[6])])) / 1024
            for j in jobs}
    failed_logs = "".join(f"\n# {f}\n" + f.read_text()[-3000:] for j in jobs if j[2] != "COMPLETED"
                          for f in (work / ".snakemake" / "slurm_logs").rglob(f"{j[0]}.log"))
    evidence = EVIDENCE
    evidence.write_text(
        f"wall time of both runs: {wall:.0f} s; node {node}\n\n# squeue --states=all -o '{SQUEUE}'\n"
        + "\n".join("|".join(j) for j in jobs)
        + f"\n\n# largest MaxRSS (kB) sstat saw per step; killed job: {seen.get('killed')}\n"
        + "\n".join(f"{k}|{v}" for k, v in sorted(seen.items()) if k != "killed")
        + "\n\n# per Slurm job: MB sstat saw (batch + largest steps) against --mem\n"
        + "\n".join(f"{j[0]}|{j[1]}|{used[j[0]]:.0f} MB|{j[5]}" for j in jobs)
        + "\n\n# jobcomp.log (slurmctld's record of every finished job)\n" + (state / "jobcomp.log").read_text()
        + "\n# per job: max_rss against mem_mb, time against runtime (benchmark files of the Slurm run)\n"
        + table.to_string() + "\n\n# snakemake --profile profiles/slurm log\n" + slog
        + "\n# the Slurm logs of the jobs that did not complete\n" + failed_logs)
    print(f"Slurm evidence: {evidence} ({wall:.0f} s)\n" + evidence.read_text()[:6000])

    assert runs["slurm"]["rc"] == 0, slog[-4000:]
    assert runs["local"]["rc"] == 0, runs["local"]["log"].read_text()[-4000:]
    # every job went through Slurm: one Slurm job per job, the cell sweep as one group job, no local job
    comments = [j[1] for j in jobs]
    assert sum(c.startswith("rule_cell_sweep") for c in comments) == 1, comments
    assert not any(c.startswith("rule_cell_point") for c in comments), comments
    assert {"rule_cell_table", "rule_design_wildcards_jar", "rule_column_check_wildcards_jar"} <= set(comments)
    assert "Group job cell_sweep" in slog and table["rule"].value_counts().get("cell_point") == 4
    # the ring's first Slurm job failed and the job was resubmitted once
    ring = [j[2] for j in jobs if j[1] == FAIL_ONCE]
    assert seen["killed"] is not None and ring == ["FAILED", "COMPLETED"], (seen, jobs)
    assert "Trying to restart job" in slog
    assert all(j[2] == "COMPLETED" for j in jobs if j[1] != FAIL_ONCE), jobs
    # the profile's numbers against what the jobs used
    assert set(table["rule"]) == {"cell_point", "cell_table", "ring_point", "design", "column_check"}
    assert (table["max_rss_MB"] < table["mem_mb"]).all() and (table["s"] < table["runtime_s"]).all(), table
    over = [j for j in jobs if j[2] == "COMPLETED" and used[j[0]] >= kilobytes(j[5]) / 1024]
    assert not over, (over, used)
    # the same results as the local run
    report = compare_results(runs["slurm"]["out"], FolderReference(runs["local"]["out"]), TOL)
    assert {"tables/cell_strains.csv", "rings/ring_d0.020.json", "designs/jar/design.csv",
            "designs/jar/column_check.csv"} <= set(report["files"])
    assert report["ok"], out_of_tolerance(report)
