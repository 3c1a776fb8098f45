# Ring FE (Fig. 3b): one ring solve per delta1/L of the soft cells -> ring table -> figure.

RING = config["ring"]
RING_TAGS = [f"{d:.3f}" for d in RING["delta1_over_L"]]


rule ring_point:
    conda:
        "../envs/kirigami.yaml"
    output:
        f"{OUT}/rings/ring_d{{d}}.json",
    log:
        f"{OUT}/logs/ring_point/d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/ring_point/d{{d}}.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "ring", load_path=True),
    threads: 1
    resources:
        mem_mb=5000,
        runtime=20,
    priority: 20
    script:
        "../scripts/ring.py"


rule ring_field:
    conda:
        "../envs/kirigami.yaml"
    output:
        vtu=f"{OUT}/fields/ring_d{{d}}.vtu",
        json=f"{OUT}/fields/ring_d{{d}}.json",
    log:
        f"{OUT}/logs/ring_field/d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/ring_field/d{{d}}.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "ring", load_path=True),
    resources:
        mem_mb=5000,
        runtime=20,
    script:
        "../scripts/ring.py"


rule ring_table:
    conda:
        "../envs/kirigami.yaml"
    input:
        rings=expand(f"{OUT}/rings/ring_d{{d}}.json", d=RING_TAGS),
        cells=f"{OUT}/tables/cell_strains.csv",
    output:
        csv=f"{OUT}/tables/ring.csv",
        path=f"{OUT}/tables/ring_path.csv",
    log:
        f"{OUT}/logs/ring_table.log",
    benchmark:
        f"{OUT}/benchmarks/ring_table.tsv"
    params:
        H_over_L=RING["H_over_L"],
        cfg=section("load", load_path=True),
    resources:
        mem_mb=500,
        runtime=5,
    priority: 20
    script:
        "../scripts/tables.py"


rule fig3b_ring:
    conda:
        "../envs/kirigami.yaml"
    input:
        table=f"{OUT}/tables/ring.csv",
        code=plot_code("ring"),
    output:
        png=report(f"{OUT}/figures/fig3b_ring.png", caption="../report/fig3b_ring.rst", category="Ring (Fig. 3b)"),
        pdf=f"{OUT}/figures/fig3b_ring.pdf",
    log:
        f"{OUT}/logs/figures/fig3b_ring.log",
    benchmark:
        f"{OUT}/benchmarks/figures/fig3b_ring.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/figures.py"


ALL_TARGETS += [f"{OUT}/tables/ring.csv", f"{OUT}/figures/fig3b_ring.png", f"{OUT}/fields/ring_d{RING['field_for']:.3f}.vtu"]
