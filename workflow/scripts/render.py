"""Rules of the render stage: each calls kirigami.pipeline.render.<rule name>(snakemake)."""
from kirigami.pipeline import render
from kirigami.pipeline.step import run
run(render, snakemake)  # noqa: F821 (Snakemake defines it)
