# Column FE check of the axisymmetric designs (DESIGN.md section 8): design rows -> one column -> check, figure.
# A design is checked if config.designs has it as axisymmetric (Eq. 1) or config.removal has it (the
# squash's bulb, the calabash: designs/<name>/design.csv written by the removal rules).


rule column_check:
    conda:
        "../envs/kirigami.yaml"
    input:
        design=f"{OUT}/designs/{{name}}/design.csv",
    output:
        csv=f"{OUT}/designs/{{name}}/column_check.csv",
        json=f"{OUT}/designs/{{name}}/column_check.json",
        vtu=f"{OUT}/designs/{{name}}/column.vtu",
        profile=f"{OUT}/designs/{{name}}/column_profile.vtu",
    wildcard_constraints:
        name="|".join(COLUMN_DESIGNS) or "no-column-design",
    log:
        f"{OUT}/logs/column_check/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/column_check/{{name}}.tsv"
    params:
        n_phi=lambda wc: COLUMN_SPECS[wc.name]["n_phi"],
        rows=lambda wc: config["column"]["row_ranges"].get(wc.name),
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "column"),
    threads: 1
    resources:
        mem_mb=7000,
        runtime=40,
    priority: 10
    script:
        "../scripts/column.py"


rule fe_loop:
    """The FE-true design: the table design corrected by its column FE and redesigned until the FE meets the target."""
    conda:
        "../envs/kirigami.yaml"
    input:
        design=f"{OUT}/designs/{{name}}/design.csv",
        check_csv=f"{OUT}/designs/{{name}}/column_check.csv",
        check_json=f"{OUT}/designs/{{name}}/column_check.json",
        target=lambda wc: COLUMN_SPECS[wc.name]["target"],
        cell_table=f"{OUT}/tables/cell_strains.csv",
        strip_table=lambda wc: [f"{OUT}/tables/strip_strains.csv"] if config["removal"]["strip_model"] == "supercell" else [],
    output:
        design=f"{OUT}/designs/{{name}}/fe_design.csv",
        csv=f"{OUT}/designs/{{name}}/fe_column_check.csv",
        json=f"{OUT}/designs/{{name}}/fe_loop.json",
        pattern=f"{OUT}/designs/{{name}}/fe_cut_pattern.svg",
    wildcard_constraints:
        name="|".join(COLUMN_DESIGNS) or "no-column-design",
    log:
        f"{OUT}/logs/fe_loop/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/fe_loop/{{name}}.tsv"
    params:
        n_phi=lambda wc: COLUMN_SPECS[wc.name]["n_phi"],
        rows=lambda wc: config["column"]["row_ranges"].get(wc.name),
        cfg=lambda wc: {**section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "column",
                                  "fe_loop"), **designs_section(), **removal_section(wc.name)},
    threads: 1
    resources:
        mem_mb=7000,
        runtime=120,
    priority: 10
    script:
        "../scripts/fe_loop.py"


rule design_summary:
    conda:
        "../envs/kirigami.yaml"
    """A design's summary.json: the design's own summary and, for a column-checked design, the check's distances."""
    input:
        summary=f"{OUT}/designs/{{name}}/design_summary.json",
        column=lambda wc: [f"{OUT}/designs/{wc.name}/column_check.json"] if wc.name in COLUMN_DESIGNS else [],
        fe_loop=lambda wc: [f"{OUT}/designs/{wc.name}/fe_loop.json"] if wc.name in COLUMN_DESIGNS else [],
        path_check=lambda wc: [f"{OUT}/designs/{wc.name}/path_check.json"] if wc.name in PATH_CHECK_DESIGNS else [],
    output:
        f"{OUT}/designs/{{name}}/summary.json",
    wildcard_constraints:
        name="|".join(DESIGNS + ["squash", "calabash"]),
    log:
        f"{OUT}/logs/design_summary/{{name}}.log",
    resources:
        mem_mb=300,
        runtime=5,
    script:
        "../scripts/column.py"


rule superposition_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        csvs=expand(f"{OUT}/designs/{{name}}/column_check.csv", name=COLUMN_DESIGNS),
        jsons=expand(f"{OUT}/designs/{{name}}/column_check.json", name=COLUMN_DESIGNS),
        fe_csvs=expand(f"{OUT}/designs/{{name}}/fe_column_check.csv", name=COLUMN_DESIGNS),
        fe_jsons=expand(f"{OUT}/designs/{{name}}/fe_loop.json", name=COLUMN_DESIGNS),
        targets=[COLUMN_SPECS[n]["target"] for n in COLUMN_DESIGNS],
        code=plot_code("column"),
    output:
        png=f"{OUT}/figures/superposition.png",
        pdf=f"{OUT}/figures/superposition.pdf",
    log:
        f"{OUT}/logs/superposition_figure.log",
    benchmark:
        f"{OUT}/benchmarks/superposition_figure.tsv"
    params:
        names=COLUMN_DESIGNS,
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/column_figures.py"


if COLUMN_DESIGNS:
    ALL_TARGETS += expand(f"{OUT}/designs/{{name}}/{{f}}", name=COLUMN_DESIGNS,
                          f=["column_check.csv", "column_check.json", "column.vtu", "column_profile.vtu",
                             "fe_design.csv", "fe_column_check.csv", "fe_loop.json", "fe_cut_pattern.svg"])
    ALL_TARGETS += [f"{OUT}/figures/superposition.png", f"{OUT}/figures/superposition.pdf"]
