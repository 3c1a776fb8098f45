"""Figure rules of the design stage: each calls kirigami.pipeline.design_figures.<rule name>(snakemake)."""
from kirigami.pipeline import design_figures
from kirigami.pipeline.step import run
run(design_figures, snakemake)  # noqa: F821 (Snakemake defines it)
