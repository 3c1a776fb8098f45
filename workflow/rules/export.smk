# Fabrication files of every design folder: the cut file as DXF and 1:1 PDF, the shape as STL/PLY.
# Reads only what the design rules wrote, so no design is recomputed.
from kirigami.pipeline import plan as kplan

# the designs, the balloons and every folder a rule writes a literal shape.vtp into (squash, calabash, ...)
EXPORT_NAMES = list(dict.fromkeys(DESIGNS + list(config["balloons"]["cases"])
                                  + kplan.shape_names(workflow.rules, f"{OUT}/designs")))


rule export:
    conda:
        "../envs/kirigami.yaml"
    input:
        pattern=f"{OUT}/designs/{{name}}/cut_pattern.svg",
        summary=f"{OUT}/designs/{{name}}/summary.json",
        design=f"{OUT}/designs/{{name}}/design.csv",
        shape=f"{OUT}/designs/{{name}}/shape.vtp",
    output:
        dxf=f"{OUT}/designs/{{name}}/cut_pattern.dxf",
        pdf=f"{OUT}/designs/{{name}}/cut_pattern.pdf",
        stl=f"{OUT}/designs/{{name}}/shape.stl",
        ply=f"{OUT}/designs/{{name}}/shape.ply",
    wildcard_constraints:
        name="|".join(EXPORT_NAMES),
    log:
        f"{OUT}/logs/export/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/export/{{name}}.tsv"
    params:
        cfg=section("export"),
    resources:
        mem_mb=800,
        runtime=5,
    script:
        "../scripts/export.py"


ALL_TARGETS += expand(f"{OUT}/designs/{{name}}/{{f}}", name=with_products(EXPORT_NAMES),
                      f=["cut_pattern.dxf", "cut_pattern.pdf", "shape.stl", "shape.ply"])
