"""Rules of the two-shape stage: each calls kirigami.pipeline.two_shape.<rule name>(snakemake)."""
from kirigami.pipeline import two_shape
from kirigami.pipeline.step import run
run(two_shape, snakemake)  # noqa: F821 (Snakemake defines it)
