# Elastomer strip model (Eqs. 7-8): calibrate the Gent Jm from the paper's worked example.


rule strip_calibration:
    conda:
        "../envs/kirigami.yaml"
    output:
        json=f"{OUT}/tables/strip_calibration.json",
    log:
        f"{OUT}/logs/strip_calibration.log",
    benchmark:
        f"{OUT}/benchmarks/strip_calibration.tsv"
    params:
        cfg=section("strip", "elastomer", "geometry"),
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/strip.py"


rule strip_gent:
    conda:
        "../envs/kirigami.yaml"
    input:
        json=f"{OUT}/tables/strip_calibration.json",
        code=plot_code("strip"),
    output:
        png=report(f"{OUT}/figures/strip_gent.png", caption="../report/strip_gent.rst", category="Elastomer strip (Eqs. 7-8)"),
        pdf=f"{OUT}/figures/strip_gent.pdf",
    log:
        f"{OUT}/logs/figures/strip_gent.log",
    benchmark:
        f"{OUT}/benchmarks/figures/strip_gent.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/figures.py"


ALL_TARGETS += [
    f"{OUT}/tables/strip_calibration.json",
    f"{OUT}/figures/strip_gent.png",
    f"{OUT}/figures/strip_gent.pdf",
]
