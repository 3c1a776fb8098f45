# On-demand 3D check of the sheet model (issue 18): `snakemake -c1 check_3d`. Not part of `all`.
# Runs (results/cell_3d/<kind>_H<H/L>_d<delta1/L>.json): base at every point, the convergence runs
# (film: cell_3d.convergence.layers_film, mesh: .size_factor) at cell_3d.convergence_points (default: every
# point; the mesh runs at cell_3d.mesh_points when given), fine (.fine_size_factor) at cell_3d.fine_points,
# bulk (2 K) at bulk_check.
# The first point's base run also writes its deformed cell as VTU.

C3 = config.get("cell_3d", {"points": [], "convergence": {}, "bulk_check": None})
C3_TAGS = [kconfig.point_tag(H, d) for H, d in C3["points"]]
C3_FIELD = C3_TAGS[0] if C3_TAGS else "none"
C3_RUNS = [f"base_{t}" for t in C3_TAGS]
C3_CONV = C3.get("convergence_points", C3["points"])
C3_CONV = {"film": C3_CONV, "mesh": C3.get("mesh_points", C3_CONV), "fine": C3.get("fine_points", [])}
C3_RUNS += [f"{kind}_{kconfig.point_tag(H, d)}" for kind, key in (("film", "layers_film"), ("mesh", "size_factor"),
                                                                  ("fine", "fine_size_factor"))
            if key in C3["convergence"] for H, d in C3_CONV[kind]]
C3_RUNS += [f"bulk_{kconfig.point_tag(*C3['bulk_check'])}"] if C3["bulk_check"] else []

wildcard_constraints:
    kind="base|film|mesh|fine|bulk",


ruleorder: cell_3d_field > cell_3d_point


rule cell_3d_point:
    conda:
        "../envs/kirigami.yaml"
    output:
        json=f"{OUT}/cell_3d/{{kind}}_H{{H}}_d{{d}}.json",
    log:
        f"{OUT}/logs/cell_3d/{{kind}}_H{{H}}_d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/cell_3d/{{kind}}_H{{H}}_d{{d}}.tsv"
    params:
        cfg=cell_3d_run_params(),
    threads: 1
    resources:
        mem_mb=6000,
        runtime=30,
    script:
        "../scripts/cell_3d.py"


rule cell_3d_field:
    conda:
        "../envs/kirigami.yaml"
    output:
        json=f"{OUT}/cell_3d/base_{C3_FIELD}.json",
        vtu=f"{OUT}/fields/cell_3d_{C3_FIELD}.vtu",
    log:
        f"{OUT}/logs/cell_3d/base_{C3_FIELD}.log",
    benchmark:
        f"{OUT}/benchmarks/cell_3d/base_{C3_FIELD}.tsv"
    params:
        cfg=cell_3d_run_params(),
        point=C3["points"][0] if C3["points"] else None,
    priority: 10
    threads: 1
    resources:
        mem_mb=6000,
        runtime=30,
    script:
        "../scripts/cell_3d.py"


rule cell_3d_check:
    conda:
        "../envs/kirigami.yaml"
    input:
        runs=[f"{OUT}/cell_3d/{r}.json" for r in C3_RUNS],
    output:
        csv=f"{OUT}/tables/cell_3d_check.csv",
        json=f"{OUT}/tables/cell_3d_k_match.json",
    log:
        f"{OUT}/logs/cell_3d_check.log",
    benchmark:
        f"{OUT}/benchmarks/cell_3d_check.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "cell_3d"),
    resources:
        mem_mb=2000,
        runtime=20,
    script:
        "../scripts/cell_3d.py"


rule cell_3d_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        table=f"{OUT}/tables/cell_3d_check.csv",
        code=plot_code("cell_3d"),
    output:
        png=f"{OUT}/figures/cell_3d_check.png",
        pdf=f"{OUT}/figures/cell_3d_check.pdf",
    log:
        f"{OUT}/logs/figures/cell_3d_check.log",
    benchmark:
        f"{OUT}/benchmarks/figures/cell_3d_check.tsv"
    resources:
        mem_mb=1500,
        runtime=10,
    script:
        "../scripts/cell_3d.py"


rule cell_3d_render:
    conda:
        "../envs/kirigami.yaml"
    input:
        vtu=f"{OUT}/fields/cell_3d_{C3_FIELD}.vtu",
        code=plot_code("cell_3d"),
    output:
        png=f"{OUT}/figures/cell_3d_render.png",
    log:
        f"{OUT}/logs/figures/cell_3d_render.log",
    benchmark:
        f"{OUT}/benchmarks/figures/cell_3d_render.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/cell_3d.py"


rule check_3d:
    input:
        rules.cell_3d_check.output.csv,
        rules.cell_3d_figure.output.png,
        rules.cell_3d_render.output.png,
        rules.cell_3d_field.output.vtu,
