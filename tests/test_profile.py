"""The SLURM profile parses and a dry run with it plans the sweep (no sbatch needed)."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace as NS

import pandas as pd
import pytest
import yaml
from snakemake.io import regex_from_filepattern

from kirigami.pipeline import render
from kirigami.pipeline.step import run

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "profiles" / "slurm" / "config.yaml"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
#: the two Snakemake processes of a SLURM job besides the rule's: the job's (0.38 GB) and its step's (0.37 GB)
JOB_SNAKEMAKE_MB = 900


def test_profile_parses():
    prof = yaml.safe_load(PROFILE.read_text())
    assert prof["executor"] == "slurm"
    assert prof["jobs"] >= 1
    assert {"mem_mb", "runtime"} <= set(prof["default-resources"])


# Snakemake's own parse of the workflow (its API), in a child process: the Snakefile's top level (the config
# checks, the thread variables) stays out of the test process.  Prints {rule: {norun, resources}}.
PARSE_RULES = """
import json
from pathlib import Path

from snakemake.api import SnakemakeApi
from snakemake.settings.types import OutputSettings, ResourceSettings

with SnakemakeApi(OutputSettings()) as api:
    workflow = api.workflow(resource_settings=ResourceSettings(), snakefile=Path("Snakefile"),
                            workdir=Path("."))._workflow
    rules = {r.name: {"norun": r.norun,  # a resource given as a function of the attempt counts as given
                      "resources": {k: ("function" if v.is_evaluable() else v.value) for k, v in r.resources.items()
                                    if k in ("mem_mb", "runtime")},
                      "benchmark": str(r.benchmark) if r.benchmark else None}
             for r in workflow.rules}
print("RULES=" + json.dumps(rules))
"""


def parsed_rules() -> dict:
    """Every rule of the workflow as Snakemake parses it: ``{name: {"norun": bool, "resources": {...},
    "benchmark": pattern or None}}``."""
    out = subprocess.run([sys.executable, "-c", PARSE_RULES], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    line = next(ln for ln in out.stdout.splitlines() if ln.startswith("RULES="))
    return json.loads(line[len("RULES="):])


def test_every_rule_with_a_job_has_resources():
    """Every rule Snakemake would submit as a job (all but the target-only ``all``) declares mem_mb and runtime."""
    rules = parsed_rules()
    assert {"cell_point", "ring_point", "provenance", "all"} <= set(rules), sorted(rules)
    jobs = {name: r["resources"] for name, r in rules.items() if not r["norun"]}
    assert "all" not in jobs
    missing = sorted(f"{name}: {res}" for name, res in jobs.items()
                     if not all(res.get(k) == "function" or (res.get(k) or 0) > 0 for k in ("mem_mb", "runtime")))
    assert not missing, "rules without mem_mb/runtime:\n" + "\n".join(missing)


def test_slurm_jobs_ask_for_the_rule_and_its_snakemake():
    """A SLURM job's memory (the profile's ``set-resources``, else the rule's ``mem_mb``) is at least 1.25 x the
    rule's largest benchmark ``max_rss`` (results/benchmarks) plus the job's two Snakemake processes
    (:data:`JOB_SNAKEMAKE_MB`, measured by tests/test_slurm.py); ``set-resources`` only ever raises a rule's."""
    raised = yaml.safe_load(PROFILE.read_text()).get("set-resources", {})
    rules = parsed_rules()
    assert set(raised) <= set(rules), sorted(set(raised) - set(rules))
    benchmarks = [p.relative_to(ROOT).as_posix() for p in ROOT.glob("results/benchmarks/**/*.tsv")]
    short, checked = [], 0
    for name, r in rules.items():
        mem = r["resources"].get("mem_mb")
        job = raised.get(name, {}).get("mem_mb", mem)
        if name in raised:
            assert isinstance(mem, int) and job > mem, f"{name}: set-resources {job} does not raise mem_mb {mem}"
        files = [f for f in benchmarks if r["benchmark"] and re.match(regex_from_filepattern(r["benchmark"]), f)]
        if not files or not isinstance(job, int):
            continue
        peak = max(pd.read_csv(ROOT / f, sep="\t")["max_rss"].max() for f in files)
        checked += 1
        if job < 1.25 * peak + JOB_SNAKEMAKE_MB:
            short.append(f"{name}: a job of {job} MB for a max_rss of {peak:.0f} MB")
    assert checked >= 30 and not short, short


@pytest.mark.skipif(not SNAKEMAKE.exists(), reason="snakemake not in the venv")
def test_dry_run_with_the_profile_plans_the_sweep(tmp_path):
    # the folders holding sbatch left out of the PATH (with Slurm installed that is /usr/bin, so the
    # `which` the SLURM plugin calls on import comes back through a folder of its own)
    tools = tmp_path / "bin"
    tools.mkdir()
    (tools / "which").symlink_to(shutil.which("which"))
    env = {**os.environ, "PATH": os.pathsep.join([str(tools)] + [p for p in os.environ.get("PATH", "").split(os.pathsep)
                                                                 if not (Path(p) / "sbatch").exists()])}
    assert shutil.which("sbatch", path=env["PATH"]) is None
    out = subprocess.run([str(SNAKEMAKE), "--profile", "profiles/slurm", "-n", "--config", f"out_dir={tmp_path}"],
                         cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    text = out.stdout + out.stderr
    assert "cell_point" in text and "ring_point" in text and "Group job cell_sweep" in text


def test_provenance_maps_every_file_to_its_rule_and_config(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out"
    for f in ("cells/cell_H0.500_d0.020.json", "designs/fig1e/shape.vtp", "logs/x.log", "odd.txt"):
        (out / f).parent.mkdir(parents=True, exist_ok=True)
        (out / f).write_text(f)
    pat = {"cell_point": f"{out}/cells/cell_H{{H,\\d+\\.\\d{{3}}}}_d{{d}}.json",
           "balloon": f"{out}/designs/{{name,fig1e|fig1f}}/shape.vtp"}
    rules = {n: {"outputs": [p], "output_regex": [regex_from_filepattern(p)],
                 "config_sections": ["mesh"] if n == "cell_point" else ["balloons"]} for n, p in pat.items()}
    cfg = {"mesh": {"order": 2}, "balloons": {"rows": 20}}
    smk = NS(rule="provenance", input=[], output=NS(json=str(out / "provenance.json")), wildcards=None,
             params=NS(out_dir=str(out), config=cfg, rules=rules), log=[str(tmp_path / "prov.log")],
             scriptdir=str(ROOT / "workflow" / "scripts"))
    run(render, smk)  # as the rule's script calls it
    rec = json.loads((out / "provenance.json").read_text())
    files = rec["files"]
    assert files[f"{out}/cells/cell_H0.500_d0.020.json"]["rule"] == "cell_point"
    assert files[f"{out}/cells/cell_H0.500_d0.020.json"]["config_sections"] == ["mesh"]
    assert files[f"{out}/designs/fig1e/shape.vtp"]["rule"] == "balloon"
    assert files[f"{out}/odd.txt"]["rule"] is None and f"{out}/logs/x.log" not in files
    assert rec["config"] == cfg and len(rec["config_sha256"]) == 64 and rec["versions"]["snakemake"]
