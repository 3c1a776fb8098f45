"""Rules of the ring stage: each calls kirigami.pipeline.ring.<rule name>(snakemake)."""
from kirigami.pipeline import ring
from kirigami.pipeline.step import run
run(ring, snakemake)  # noqa: F821 (Snakemake defines it)
