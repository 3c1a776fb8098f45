"""Kirigami-inspired inflatables (Jin et al., Adv. Mater. 2020): the study's models and its design tool.

The public API is what a notebook needs to design a balloon from a target and cut it.  In one call::

    import kirigami as kg
    balloon = kg.design_balloon("my_profile.csv")       # kind, rows, cells around and tables chosen for you
    balloon.table, balloon.shape                        # the rows; the predicted shape (pyvista)
    balloon.write_cut_file("sheet.svg"); balloon.save("my_design")
    balloon                                             # a notebook shows the design figure

or step by step::


    cfg = kg.load_config("config.yaml")
    target = kg.load_target("my_profile.csv", "axisymmetric")          # columns r, z (mm)
    cells = kg.load_cell_table("results/tables/cell_strains.csv")
    spec = kg.DesignSpec.from_config("mine", "axisymmetric", 12, 25, cfg)  # 12 rows x 25 cells around
    design = kg.build_design(spec, target, cells, None)                  # optimised rows (Eq. 1)
    design.rows()                                                        # H, delta1 and the strains per row
    kg.write_svg(design.sheet(spec.geometry), "cut_pattern.svg")        # the laser-cut sheet

A path (bending) design reads the ring table instead (``kg.load_ring_table(path, H_over_L,
stiff_delta1_over_L)``, kind ``"path"``).  The layers of the package are described in
``docs/architecture.md``; everything else is importable from its module.
"""

import importlib

#: public name -> the module that defines it
_API = {
    "BalloonDesign": "kirigami.pipeline.balloon",
    "CellTable": "kirigami.inputs.tables",
    "Design": "kirigami.design.designs",
    "DesignSpec": "kirigami.design.settings",
    "RingTable": "kirigami.inputs.tables",
    "Target": "kirigami.inputs.targets",
    "build_design": "kirigami.design.designs",
    "design_balloon": "kirigami.pipeline.balloon",
    "load_cell_table": "kirigami.inputs.tables",
    "load_config": "kirigami.inputs.config",
    "load_ring_table": "kirigami.inputs.tables",
    "load_target": "kirigami.inputs.targets",
    "write_svg": "kirigami.geometry.cut_file",
}
_ALIASES = {"load_config": "load"}

__all__ = sorted(_API)


def __getattr__(name: str):
    """The public names, imported on first use (PEP 562), so that ``import kirigami.files`` in each of the
    workflow's jobs does not pay for the optimisers, pandas and shapely (0.5 s a job, measured)."""
    if name not in _API:
        raise AttributeError(f"module 'kirigami' has no attribute {name!r}")
    value = getattr(importlib.import_module(_API[name]), _ALIASES.get(name, name))
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_API))
