"""Rules of the design stage: each calls kirigami.pipeline.design.<rule name>(snakemake)."""
from kirigami.pipeline import design
from kirigami.pipeline.step import run
run(design, snakemake)  # noqa: F821 (Snakemake defines it)
