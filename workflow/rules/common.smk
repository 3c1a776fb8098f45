# Shared helpers: config validation (first thing), output paths, the list of targets.
import os
from pathlib import Path

from snakemake.utils import validate
from kirigami.inputs import config as kconfig
from kirigami import plots as kplots
from kirigami.pipeline import job_env
from kirigami.pipeline.scheduler_timers import coalesce_unless_disabled

# the package's checks first (every error, one line each, field and allowed range named),
# then Snakemake's own validation against the same schema
kconfig.validate(kconfig.as_plain(config))
validate(config, schema="../schemas/config.schema.yaml")

# one pending re-evaluation timer in Snakemake's scheduler, not a chain more per finished job (the module's
# docstring; docs/model.md section 10)
coalesce_unless_disabled()

# every job's environment (kirigami.pipeline.job_env): one BLAS/PARDISO thread (Snakemake's -c spreads the
# cores over jobs), and glibc's malloc keeping freed blocks on its heap (the FE's temporaries reuse pages)
job_env.set_defaults({**job_env.THREADS, **job_env.MALLOC})

# Rule priorities (`priority:`) put the study's critical path first on few cores: the cell sweep and
# its table (30: every design waits for it), the rings and their table (20: the hook and the squash),
# the squash and the calabash (15: the start of the longest chains, design -> column check -> FE-true
# loop), then the other designs, column checks, loops and path checks (10); the strip table only
# when a design reads it (removal.strip_model = supercell: 20, else 0); the sensitivity studies,
# supercells, resolution study and renders (0) fill the idle cores.
OUT = config["out_dir"]
ALL_TARGETS = []


def section(*keys, load_path=False):
    """A plain copy of config sections, used as params so a change reruns the rule.  ``load`` is the pressure
    only: ``load.path_fractions`` is read by the sweeps that record load paths (``load_path=True``), so a
    change to it replans those and what reads their tables, nothing else."""
    out = {k: kconfig.as_plain(config[k]) for k in keys if k in config}
    if "load" in out and not load_path:
        out["load"] = {k: v for k, v in out["load"].items() if k != "path_fractions"}
    return out


#: the ``cell_3d`` keys that say which 3D runs to make and how to compare them: no run reads them
C3_LISTS = ("points", "paper", "convergence_points", "mesh_points", "fine_points", "bulk_check", "k_bounds")


def cell_3d_run_params():
    """The sections one 3D run reads, without the ``cell_3d`` lists of points (:data:`C3_LISTS`): each run is
    named by its kind and point, so adding a point or a convergence run replans that run and the check,
    not the hour of runs already made."""
    out = section("geometry", "plastic", "elastomer", "load", "mesh", "solver", "cell_3d")
    out["cell_3d"] = {k: v for k, v in out.get("cell_3d", {}).items() if k not in C3_LISTS}
    return out


DESIGNS = [k for k in config["designs"] if k not in ("optimisers", "resolution")]
#: ``products.designs``: the designs whose renders, inflation shapes, inflation figures and movies and cut files
#: the target ``all`` asks for ("all", or a list of names; the others' stay buildable by naming their files)
PRODUCT_DESIGNS = config.get("products", {}).get("designs", "all")


def with_products(names):
    """``names`` cut to :data:`PRODUCT_DESIGNS` (every one when it is "all"), in their order."""
    return list(names) if PRODUCT_DESIGNS == "all" else [n for n in names if n in PRODUCT_DESIGNS]


REMOVAL_DESIGNS = ("squash", "calabash")


def designs_section(*names):
    """The ``designs`` section cut to its ``optimisers`` and the entries ``names``: a change to one design's
    settings replans that design's rules, not every design's."""
    keep = ("optimisers", *names)
    return {"designs": {k: kconfig.as_plain(v) for k, v in config["designs"].items() if k in keep}}


def removal_section(name=None):
    """The ``removal`` section without the other removal designs' subsections (``squash``, ``calabash``)."""
    return {"removal": {k: kconfig.as_plain(v) for k, v in config["removal"].items()
                        if k not in REMOVAL_DESIGNS or k == name}}


def inflation_params(name, *extra):
    """The sections design ``name``'s inflation movie reads (with ``load.path_fractions``), the designs, removal
    designs and balloon cases cut to that one: a change to another design's entry replans nothing of it."""
    out = section("geometry", "load", "ring", "elastomer", *extra, load_path=True)
    out.update(designs_section(name))
    out.update(removal_section(name))
    balloons = kconfig.as_plain(config.get("balloons", {}))
    if balloons:
        out["balloons"] = {**balloons, "cases": {k: v for k, v in balloons.get("cases", {}).items() if k == name}}
    return out


def design_inputs(wildcards):
    """The target and the tables a design reads: the cell table always (a path's tube radius), the ring for a path."""
    spec = config["designs"][wildcards.name]
    inputs = {"target": spec["target"], "cell_table": f"{OUT}/tables/cell_strains.csv"}
    if spec["kind"] == "path":
        inputs["ring_table"] = f"{OUT}/tables/ring.csv"
    return inputs


def _design_spec(name, kind):
    """``n_phi`` and target of design ``name`` if it is a ``kind`` design of config.designs or a removal design."""
    d = config["designs"].get(name)
    if name in DESIGNS and isinstance(d, dict) and d.get("kind") == kind:
        return {"n_phi": d["n_phi"], "target": d["target"]}
    r = config.get("removal", {}).get(name)
    if isinstance(r, dict) and "target" in r and "n_phi" in r:
        return {"n_phi": r["n_phi"], "target": r["target"]}
    return None


COLUMN_SPECS = {n: s for n in config["column"]["designs"] if (s := _design_spec(n, "axisymmetric")) is not None}
# the path designs checked by ring columns (workflow/rules/path_check.smk): the hook, the squash's neck
PATH_CHECK_SPECS = {n: s for n in config.get("path_check", {}).get("segments", {})
                    if (s := _design_spec(n, "path")) is not None}
PATH_CHECK_DESIGNS = list(PATH_CHECK_SPECS)
COLUMN_DESIGNS = list(COLUMN_SPECS)
# what a column-checked design's figure overlays: its column FE before and after the FE-true loop
FE_FIGURE_FILES = ["column_check.csv", "fe_column_check.csv", "fe_design.csv", "fe_loop.json"]


PLOTS_DIR = Path(kplots.__file__).parent


def plot_code(*names):
    """Inputs naming the plot modules that draw a figure; editing one reruns that figure and nothing upstream."""
    return [str(PLOTS_DIR / f"{n}.py") for n in names]
