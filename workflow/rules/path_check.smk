# FE check of the path designs (issue 19): segments of their rows as ring columns against the ring table.
# A design is checked if config.path_check.segments has it: a path design of config.designs (the hook) or
# removal.squash (its neck rows).

# PATH_CHECK_SPECS, PATH_CHECK_DESIGNS: workflow/rules/common.smk


rule path_check_mesh:
    """The ring model on the path check's mesh against the ring table (the coarsening's convergence check)."""
    conda:
        "../envs/kirigami.yaml"
    input:
        ring_table=f"{OUT}/tables/ring.csv",
    output:
        f"{OUT}/tables/path_check_mesh.json",
    log:
        f"{OUT}/logs/path_check_mesh.log",
    benchmark:
        f"{OUT}/benchmarks/path_check_mesh.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "ring", "path_check"),
    resources:
        mem_mb=3000,
        runtime=5,
    priority: 10
    script:
        "../scripts/path_check.py"


rule path_check:
    conda:
        "../envs/kirigami.yaml"
    input:
        design=f"{OUT}/designs/{{name}}/design.csv",
        mesh=f"{OUT}/tables/path_check_mesh.json",
        ring_table=f"{OUT}/tables/ring.csv",
    output:
        csv=f"{OUT}/designs/{{name}}/path_check.csv",
        json=f"{OUT}/designs/{{name}}/path_check.json",
        design=f"{OUT}/designs/{{name}}/path_design.csv",
        pattern=f"{OUT}/designs/{{name}}/path_cut_pattern.svg",
    wildcard_constraints:
        name="|".join(PATH_CHECK_DESIGNS) or "no-path-check-design",
    log:
        f"{OUT}/logs/path_check/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/path_check/{{name}}.tsv"
    params:
        n_phi=lambda wc: PATH_CHECK_SPECS[wc.name]["n_phi"],
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "ring", "path_check"),
    threads: 1
    resources:
        mem_mb=8000,
        runtime=10,
    priority: 10
    script:
        "../scripts/path_check.py"


rule path_check_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        csvs=expand(f"{OUT}/designs/{{name}}/path_check.csv", name=PATH_CHECK_DESIGNS),
        jsons=expand(f"{OUT}/designs/{{name}}/path_check.json", name=PATH_CHECK_DESIGNS),
        code=plot_code("path_check"),
    output:
        png=report(f"{OUT}/figures/path_check.png", caption="../report/path_check.rst", category="Checks"),
        pdf=f"{OUT}/figures/path_check.pdf",
    log:
        f"{OUT}/logs/path_check_figure.log",
    benchmark:
        f"{OUT}/benchmarks/path_check_figure.tsv"
    params:
        names=PATH_CHECK_DESIGNS,
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/path_check.py"


if PATH_CHECK_DESIGNS:
    ALL_TARGETS += expand(f"{OUT}/designs/{{name}}/{{f}}", name=PATH_CHECK_DESIGNS,
                          f=["path_check.csv", "path_check.json", "path_design.csv", "path_cut_pattern.svg"])
    ALL_TARGETS += [f"{OUT}/tables/path_check_mesh.json", f"{OUT}/figures/path_check.png", f"{OUT}/figures/path_check.pdf"]
