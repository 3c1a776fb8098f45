"""Rules of the supercells stage: each calls kirigami.pipeline.supercells.<rule name>(snakemake)."""
from kirigami.pipeline import supercells
from kirigami.pipeline.step import run
run(supercells, snakemake)  # noqa: F821 (Snakemake defines it)
