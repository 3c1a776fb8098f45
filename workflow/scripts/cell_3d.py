"""Rules of the 3D check stage: each calls kirigami.pipeline.cell_3d.<rule name>(snakemake)."""
from kirigami.pipeline import cell_3d
from kirigami.pipeline.step import run
run(cell_3d, snakemake)  # noqa: F821 (Snakemake defines it)
