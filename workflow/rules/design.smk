# Inverse design (Eqs. 1-6): target + strain tables -> optimised rows -> design table, cut file, shape; figures from those.

rule design:
    conda:
        "../envs/kirigami.yaml"
    input:
        unpack(design_inputs),
    output:
        design=f"{OUT}/designs/{{name}}/design.csv",
        summary=f"{OUT}/designs/{{name}}/design_summary.json",
        pattern=f"{OUT}/designs/{{name}}/cut_pattern.svg",
        shape=f"{OUT}/designs/{{name}}/shape.vtp",
    wildcard_constraints:
        name="|".join(DESIGNS),
    log:
        f"{OUT}/logs/design/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/design/{{name}}.tsv"
    params:
        spec=lambda wc: kconfig.as_plain(config["designs"][wc.name]),
        cfg={**section("geometry", "load", "ring", "targets"), **designs_section()},
    resources:
        mem_mb=1000,
        runtime=60,
    priority: 10
    script:
        "../scripts/design.py"


rule design_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        design=f"{OUT}/designs/{{name}}/design.csv",
        summary=f"{OUT}/designs/{{name}}/design_summary.json",
        fe=lambda wc: [f"{OUT}/designs/{wc.name}/{f}" for f in FE_FIGURE_FILES] if wc.name in COLUMN_DESIGNS else [],
        code=plot_code("design"),
    output:
        png=report(f"{OUT}/figures/{{name}}.png", caption="../report/design.rst", category="Inverse design", labels={"design": "{name}"}),
        pdf=f"{OUT}/figures/{{name}}.pdf",
    wildcard_constraints:
        name="|".join(DESIGNS),
    log:
        f"{OUT}/logs/figures/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/figures/{{name}}.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/design_figures.py"


rule jar_resolution:
    conda:
        "../envs/kirigami.yaml"
    input:
        target=config["designs"][config["designs"]["resolution"]["design"]]["target"],
        cell_table=f"{OUT}/tables/cell_strains.csv",
    output:
        csv=f"{OUT}/tables/jar_resolution.csv",
    log:
        f"{OUT}/logs/jar_resolution.log",
    benchmark:
        f"{OUT}/benchmarks/jar_resolution.tsv"
    params:
        cfg={**section("geometry", "load", "ring", "targets"),
             **designs_section("resolution", config["designs"]["resolution"]["design"])},
    resources:
        mem_mb=1000,
        runtime=120,
    script:
        "../scripts/design.py"


rule jar_resolution_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        csv=f"{OUT}/tables/jar_resolution.csv",
        code=plot_code("design"),
    output:
        png=report(f"{OUT}/figures/jar_resolution.png", caption="../report/jar_resolution.rst", category="Inverse design"),
        pdf=f"{OUT}/figures/jar_resolution.pdf",
    log:
        f"{OUT}/logs/figures/jar_resolution.log",
    benchmark:
        f"{OUT}/benchmarks/figures/jar_resolution.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/design_figures.py"


ALL_TARGETS += expand(
    f"{OUT}/designs/{{name}}/{{f}}", name=DESIGNS, f=["design.csv", "summary.json", "cut_pattern.svg", "shape.vtp"]
)
ALL_TARGETS += expand(f"{OUT}/figures/{{name}}.{{ext}}", name=DESIGNS, ext=["png", "pdf"])
ALL_TARGETS += [f"{OUT}/tables/jar_resolution.csv", f"{OUT}/figures/jar_resolution.png"]
