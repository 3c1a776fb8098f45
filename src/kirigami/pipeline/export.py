"""The export stage (rule ``export``): a design folder's cut file as DXF and 1:1 PDF, its shape as STL/PLY.

Reads only what the design rules wrote (``cut_pattern.svg``, ``summary.json``, ``design.csv``,
``shape.vtp``), so exporting never recomputes a design.  The fabrication options (kerf, seam overlap,
end margins, labels, bed, stroke, paper) come from the config's ``export`` section or the command line
(``kirigami export``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pyvista as pv

from kirigami.files import atomic_path, log
from kirigami.geometry.cut_dxf import write_dxf
from kirigami.geometry.cut_file import SvgStyle, read_cut_paths
from kirigami.geometry.cut_pdf import write_pdf, write_sheet_svg
from kirigami.geometry.cut_sheet import CutSheet, SheetLabels, SheetOptions, build_cut_sheet

FORMATS = ("svg", "dxf", "pdf")
SHAPE_FORMATS = ("stl", "ply")


def design_labels(design_dir: Path, height: float) -> SheetLabels:
    """Name, ``n_phi``, ``R`` from ``summary.json`` and the row edges from ``design.csv``'s ``H_mm`` (when they
    add up to the sheet's height; else no row numbers)."""
    summary = json.loads((design_dir / "summary.json").read_text()) if (design_dir / "summary.json").is_file() else {}
    edges: tuple[float, ...] = ()
    rows = design_dir / "design.csv"
    if rows.is_file():
        H = pd.read_csv(rows).get("H_mm")
        if H is not None and abs(float(H.sum()) - height) <= 1e-3 * max(height, 1.0):
            edges = tuple(np.concatenate([[0.0], np.cumsum(H.to_numpy(float))]))
    return SheetLabels(str(summary.get("name", design_dir.name)), summary.get("n_phi"), summary.get("R_mm"), edges)


def cut_sheet(design_dir: str | Path, options: SheetOptions, pattern: str | Path | None = None) -> CutSheet:
    """The fabrication sheet of the design in ``design_dir`` (its ``cut_pattern.svg`` unless ``pattern``)."""
    design_dir = Path(design_dir)
    cut = read_cut_paths(pattern or design_dir / "cut_pattern.svg")
    return build_cut_sheet(cut, options, design_labels(design_dir, cut["height"]))


def write_sheet(sheet: CutSheet, fmt: str, out: str | Path, style: SvgStyle = SvgStyle(), paper: str = "a4") -> str:
    """Write ``sheet`` as ``fmt`` (svg, dxf, pdf) to ``out``; returns a line saying what was written."""
    n = len(sheet.slits) + len(sheet.lines)
    if fmt == "dxf":
        write_dxf(sheet, out)
        return f"{out}: DXF (mm), {n} slits on layer CUT"
    if fmt == "pdf":
        pages = write_pdf(sheet, out, paper, style)
        return f"{out}: PDF at 1:1, {pages} {paper} page(s)"
    write_sheet_svg(sheet, out, style)
    return f"{out}: SVG (mm, Inkscape layers), {n} slits"


def write_shape(vtp: str | Path, out: str | Path) -> None:
    """The predicted shape ``shape.vtp`` as a triangulated surface, STL (binary) or PLY by ``out``'s suffix."""
    mesh = pv.read(str(vtp))
    mesh = (mesh if isinstance(mesh, pv.PolyData) else mesh.extract_surface(algorithm="dataset_surface")).triangulate()
    with atomic_path(out) as tmp:
        mesh.save(str(tmp), binary=True)


def export_style(cfg: dict) -> SvgStyle:
    return SvgStyle(stroke_mm=float(cfg.get("stroke_mm", SvgStyle.stroke_mm)))


def export(smk) -> None:
    """Rule ``export``: ``cut_pattern.dxf``, ``cut_pattern.pdf``, ``shape.stl``, ``shape.ply`` of one design."""
    cfg = smk.params.cfg["export"]
    sheet = cut_sheet(Path(smk.input.pattern).parent, SheetOptions.from_config(cfg), smk.input.pattern)
    log.info("%s: %s", smk.wildcards.name, sheet.counts)
    for fmt in ("dxf", "pdf"):
        log.info("%s", write_sheet(sheet, fmt, smk.output[fmt], export_style(cfg), cfg.get("paper", "a4")))
    for fmt in SHAPE_FORMATS:
        write_shape(smk.input.shape, smk.output[fmt])
