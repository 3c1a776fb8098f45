# Elastomer strip model (Eqs. 7-8): calibrate the Gent Jm from the paper's worked example.


rule strip_calibration:
    output:
        json=f"{OUT}/tables/strip_calibration.json",
        png=report(f"{OUT}/figures/strip_gent.png", caption="../report/strip_gent.rst", category="Elastomer strip (Eqs. 7-8)"),
        pdf=f"{OUT}/figures/strip_gent.pdf",
    log:
        f"{OUT}/logs/strip_calibration.log",
    benchmark:
        f"{OUT}/benchmarks/strip_calibration.tsv"
    params:
        cfg=section("strip", "elastomer", "geometry"),
    resources:
        mem_mb=500,
        runtime=5,
    run:
        from kirigami.models import strip

        with log_to(log[0]):
            strip.run_calibration(params.cfg, output.json, output.png, output.pdf)


ALL_TARGETS += [
    f"{OUT}/tables/strip_calibration.json",
    f"{OUT}/figures/strip_gent.png",
    f"{OUT}/figures/strip_gent.pdf",
]
