# Unit-cell FE database (Fig. 2a): one cell solve per grid point (on its own mesh) -> table -> figures.
CELL_TAGS = [kconfig.point_tag(H, d) for H in config["cell_grid"]["H_over_L"] for d in config["cell_grid"]["delta1_over_L"]]
FIELD_TAGS = [kconfig.point_tag(H, d) for H, d in config["cell_grid"]["fields_for"]]

wildcard_constraints:
    H=r"\d+\.\d{3}",
    d=r"\d+\.\d{3}",


rule cell_point:
    conda:
        "../envs/kirigami.yaml"
    output:
        f"{OUT}/cells/cell_H{{H}}_d{{d}}.json",
    log:
        f"{OUT}/logs/cell_point/H{{H}}_d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/cell_point/H{{H}}_d{{d}}.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", load_path=True),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=10,
    priority: 30
    script:
        "../scripts/cells.py"


rule cell_field:
    conda:
        "../envs/kirigami.yaml"
    output:
        vtu=f"{OUT}/fields/cell_H{{H}}_d{{d}}.vtu",
        json=f"{OUT}/fields/cell_H{{H}}_d{{d}}.json",
    log:
        f"{OUT}/logs/cell_field/H{{H}}_d{{d}}.log",
    benchmark:
        f"{OUT}/benchmarks/cell_field/H{{H}}_d{{d}}.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", load_path=True),
    resources:
        mem_mb=1500,
        runtime=10,
    script:
        "../scripts/cells.py"


rule cell_table:
    conda:
        "../envs/kirigami.yaml"
    input:
        expand(f"{OUT}/cells/cell_{{tag}}.json", tag=CELL_TAGS),
    output:
        csv=f"{OUT}/tables/cell_strains.csv",
        path=f"{OUT}/tables/cell_strains_path.csv",
    log:
        f"{OUT}/logs/cell_table.log",
    benchmark:
        f"{OUT}/benchmarks/cell_table.tsv"
    params:
        cfg=section("load", load_path=True),
    resources:
        mem_mb=500,
        runtime=5,
    priority: 30
    script:
        "../scripts/tables.py"


rule fig2a:
    conda:
        "../envs/kirigami.yaml"
    input:
        table=f"{OUT}/tables/cell_strains.csv",
        code=plot_code("cell"),
    output:
        png=report(f"{OUT}/figures/fig2a_cell_strains.png", caption="../report/fig2a.rst", category="Unit cell (Fig. 2a)"),
        pdf=f"{OUT}/figures/fig2a_cell_strains.pdf",
    log:
        f"{OUT}/logs/fig2a.log",
    benchmark:
        f"{OUT}/benchmarks/fig2a.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/figures.py"


rule geometry_figure:
    conda:
        "../envs/kirigami.yaml"
    input:
        code=plot_code("geometry"),
    output:
        png=report(f"{OUT}/figures/geometry.png", caption="../report/geometry.rst", category="Unit cell (Fig. 2a)"),
        pdf=f"{OUT}/figures/geometry.pdf",
    log:
        f"{OUT}/logs/geometry_figure.log",
    benchmark:
        f"{OUT}/benchmarks/geometry_figure.tsv"
    params:
        cfg=section("geometry", "mesh"),
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/figures.py"


rule mesh_convergence:
    conda:
        "../envs/kirigami.yaml"
    output:
        csv=f"{OUT}/tables/mesh_convergence.csv",
    log:
        f"{OUT}/logs/mesh_convergence.log",
    benchmark:
        f"{OUT}/benchmarks/mesh_convergence.tsv"
    params:
        cfg=section("geometry", "plastic", "elastomer", "interface", "load", "mesh", "solver", "mesh_convergence"),
    resources:
        mem_mb=3500,
        runtime=30,
    script:
        "../scripts/tables.py"


ALL_TARGETS += [
    f"{OUT}/tables/mesh_convergence.csv",
    f"{OUT}/tables/cell_strains.csv",
    f"{OUT}/figures/fig2a_cell_strains.png",
    f"{OUT}/figures/geometry.png",
] + expand(f"{OUT}/fields/cell_{{tag}}.vtu", tag=FIELD_TAGS)
