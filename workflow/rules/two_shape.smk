# One balloon, two shapes (issue 17): the rows whose profile follows target A at P_A and target B at P_B,
# on the load-path tables; the column FE at both pressures; the figure.
TWO_SHAPE = config.get("two_shape", {})
TWO_SHAPE_NAME = TWO_SHAPE.get("name", "two_shape")
TWO_SHAPE_DIR = f"{OUT}/designs/{TWO_SHAPE_NAME}"

if TWO_SHAPE.get("enabled", False):
    ALL_TARGETS += [f"{TWO_SHAPE_DIR}/summary.json", f"{OUT}/figures/{TWO_SHAPE_NAME}.png", f"{OUT}/figures/{TWO_SHAPE_NAME}.pdf"]


rule two_shape_design:
    conda:
        "../envs/kirigami.yaml"
    input:
        cell_path=f"{OUT}/tables/cell_strains_path.csv",
        target_A=TWO_SHAPE.get("target_A", []),
        target_B=TWO_SHAPE.get("target_B", []),
    output:
        design=f"{TWO_SHAPE_DIR}/design.csv",
        design_A=f"{TWO_SHAPE_DIR}/design_A.csv",
        design_B=f"{TWO_SHAPE_DIR}/design_B.csv",
        shape_A=f"{TWO_SHAPE_DIR}/shape_A.vtp",
        shape_B=f"{TWO_SHAPE_DIR}/shape_B.vtp",
        spread=f"{TWO_SHAPE_DIR}/load_path_spread.csv",
        pattern=f"{TWO_SHAPE_DIR}/cut_pattern.svg",
        summary=f"{TWO_SHAPE_DIR}/design_summary.json",
    log:
        f"{OUT}/logs/two_shape_design.log",
    benchmark:
        f"{OUT}/benchmarks/two_shape_design.tsv"
    params:
        spec=kconfig.as_plain(TWO_SHAPE),
        cfg={**section("geometry", "targets"), **designs_section()},
    resources:
        mem_mb=1000,
        runtime=60,
    priority: 10
    script:
        "../scripts/two_shape.py"


rule two_shape_check:
    conda:
        "../envs/kirigami.yaml"
    input:
        design_A=f"{TWO_SHAPE_DIR}/design_A.csv",
        design_B=f"{TWO_SHAPE_DIR}/design_B.csv",
        summary=f"{TWO_SHAPE_DIR}/design_summary.json",
        target_A=TWO_SHAPE.get("target_A", []),
        target_B=TWO_SHAPE.get("target_B", []),
    output:
        check_A=f"{TWO_SHAPE_DIR}/column_check_A.csv",
        check_B=f"{TWO_SHAPE_DIR}/column_check_B.csv",
        summary=f"{TWO_SHAPE_DIR}/summary.json",
    log:
        f"{OUT}/logs/two_shape_check.log",
    benchmark:
        f"{OUT}/benchmarks/two_shape_check.tsv"
    params:
        spec=kconfig.as_plain(TWO_SHAPE),
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "column", "targets"),
    resources:
        mem_mb=7000,
        runtime=60,
    priority: 10
    script:
        "../scripts/two_shape.py"


rule two_shape_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        design=f"{TWO_SHAPE_DIR}/design.csv",
        summary=f"{TWO_SHAPE_DIR}/summary.json",
        spread=f"{TWO_SHAPE_DIR}/load_path_spread.csv",
        check_A=f"{TWO_SHAPE_DIR}/column_check_A.csv",
        check_B=f"{TWO_SHAPE_DIR}/column_check_B.csv",
        code=plot_code("two_shape"),
    output:
        png=report(f"{OUT}/figures/{TWO_SHAPE_NAME}.png", caption="../report/two_shape.rst", category="Inverse design"),
        pdf=f"{OUT}/figures/{TWO_SHAPE_NAME}.pdf",
    log:
        f"{OUT}/logs/figures/{TWO_SHAPE_NAME}.log",
    benchmark:
        f"{OUT}/benchmarks/figures/{TWO_SHAPE_NAME}.tsv"
    params:
        cfg=section("targets"),
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/two_shape.py"
