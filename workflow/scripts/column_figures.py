"""Rules of the column stage's figure: each calls kirigami.pipeline.column_figures.<rule name>(snakemake)."""
from kirigami.pipeline import column_figures
from kirigami.pipeline.step import run
run(column_figures, snakemake)  # noqa: F821 (Snakemake defines it)
