# Shared helpers: config validation (first thing), output paths, the list of targets.
import os

from snakemake.utils import validate
from kirigami import config as kconfig
from kirigami.logs import log_to
from kirigami import workflow as kw

validate(config, schema="../schemas/config.schema.yaml")
kconfig.check_config(config)

# one BLAS/PARDISO thread per job: Snakemake's -c spreads the cores over jobs
for _var in ("MKL_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

OUT = config["out_dir"]
ALL_TARGETS = []


def section(*keys):
    """A plain copy of config sections, used as params so a change reruns the rule."""
    return {k: kconfig.as_plain(config[k]) for k in keys}
