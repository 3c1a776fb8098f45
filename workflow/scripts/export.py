"""Rules of the export stage: each calls kirigami.pipeline.export.<rule name>(snakemake)."""
from kirigami.pipeline import export
from kirigami.pipeline.step import run
run(export, snakemake)  # noqa: F821 (Snakemake defines it)
