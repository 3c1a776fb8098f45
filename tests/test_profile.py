"""The SLURM profile parses and a dry run with it plans the sweep (no sbatch needed)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "profiles" / "slurm" / "config.yaml"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def test_profile_parses():
    prof = yaml.safe_load(PROFILE.read_text())
    assert prof["executor"] == "slurm"
    assert prof["jobs"] >= 1
    assert {"mem_mb", "runtime"} <= set(prof["default-resources"])


def test_every_rule_with_a_job_has_resources():
    files = sorted((ROOT / "workflow" / "rules").glob("*.smk"))
    assert len(files) >= 9
    for smk in files:
        for block in smk.read_text().split("\nrule ")[1:]:
            name = block.split(":", 1)[0]
            assert "mem_mb=" in block and "runtime=" in block, f"rule {name} in {smk.name} has no mem_mb/runtime"


@pytest.mark.skipif(not SNAKEMAKE.exists(), reason="snakemake not in the venv")
def test_dry_run_with_the_profile_plans_the_sweep(tmp_path):
    env = {**os.environ, "PATH": os.pathsep.join(p for p in os.environ.get("PATH", "").split(os.pathsep)
                                                 if not (Path(p) / "sbatch").exists())}
    assert shutil.which("sbatch", path=env["PATH"]) is None
    out = subprocess.run([str(SNAKEMAKE), "--profile", "profiles/slurm", "-n", "--config", f"out_dir={tmp_path}"],
                         cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    text = out.stdout + out.stderr
    assert "cell_point" in text and "ring_point" in text and "Group job cell_sweep" in text


def test_provenance_maps_every_file_to_its_rule_and_config(tmp_path, monkeypatch):
    import json
    from types import SimpleNamespace as NS

    from snakemake.io import regex_from_filepattern

    from kirigami.pipeline import rules as kw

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
    kw.provenance([], NS(json=str(out / "provenance.json")), NS(out_dir=str(out), config=cfg, rules=rules), None,
                  [str(tmp_path / "prov.log")])
    rec = json.loads((out / "provenance.json").read_text())
    files = rec["files"]
    assert files[f"{out}/cells/cell_H0.500_d0.020.json"]["rule"] == "cell_point"
    assert files[f"{out}/cells/cell_H0.500_d0.020.json"]["config_sections"] == ["mesh"]
    assert files[f"{out}/designs/fig1e/shape.vtp"]["rule"] == "balloon"
    assert files[f"{out}/odd.txt"]["rule"] is None and f"{out}/logs/x.log" not in files
    assert rec["config"] == cfg and len(rec["config_sha256"]) == 64 and rec["versions"]["snakemake"]
