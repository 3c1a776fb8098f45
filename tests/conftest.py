import os

# one BLAS/PARDISO thread per test process, as the workflow gives each job (workflow/rules/common.smk):
# with `pytest -n 2` on two cores, MKL's default of a thread per core oversubscribes them and its
# threads spin-wait (a third of the FE tests' CPU time).  Set before numpy loads MKL; inherited by
# every Snakemake run a test starts.  (`make test` starts pytest with glibc's malloc settings too.)
from kirigami.pipeline import job_env  # noqa: E402  (it imports nothing that loads numpy)

job_env.set_defaults(job_env.THREADS)

import copy  # noqa: E402
import shutil  # noqa: E402
from pathlib import Path  # noqa: E402

import pytest  # noqa: E402
import yaml  # noqa: E402

from design_tables import fast_config, write_cell_table, write_ring_table  # noqa: E402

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


#: the modules that run longest (a Slurm run, a pip install, runs of the workflow), longest first: collected
#: first, so that `pytest -n 2 --dist loadfile --no-loadscope-reorder` (make test) starts them at once and the other worker
#: fills in with the short ones, instead of ending on one of them with the other worker idle
SLOW_MODULES = ("test_smoke.py", "test_slurm.py", "test_reproduction.py", "test_install.py", "test_figure_rules.py",
                "test_ring_column.py", "test_cli_tool.py", "test_removal.py", "test_fe_loop.py",
                "test_supercell.py", "test_interrupt.py")


def pytest_collection_modifyitems(items):
    rank = {name: i for i, name in enumerate(SLOW_MODULES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # stable: the rest keep their order
