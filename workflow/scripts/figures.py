"""Rules of the figures stage: each calls kirigami.pipeline.figures.<rule name>(snakemake)."""
from kirigami.pipeline import figures
from kirigami.pipeline.step import run
run(figures, snakemake)  # noqa: F821 (Snakemake defines it)
