# Fig. 1e-g balloons (tables -> non-planar centre line), 3D renders of every design, provenance of the results.
from kirigami.pipeline import plan as kplan

BALLOONS = list(config["balloons"]["cases"])
# every design folder some rule writes a shape.vtp into (designs, balloons, squash, calabash, ...), and extra names
RENDER_NAMES = list(dict.fromkeys(DESIGNS + BALLOONS + kplan.shape_names(workflow.rules, f"{OUT}/designs")
                                  + config["render"]["extra_designs"]))
if set(BALLOONS) & set(DESIGNS):
    raise ValueError(f"balloons.cases and designs share the name(s) {sorted(set(BALLOONS) & set(DESIGNS))}: "
                     "both write designs/<name>/; rename one")


rule balloon:
    conda:
        "../envs/kirigami.yaml"
    input:
        cell_table=f"{OUT}/tables/cell_strains.csv",
        ring_table=f"{OUT}/tables/ring.csv",
    output:
        design=f"{OUT}/designs/{{name}}/design.csv",
        summary=f"{OUT}/designs/{{name}}/summary.json",
        pattern=f"{OUT}/designs/{{name}}/cut_pattern.svg",
        shape=f"{OUT}/designs/{{name}}/shape.vtp",
    wildcard_constraints:
        name="|".join(BALLOONS),
    log:
        f"{OUT}/logs/balloon/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/balloon/{{name}}.tsv"
    params:
        cfg=section("geometry", "load", "ring", "balloons"),
    resources:
        mem_mb=600,
        runtime=5,
    script:
        "../scripts/render.py"


rule fig1_balloons:
    conda:
        "../envs/kirigami.yaml"
    input:
        designs=[f"{OUT}/designs/{name}/design.csv" for name in BALLOONS],
        summaries=[f"{OUT}/designs/{name}/summary.json" for name in BALLOONS],
        code=plot_code("balloons"),
    output:
        png=report(f"{OUT}/figures/fig1_balloons.png", caption="../report/fig1_balloons.rst", category="Balloons (Fig. 1)"),
        pdf=f"{OUT}/figures/fig1_balloons.pdf",
    log:
        f"{OUT}/logs/fig1_balloons.log",
    benchmark:
        f"{OUT}/benchmarks/fig1_balloons.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/render.py"


rule render:
    conda:
        "../envs/kirigami.yaml"
    input:
        shape=f"{OUT}/designs/{{name}}/shape.vtp",
        pattern=f"{OUT}/designs/{{name}}/cut_pattern.svg",
        summary=f"{OUT}/designs/{{name}}/summary.json",
        code=plot_code("render"),
    output:
        png=report(f"{OUT}/figures/render_{{name}}.png", caption="../report/render.rst", category="3D renders",
                   labels={"design": "{name}"}),
    log:
        f"{OUT}/logs/render/{{name}}.log",
    benchmark:
        f"{OUT}/benchmarks/render/{{name}}.tsv"
    params:
        L_mm=config["geometry"]["L_mm"],
    resources:
        mem_mb=1200,
        runtime=10,
    script:
        "../scripts/render.py"


ALL_TARGETS += expand(f"{OUT}/designs/{{name}}/{{f}}", name=BALLOONS, f=["design.csv", "summary.json", "cut_pattern.svg", "shape.vtp"])
ALL_TARGETS += [f"{OUT}/figures/fig1_balloons.png"]
ALL_TARGETS += expand(f"{OUT}/figures/render_{{name}}.png", name=with_products(RENDER_NAMES))
_KNOWN = set(RENDER_NAMES + EXPORT_NAMES + INFLATION_NAMES)
if PRODUCT_DESIGNS != "all" and set(PRODUCT_DESIGNS) - _KNOWN:
    raise ValueError(f"products.designs: unknown design(s) {sorted(set(PRODUCT_DESIGNS) - _KNOWN)}; "
                     f"allowed: all, or names among {sorted(_KNOWN)}")


rule provenance:
    conda:
        "../envs/kirigami.yaml"
    input:
        list(ALL_TARGETS),
    output:
        json=f"{OUT}/provenance.json",
    log:
        f"{OUT}/logs/provenance.log",
    benchmark:
        f"{OUT}/benchmarks/provenance.tsv"
    params:
        out_dir=lambda wildcards, output: os.path.dirname(output.json) or ".",
        config=kconfig.as_plain(config),
        rules=kplan.rule_sections(workflow.rules, config),  # a file -> its rule -> the config sections it reads
    resources:
        mem_mb=300,
        runtime=5,
    script:
        "../scripts/render.py"


ALL_TARGETS += [f"{OUT}/provenance.json"]
