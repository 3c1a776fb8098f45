# Inverse design (Eqs. 1-6): target + strain tables -> optimised rows -> design table, cut file, shape, figure.

rule design:
    input:
        unpack(design_inputs),
    output:
        design=f"{OUT}/designs/{{name}}/design.csv",
        summary=f"{OUT}/designs/{{name}}/design_summary.json",
        pattern=f"{OUT}/designs/{{name}}/cut_pattern.svg",
        shape=f"{OUT}/designs/{{name}}/shape.vtp",
        png=report(f"{OUT}/figures/{{name}}.png", caption="../report/design.rst", category="Inverse design", labels={"design": "{name}"}),
        pdf=f"{OUT}/figures/{{name}}.pdf",
    wildcard_constraints:
        name="|".join(DESIGNS),
    log:
        f"{OUT}/logs/design/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/design/{{name}}.tsv"
    params:
        spec=lambda wc: kconfig.as_plain(config["designs"][wc.name]),
        cfg=section("geometry", "load", "ring", "designs"),
    resources:
        mem_mb=1000,
        runtime=60,
    priority: 10
    run:
        kw.design(input, output, params, wildcards, log)


rule jar_resolution:
    input:
        target=config["designs"][config["designs"]["resolution"]["design"]]["target"],
        cell_table=f"{OUT}/tables/cell_strains.csv",
    output:
        csv=f"{OUT}/tables/jar_resolution.csv",
        png=report(f"{OUT}/figures/jar_resolution.png", caption="../report/jar_resolution.rst", category="Inverse design"),
        pdf=f"{OUT}/figures/jar_resolution.pdf",
    log:
        f"{OUT}/logs/jar_resolution.log",
    benchmark:
        f"{OUT}/benchmarks/jar_resolution.tsv"
    params:
        cfg=section("geometry", "load", "ring", "designs"),
    resources:
        mem_mb=1000,
        runtime=120,
    run:
        kw.jar_resolution(input, output, params, wildcards, log)


ALL_TARGETS += expand(
    f"{OUT}/designs/{{name}}/{{f}}", name=DESIGNS, f=["design.csv", "summary.json", "cut_pattern.svg", "shape.vtp"]
)
ALL_TARGETS += expand(f"{OUT}/figures/{{name}}.{{ext}}", name=DESIGNS, ext=["png", "pdf"])
ALL_TARGETS += [f"{OUT}/tables/jar_resolution.csv", f"{OUT}/figures/jar_resolution.png"]
