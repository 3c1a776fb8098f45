# Kirigami-inspired inflatables (Jin et al., Adv. Mater. 2020): the whole study.
# Rules are declarations; the physics lives in src/kirigami.  `snakemake -c2`.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/cell.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/ring.smk"
include: "workflow/rules/strip.smk"
include: "workflow/rules/design.smk"
include: "workflow/rules/removal.smk"
include: "workflow/rules/column.smk"
include: "workflow/rules/path_check.smk"
include: "workflow/rules/two_shape.smk"
include: "workflow/rules/export.smk"
include: "workflow/rules/inflation.smk"
include: "workflow/rules/render.smk"
include: "workflow/rules/cell_3d.smk"


rule all:
    default_target: True
    input:
        ALL_TARGETS,
