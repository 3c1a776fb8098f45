"""Rules of the path check stage: each calls kirigami.pipeline.path_check.<rule name>(snakemake)."""
from kirigami.pipeline import path_check
from kirigami.pipeline.step import run
run(path_check, snakemake)  # noqa: F821 (Snakemake defines it)
