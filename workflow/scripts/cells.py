"""Rules of the cells stage: each calls kirigami.pipeline.cells.<rule name>(snakemake)."""
from kirigami.pipeline import cells
from kirigami.pipeline.step import run
run(cells, snakemake)  # noqa: F821 (Snakemake defines it)
