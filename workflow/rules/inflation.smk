# Every design along its inflation (issue 17): its shape at each recorded pressure of the load-path tables,
# the figure of its shapes at several pressures, and its movie from the deflated cylinder to the design pressure.
from kirigami.pipeline import plan as kplan

INFLATION = kplan.inflation_designs(config) if "inflation" in config else {}
if INFLATION:
    kplan.check_settings(config)  # each error names its key (inflation.figure_fractions, ...)
INFLATION_NAMES = list(INFLATION)


# one job per design (rule inflation_<name>), so that a change to one design replans its own inflation only
for _name in INFLATION_NAMES:

    rule:
        name:
            f"inflation_{_name}"
        conda:
            "../envs/kirigami.yaml"
        input:
            design=[f"{OUT}/designs/{_name}/design.csv"],
            shape=[f"{OUT}/designs/{_name}/shape.vtp"],
            cell_path=f"{OUT}/tables/cell_strains_path.csv",
            ring_path=f"{OUT}/tables/ring_path.csv",
        output:
            shapes=[f"{OUT}/designs/{_name}/{f}" for f in kplan.shape_files(config, _name)],
            rows=[f"{OUT}/designs/{_name}/inflation_rows.csv"],
            lines=[f"{OUT}/designs/{_name}/inflation_lines.csv"],
            record=[f"{OUT}/designs/{_name}/inflation.json"],
        log:
            f"{OUT}/logs/inflation/{_name}.log",
        benchmark:
            f"{OUT}/benchmarks/inflation/{_name}.tsv"
        params:
            cfg=inflation_params(_name),
            names=[_name],
        resources:
            mem_mb=1400,
            runtime=10,
        script:
            "../scripts/inflation_shapes.py"

    if with_products([_name]):
        ALL_TARGETS += list(getattr(rules, f"inflation_{_name}").output)


rule inflation_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        lines=f"{OUT}/designs/{{name}}/inflation_lines.csv",
        record=f"{OUT}/designs/{{name}}/inflation.json",
        code=plot_code("inflation"),
    output:
        png=report(f"{OUT}/figures/{{name}}_inflation.png", caption="../report/inflation.rst", category="Inflation",
                   labels={"design": "{name}", "kind": "figure"}),
        pdf=f"{OUT}/figures/{{name}}_inflation.pdf",
    wildcard_constraints:
        name="|".join(INFLATION_NAMES) or "^$",
    log:
        f"{OUT}/logs/figures/{{name}}_inflation.log",
    benchmark:
        f"{OUT}/benchmarks/figures/{{name}}_inflation.tsv"
    params:
        cfg=section("inflation"),
    resources:
        mem_mb=600,
        runtime=5,
    script:
        "../scripts/inflation_figures.py"


rule inflation_movie:
    conda:
        "../envs/kirigami.yaml"
    input:
        design=f"{OUT}/designs/{{name}}/design.csv",
        pattern=f"{OUT}/designs/{{name}}/cut_pattern.svg",
        cell_path=f"{OUT}/tables/cell_strains_path.csv",
        ring_path=f"{OUT}/tables/ring_path.csv",
        code=plot_code("inflation", "render"),
    output:
        gif=report(f"{OUT}/figures/{{name}}_inflation.gif", caption="../report/inflation_movie.rst", category="Inflation",
                   labels={"design": "{name}", "kind": "movie"}),
    wildcard_constraints:
        name="|".join(INFLATION_NAMES) or "^$",
    log:
        f"{OUT}/logs/inflation_movie/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/inflation_movie/{{name}}.tsv"
    params:
        cfg=lambda wc: inflation_params(wc.name, "inflation"),
    resources:
        mem_mb=1200,
        runtime=10,
    script:
        "../scripts/inflation_figures.py"


ALL_TARGETS += [f"{OUT}/figures/{n}_inflation.{ext}" for n in with_products(INFLATION_NAMES) for ext in ("png", "gif")]
