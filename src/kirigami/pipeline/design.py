"""The inverse-design stage's data (rules ``design``, ``jar_resolution``).

Read the target and the tables, design (:mod:`kirigami.design`), write ``design.csv``, the summary,
``cut_pattern.svg`` and ``shape.vtp`` atomically.  The figures are drawn from those files by their own
rules (:mod:`kirigami.pipeline.design_figures`, which this module does not import: a design job loads
no plotting library).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyvista as pv

from kirigami.design.designs import Design, build_design
from kirigami.design.resolution import ResolutionStudy, resolution_table
from kirigami.design.settings import DesignSpec
from kirigami.design.shapes import axisymmetric_shape, path_shape
from kirigami.design.summary import reach_warnings, summary
from kirigami.files import atomic_path, write_csv, write_json
from kirigami.geometry.cut_file import write_svg
from kirigami.inputs.pressure_tables import cell_table_at, path_table_of, ring_table_at
from kirigami.inputs.tables import CellTable, RingTable, load_cell_table, load_ring_table
from kirigami.inputs.targets import Target, load_target

log = logging.getLogger("kirigami")


def save_polydata(mesh: pv.PolyData, path: str | Path) -> None:
    """Write ``mesh`` (``.vtp``) atomically."""
    with atomic_path(path) as tmp:
        mesh.save(tmp)


@dataclass
class DesignInputs:
    """What a design reads: the target, the tables (None when not given) and ``{name: (path, table)}``."""

    target: Target
    cells: CellTable | None = None
    ring: RingTable | None = None
    tables: dict[str, tuple] = field(default_factory=dict)


def load_design_inputs(spec: DesignSpec, target_path, cell_table=None, ring_table=None,
                       at_pressure: bool = False) -> DesignInputs:
    """The target of ``spec.kind``, the cell table when given and the ring table of a path design.

    ``at_pressure``: the tables at the spec's ``Pbar`` from the load-path tables beside them
    (:mod:`kirigami.inputs.pressure_tables`), instead of the one-pressure tables themselves.
    """
    inputs = DesignInputs(load_target(target_path, spec.kind, spec.target))
    Pbar = spec.Pbar_N_per_mm
    if cell_table is not None:
        source = path_table_of(cell_table) if at_pressure else cell_table
        inputs.cells = cell_table_at(source, Pbar) if at_pressure else load_cell_table(cell_table)
        inputs.tables["cell"] = (source, inputs.cells)
    if ring_table is not None and spec.kind == "path":
        source = path_table_of(ring_table) if at_pressure else ring_table
        ring = spec.ring
        inputs.ring = (ring_table_at(source, Pbar, ring.H_over_L, ring.stiff_delta1_over_L) if at_pressure
                       else load_ring_table(ring_table, ring.H_over_L, ring.stiff_delta1_over_L))
        inputs.tables["ring"] = (source, inputs.ring)
    return inputs


def design_warnings(spec: DesignSpec, inputs: DesignInputs) -> list[str]:
    """:func:`kirigami.design.summary.reach_warnings` when the table of ``spec.kind`` was given, else none."""
    if (spec.kind == "axisymmetric" and inputs.cells is not None) or (spec.kind == "path" and inputs.ring is not None):
        return reach_warnings(spec, inputs.target, inputs.cells, inputs.ring)
    return []


def design_shape(design: Design) -> pv.PolyData:
    """The predicted inflated shape: the surface of revolution of a profile, the tube of a path."""
    p = design.prediction
    if design.kind == "axisymmetric":
        return axisymmetric_shape(p["r_mm"], p["z_mm"], float(p["z_top_mm"]))
    return path_shape(p["x_mm"], p["z_mm"], p.get("radius_mm", np.full(design.problem.n_rows, design.problem.R)))


def write_design(design: Design, spec: DesignSpec, inputs: DesignInputs, design_dir: Path, summary_name: str) -> dict:
    """Write ``design.csv``, ``cut_pattern.svg``, ``shape.vtp`` and the summary into ``design_dir``; the summary."""
    write_csv(design_dir / "design.csv", design.rows())
    sheet = design.sheet(spec.geometry, spec.ring.stiff_delta1_over_L)
    n_slits = write_svg(sheet, design_dir / "cut_pattern.svg", title=f"kirigami sheet of design {spec.name}")
    save_polydata(design_shape(design), design_dir / "shape.vtp")
    record = summary(design, spec, inputs.target, inputs.tables)
    record["cut_pattern"] = {"slits": n_slits, "width_mm": sheet.width, "height_mm": sheet.height}
    write_json(design_dir / summary_name, record)
    return record


def design_files(spec: DesignSpec, target_path, cell_table, ring_table, design_dir, summary_name: str) -> Design:
    """Design ``spec`` on the target and tables and write its files (:func:`write_design`); the design."""
    spec.check()
    inputs = load_design_inputs(spec, target_path, cell_table, ring_table)
    for warning in design_warnings(spec, inputs):
        log.warning("design %s: %s", spec.name, warning)
    design = build_design(spec, inputs.target, inputs.cells, inputs.ring)
    write_design(design, spec, inputs, Path(design_dir), summary_name)
    log.info("design %s: kept %s, objective %.6g mm; written to %s", spec.name, design.best,
             design.runs[design.best].objective, design_dir)
    return design


# --------------------------------------------------------------------------- the rules


def design(smk) -> None:
    """Rule ``design``: the design of ``smk.wildcards.name`` and its files (no figure)."""
    s = smk.params.spec
    spec = DesignSpec.from_config(smk.wildcards.name, s["kind"], s["rows"], s["n_phi"], smk.params.cfg)
    design_files(spec, smk.input.target, smk.input.cell_table, smk.input.get("ring_table"),
                 Path(smk.output.design).parent, Path(smk.output.summary).name)


def jar_resolution(smk) -> None:
    """Rule ``jar_resolution``: ``jar_resolution.csv``, the jar over ``n_z x n_phi`` (Fig. S12)."""
    study = ResolutionStudy.from_config(smk.params.cfg["designs"], smk.params.cfg["geometry"])
    frame = resolution_table(study, load_target(smk.input.target, "axisymmetric"), load_cell_table(smk.input.cell_table))
    write_csv(smk.output.csv, frame)
