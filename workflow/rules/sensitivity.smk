# Interface stiffness: strains of reference cells against the factor on k (both laws),
# and the optional calibration of k to the paper's headline point with its fitted database.

KS = config["k_sensitivity"]
K_POINTS = [(law, f"{k:g}", kconfig.point_tag(H, d)) for law in KS["laws"] for k in KS["factors"] for H, d in KS["cells"]]
CAL = config["calibration"]
CAL_TAG = kconfig.point_tag(CAL["H_over_L"], CAL["delta1_over_L"])

wildcard_constraints:
    law="linear|gent",
    k=r"[0-9.e+-]+",


rule k_sensitivity_point:
    conda:
        "../envs/kirigami.yaml"
    output:
        f"{OUT}/k_sensitivity/{{law}}_k{{k}}_H{{H}}_d{{d}}.json",
    log:
        f"{OUT}/logs/k_sensitivity/{{law}}_k{{k}}_H{{H}}_d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/k_sensitivity/{{law}}_k{{k}}_H{{H}}_d{{d}}.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver"),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    script:
        "../scripts/sensitivity.py"


rule k_sensitivity:
    conda:
        "../envs/kirigami.yaml"
    input:
        [f"{OUT}/k_sensitivity/{law}_k{k}_{tag}.json" for law, k, tag in K_POINTS],
    output:
        csv=f"{OUT}/tables/k_sensitivity.csv",
    log:
        f"{OUT}/logs/k_sensitivity.log",
    benchmark:
        f"{OUT}/benchmarks/k_sensitivity.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/tables.py"


rule k_sensitivity_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        table=f"{OUT}/tables/k_sensitivity.csv",
        code=plot_code("sensitivity"),
    output:
        png=report(f"{OUT}/figures/k_sensitivity.png", caption="../report/k_sensitivity.rst", category="Interface sensitivity"),
        pdf=f"{OUT}/figures/k_sensitivity.pdf",
    log:
        f"{OUT}/logs/figures/k_sensitivity.log",
    benchmark:
        f"{OUT}/benchmarks/figures/k_sensitivity.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/figures.py"


rule k_calibration:
    conda:
        "../envs/kirigami.yaml"
    output:
        f"{OUT}/tables/k_calibration.json",
    log:
        f"{OUT}/logs/k_calibration.log",
    benchmark:
        f"{OUT}/benchmarks/k_calibration.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "calibration"),
    resources:
        mem_mb=1500,
        runtime=60,
    script:
        "../scripts/sensitivity.py"


rule cell_point_fitted:
    conda:
        "../envs/kirigami.yaml"
    input:
        fit=f"{OUT}/tables/k_calibration.json",
    output:
        f"{OUT}/cells_fitted/cell_H{{H}}_d{{d}}.json",
    log:
        f"{OUT}/logs/cell_point_fitted/H{{H}}_d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/cell_point_fitted/H{{H}}_d{{d}}.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver"),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    script:
        "../scripts/sensitivity.py"


rule cell_table_fitted:
    conda:
        "../envs/kirigami.yaml"
    input:
        expand(f"{OUT}/cells_fitted/cell_{{tag}}.json", tag=CELL_TAGS),
    output:
        csv=f"{OUT}/tables/cell_strains_fitted.csv",
    log:
        f"{OUT}/logs/cell_table_fitted.log",
    benchmark:
        f"{OUT}/benchmarks/cell_table_fitted.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/tables.py"


rule fig2a_fitted:
    conda:
        "../envs/kirigami.yaml"
    input:
        table=f"{OUT}/tables/cell_strains_fitted.csv",
        code=plot_code("cell"),
    output:
        png=report(f"{OUT}/figures/fig2a_cell_strains_fitted.png", caption="../report/fig2a_fitted.rst", category="Interface sensitivity"),
        pdf=f"{OUT}/figures/fig2a_cell_strains_fitted.pdf",
    log:
        f"{OUT}/logs/figures/fig2a_fitted.log",
    benchmark:
        f"{OUT}/benchmarks/figures/fig2a_fitted.tsv"
    params:
        title_suffix=" (k fitted)",
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/figures.py"


ALL_TARGETS += [f"{OUT}/tables/k_sensitivity.csv", f"{OUT}/figures/k_sensitivity.png"]
if CAL["enabled"]:
    ALL_TARGETS += [f"{OUT}/tables/cell_strains_fitted.csv", f"{OUT}/figures/fig2a_cell_strains_fitted.png"]
