"""The whole workflow on the smoke config (``tests/smoke.yaml``), in a copy of the project: every rule's wiring.

Meshes, grids and optimisers are cut down, so the numbers are not the study's: the run checks that every
rule of ``all`` runs from scratch, that every cell of the smoke grid converged, and that afterwards
Snakemake has nothing left to do.  It is the longest test (about 4 minutes on two cores); make test
collects it first (``tests/conftest.py``), so it runs beside the others.
"""

import subprocess
import sys
from pathlib import Path

import pandas as pd
import yaml

from conftest import ROOT, copy_workflow

SNAKEMAKE = Path(sys.executable).with_name("snakemake")


def test_every_rule_of_all_runs_on_the_smoke_config(tmp_path):
    smoke = yaml.safe_load((ROOT / "tests" / "smoke.yaml").read_text())
    smoke["out_dir"] = "out"
    copy_workflow(tmp_path, smoke, "smoke.yaml")
    run = subprocess.run([str(SNAKEMAKE), "-c2", "--configfile", "smoke.yaml", "--forceall", "-q", "--nocolor"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=1200)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-5000:]
    cells = pd.read_csv(tmp_path / "out" / "tables" / "cell_strains.csv")
    assert len(cells) == len(smoke["cell_grid"]["H_over_L"]) * len(smoke["cell_grid"]["delta1_over_L"])
    assert cells.converged.all(), cells
    for f in ("provenance.json", "figures/fig1_balloons.png", "designs/jar/fe_loop.json",
              "designs/squash/cut_pattern.dxf", "figures/squash_inflation.gif"):
        assert (tmp_path / "out" / f).is_file(), f
    assert not (tmp_path / "out" / "designs" / "fig1e" / "cut_pattern.dxf").exists()  # products.designs
    dry = subprocess.run([str(SNAKEMAKE), "-n", "--configfile", "smoke.yaml", "--nocolor"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=300)
    assert dry.returncode == 0 and "Nothing to be done" in dry.stdout + dry.stderr, dry.stdout[-3000:]
