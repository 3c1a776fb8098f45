# Ring FE (Fig. 3b): one ring solve per delta1/L of the soft cells -> ring table -> figure.

RING = config["ring"]
RING_TAGS = [f"{d:.3f}" for d in RING["delta1_over_L"]]


rule ring_point:
    output:
        f"{OUT}/rings/ring_d{{d}}.json",
    log:
        f"{OUT}/logs/ring_point/d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/ring_point/d{{d}}.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "ring"),
    threads: 1
    resources:
        mem_mb=5000,
        runtime=20,
    priority: 20
    run:
        kw.ring_point(input, output, params, wildcards, log)


rule ring_field:
    output:
        vtu=f"{OUT}/fields/ring_d{{d}}.vtu",
        json=f"{OUT}/fields/ring_d{{d}}.json",
    log:
        f"{OUT}/logs/ring_field/d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/ring_field/d{{d}}.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "ring"),
    resources:
        mem_mb=5000,
        runtime=20,
    run:
        kw.ring_field(input, output, params, wildcards, log)


rule ring_table:
    input:
        rings=expand(f"{OUT}/rings/ring_d{{d}}.json", d=RING_TAGS),
        cells=f"{OUT}/tables/cell_strains.csv",
    output:
        csv=f"{OUT}/tables/ring.csv",
        png=report(f"{OUT}/figures/fig3b_ring.png", caption="../report/fig3b_ring.rst", category="Ring (Fig. 3b)"),
        pdf=f"{OUT}/figures/fig3b_ring.pdf",
    log:
        f"{OUT}/logs/ring_table.log",
    benchmark:
        f"{OUT}/benchmarks/ring_table.tsv"
    params:
        H_over_L=RING["H_over_L"],
    resources:
        mem_mb=500,
        runtime=5,
    priority: 20
    run:
        kw.ring_table(input, output, params, wildcards, log)


ALL_TARGETS += [f"{OUT}/tables/ring.csv", f"{OUT}/fields/ring_d{RING['field_for']:.3f}.vtu"]
