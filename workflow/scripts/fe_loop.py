"""Rules of the FE-true stage: each calls kirigami.pipeline.fe_loop.<rule name>(snakemake)."""
from kirigami.pipeline import fe_loop
from kirigami.pipeline.step import run
run(fe_loop, snakemake)  # noqa: F821 (Snakemake defines it)
