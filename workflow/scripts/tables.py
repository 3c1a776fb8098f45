"""Rules of the tables stage: each calls kirigami.pipeline.tables.<rule name>(snakemake)."""
from kirigami.pipeline import tables
from kirigami.pipeline.step import run
run(tables, snakemake)  # noqa: F821 (Snakemake defines it)
