"""Rules of the removal stage: each calls kirigami.pipeline.removal.<rule name>(snakemake)."""
from kirigami.pipeline import removal
from kirigami.pipeline.step import run
run(removal, snakemake)  # noqa: F821 (Snakemake defines it)
