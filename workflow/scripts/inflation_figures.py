"""Rules inflation_figure, inflation_movie: each calls kirigami.pipeline.inflation_figures.<rule name>(snakemake)."""
from kirigami.pipeline import inflation_figures
from kirigami.pipeline.step import run
run(inflation_figures, snakemake)  # noqa: F821 (Snakemake defines it)
