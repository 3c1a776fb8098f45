"""Rules of the sensitivity stage: each calls kirigami.pipeline.sensitivity.<rule name>(snakemake)."""
from kirigami.pipeline import sensitivity
from kirigami.pipeline.step import run
run(sensitivity, snakemake)  # noqa: F821 (Snakemake defines it)
