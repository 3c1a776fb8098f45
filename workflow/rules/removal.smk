# Removal strategies (Fig. 4c-d, S15-S16, S19): the squash (bulb strips, cells removed at the neck's tip, joint
# optimisation), the calabash (strips), and the supercell FE check of Eq. 8.  Data rules write designs and
# tables; each figure has its own rule reading them (kirigami.pipeline.removal).

SUPERCELL_CASES = ["intact", "cell", "pair"]
SUPERCELL_POINTS = [(float(h), float(d)) for h, d in config["removal"]["supercell"]["cells"]]
# the strip table (S15b supercells over the strip rows' grid); the designs read it with removal.strip_model: supercell
STRIP_TAGS = [kconfig.point_tag(H, d) for H in config["removal"]["strip_table"]["H_over_L"]
              for d in config["removal"]["strip_table"]["delta1_over_L"]]
STRIP_INPUT = ({"strip_table": f"{OUT}/tables/strip_strains.csv"}
               if config["removal"]["strip_model"] == "supercell" else {})
# the strip points are on the designs' critical path only when a design reads their table
STRIP_PRIORITY = 20 if STRIP_INPUT else 0


rule squash:
    conda:
        "../envs/kirigami.yaml"
    input:
        target=config["removal"]["squash"]["target"],
        cell_table=f"{OUT}/tables/cell_strains.csv",
        ring_table=f"{OUT}/tables/ring.csv",
        **STRIP_INPUT,
    output:
        design=f"{OUT}/designs/squash/design.csv",
        first=f"{OUT}/designs/squash/design_first.csv",
        joint=f"{OUT}/designs/squash/design_joint.csv",
        summary=f"{OUT}/designs/squash/design_summary.json",
        pattern=f"{OUT}/designs/squash/cut_pattern.svg",
        pattern_first=f"{OUT}/designs/squash/cut_pattern_first.svg",
        shape=f"{OUT}/designs/squash/shape.vtp",
        shape_first=f"{OUT}/designs/squash/shape_first.vtp",
        figure=f"{OUT}/designs/squash/figure.json",
    log:
        f"{OUT}/logs/removal/squash.log",
    benchmark:
        f"{OUT}/benchmarks/removal/squash.tsv"
    params:
        cfg={**section("geometry", "load", "ring", "elastomer"), **designs_section(), **removal_section("squash")},
    resources:
        mem_mb=1000,
        runtime=30,
    priority: 15
    script:
        "../scripts/removal.py"


rule squash_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        target=config["removal"]["squash"]["target"],
        figure=f"{OUT}/designs/squash/figure.json",
        fe=[f"{OUT}/designs/squash/{f}" for f in FE_FIGURE_FILES] if "squash" in COLUMN_DESIGNS else [],
        code=plot_code("removal", "design"),
    output:
        png=f"{OUT}/figures/squash.png",
        pdf=f"{OUT}/figures/squash.pdf",
    log:
        f"{OUT}/logs/figures/squash.log",
    benchmark:
        f"{OUT}/benchmarks/figures/squash.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/removal.py"


rule calabash:
    conda:
        "../envs/kirigami.yaml"
    input:
        target=config["removal"]["calabash"]["target"],
        cell_table=f"{OUT}/tables/cell_strains.csv",
        **STRIP_INPUT,
    output:
        design=f"{OUT}/designs/calabash/design.csv",
        first=f"{OUT}/designs/calabash/design_first.csv",
        summary=f"{OUT}/designs/calabash/design_summary.json",
        pattern=f"{OUT}/designs/calabash/cut_pattern.svg",
        shape=f"{OUT}/designs/calabash/shape.vtp",
        figure=f"{OUT}/designs/calabash/figure.json",
    log:
        f"{OUT}/logs/removal/calabash.log",
    benchmark:
        f"{OUT}/benchmarks/removal/calabash.tsv"
    params:
        cfg={**section("geometry", "load", "elastomer"), **designs_section(), **removal_section("calabash")},
    resources:
        mem_mb=1000,
        runtime=30,
    priority: 15
    script:
        "../scripts/removal.py"


rule calabash_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        target=config["removal"]["calabash"]["target"],
        figure=f"{OUT}/designs/calabash/figure.json",
        fe=[f"{OUT}/designs/calabash/{f}" for f in FE_FIGURE_FILES] if "calabash" in COLUMN_DESIGNS else [],
        code=plot_code("removal", "design"),
    output:
        png=f"{OUT}/figures/calabash.png",
        pdf=f"{OUT}/figures/calabash.pdf",
    log:
        f"{OUT}/logs/figures/calabash.log",
    benchmark:
        f"{OUT}/benchmarks/figures/calabash.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/removal.py"


rule supercell_point:
    conda:
        "../envs/kirigami.yaml"
    output:
        f"{OUT}/supercell/H{{H}}_d{{d}}_{{case}}.json",
    wildcard_constraints:
        case="|".join(SUPERCELL_CASES),
    log:
        f"{OUT}/logs/supercell/H{{H}}_d{{d}}_{{case}}.log",
    benchmark:
        f"{OUT}/benchmarks/supercell/H{{H}}_d{{d}}_{{case}}.tsv"
    params:
        cfg={**section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver"), **removal_section()},
    resources:
        mem_mb=1500,
        runtime=10,
    script:
        "../scripts/supercells.py"


rule supercell_table:
    conda:
        "../envs/kirigami.yaml"
    input:
        [f"{OUT}/supercell/H{h:.3f}_d{d:.3f}_{c}.json" for h, d in SUPERCELL_POINTS for c in SUPERCELL_CASES],
    output:
        csv=f"{OUT}/tables/supercell_removal.csv",
    log:
        f"{OUT}/logs/supercell_table.log",
    benchmark:
        f"{OUT}/benchmarks/supercell_table.tsv"
    params:
        cfg={**section("geometry", "load", "elastomer"), **removal_section()},
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/tables.py"


rule strip_point:
    conda:
        "../envs/kirigami.yaml"
    output:
        f"{OUT}/strips/strip_H{{H}}_d{{d}}.json",
    log:
        f"{OUT}/logs/strip_point/H{{H}}_d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/strip_point/H{{H}}_d{{d}}.tsv"
    params:
        cfg={**section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver"),
             "removal": {"strip_rule": config["removal"]["strip_rule"]}},
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    priority: STRIP_PRIORITY
    script:
        "../scripts/supercells.py"


rule strip_table:
    conda:
        "../envs/kirigami.yaml"
    input:
        expand(f"{OUT}/strips/strip_{{tag}}.json", tag=STRIP_TAGS),
    output:
        csv=f"{OUT}/tables/strip_strains.csv",
    log:
        f"{OUT}/logs/strip_table.log",
    benchmark:
        f"{OUT}/benchmarks/strip_table.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    priority: STRIP_PRIORITY
    script:
        "../scripts/tables.py"


rule supercell_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        csv=f"{OUT}/tables/supercell_removal.csv",
        code=plot_code("removal"),
    output:
        png=f"{OUT}/figures/supercell_removal.png",
        pdf=f"{OUT}/figures/supercell_removal.pdf",
    log:
        f"{OUT}/logs/figures/supercell_removal.log",
    benchmark:
        f"{OUT}/benchmarks/figures/supercell_removal.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/figures.py"


ALL_TARGETS += [
    f"{OUT}/designs/{name}/{f}"
    for name in ("squash", "calabash")
    for f in ("design.csv", "summary.json", "cut_pattern.svg", "shape.vtp")
]
ALL_TARGETS += [f"{OUT}/figures/{name}.{ext}" for name in ("squash", "calabash") for ext in ("png", "pdf")]
ALL_TARGETS += [f"{OUT}/tables/supercell_removal.csv", f"{OUT}/figures/supercell_removal.png"]
ALL_TARGETS += [f"{OUT}/tables/strip_strains.csv"]
