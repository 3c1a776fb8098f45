# Shared helpers: config validation (first thing), output paths, the list of targets.
from snakemake.utils import validate
from kirigami import config as kconfig
from kirigami.logs import log_to

validate(config, schema="../schemas/config.schema.yaml")
kconfig.check_config(config)

OUT = config["out_dir"]
ALL_TARGETS = []


def section(*keys):
    """A plain copy of config sections, used as params so a change reruns the rule."""
    return {k: kconfig.as_plain(config[k]) for k in keys}
