"""Rules inflation_<name> (one per design): each calls kirigami.pipeline.inflation.inflation(snakemake)."""
from kirigami.pipeline import inflation
from kirigami.pipeline.step import run
run(inflation, snakemake, rule="inflation")  # noqa: F821 (Snakemake defines it)
