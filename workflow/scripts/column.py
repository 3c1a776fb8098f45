"""Rules of the column stage: each calls kirigami.pipeline.column.<rule name>(snakemake)."""
from kirigami.pipeline import column
from kirigami.pipeline.step import run
run(column, snakemake)  # noqa: F821 (Snakemake defines it)
