"""Rules of the strip stage: each calls kirigami.pipeline.strip.<rule name>(snakemake)."""
from kirigami.pipeline import strip
from kirigami.pipeline.step import run
run(strip, snakemake)  # noqa: F821 (Snakemake defines it)
