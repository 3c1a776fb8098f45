"""Rules of the inflation stage: each calls kirigami.pipeline.inflation.<rule name>(snakemake)."""
from kirigami.pipeline import inflation
from kirigami.pipeline.step import run
run(inflation, snakemake)  # noqa: F821 (Snakemake defines it)
