import copy
import shutil
from pathlib import Path

import pytest
import yaml

from design_tables import fast_config, write_cell_table, write_ring_table

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def cfg():
    """The study's default configuration (a fresh copy per test)."""
    with open(ROOT / "config.yaml") as f:
        return copy.deepcopy(yaml.safe_load(f))


def copy_workflow(dest: Path, overrides: dict, name: str = "tiny.yaml") -> Path:
    """A copy of the workflow (Snakefile, config.yaml, workflow/, resources/) in ``dest``, with the config
    ``overrides`` written to ``dest/name`` (for ``--configfile``); the study's own folder is never touched."""
    for f in ("Snakefile", "config.yaml"):
        shutil.copy2(ROOT / f, dest / f)
    for d in ("workflow", "resources"):
        shutil.copytree(ROOT / d, dest / d, ignore=shutil.ignore_patterns("__pycache__", ".*"))
    (dest / name).write_text(yaml.safe_dump(overrides))
    return dest / name


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    """The analytic cell and ring tables of ``design_tables`` (not FE results), written once per module."""
    d = tmp_path_factory.mktemp("tables")
    return write_cell_table(d / "cell_strains.csv"), write_ring_table(d / "ring.csv")


@pytest.fixture(scope="module")
def config_file(tmp_path_factory):
    """The study's config with fast optimisers and a scratch ``out_dir``, as a file (for ``--config``)."""
    d = tmp_path_factory.mktemp("cfg")
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["designs"]["optimisers"].update(fast_config()["designs"]["optimisers"])
    cfg["designs"]["optimisers"].update({"lbfgsb_starts": 1, "lbfgsb_maxiter": 60})
    cfg["out_dir"] = str(d / "results")
    p = d / "config.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p
