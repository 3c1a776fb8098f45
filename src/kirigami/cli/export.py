"""``kirigami export``: a design folder's cut file for a cutter (SVG, DXF, 1:1 PDF) or its shape (STL, PLY).

Runs :mod:`kirigami.pipeline.export`, the code of the workflow's ``export`` rule, with the options of the
command line over the config's ``export`` section.  Bad input exits with status 2 and one line.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from kirigami.cli.arguments import UsageError
from kirigami.geometry.cut_file import CutFileError, SvgStyle
from kirigami.geometry.cut_sheet import CutSheetError, SheetOptions, parse_bed
from kirigami.inputs import config as kconfig
from kirigami.pipeline.export import FORMATS, SHAPE_FORMATS, cut_sheet, write_shape, write_sheet
from kirigami.pipeline.request import default_config

EPILOG = """examples:
  kirigami export results/designs/jar --format dxf --kerf 0.1 --bed 600x300 --out jar.dxf
  kirigami export results/designs/hook --format pdf --paper letter --margin 10 --seam 5
  kirigami export results/designs/squash --format svg --centre-line --stroke 0.1
  kirigami export results/designs/jar --format stl --out jar.stl

The seam flap (--seam) and the end margins (--margin) lie outside the model's cells and change none of
them; --kerf offsets every closed cut inwards by half the kerf (refused where a slit would vanish)."""

#: errors of this subcommand a user can fix (kirigami.cli adds them to the ones that exit with status 2)
EXPORT_ERRORS = (CutSheetError, CutFileError)


def _length(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a length in mm (allowed: a number >= 0)") from None
    if not v >= 0:
        raise argparse.ArgumentTypeError(f"{v:g} is below 0 (allowed: a number >= 0 mm)")
    return v


def add_export_arguments(p: argparse.ArgumentParser) -> None:
    p.epilog = EPILOG
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.add_argument("design_dir", metavar="DESIGN_DIR", help="a design folder (cut_pattern.svg, summary.json, "
                                                            "design.csv, shape.vtp)")
    p.add_argument("--format", required=True, choices=FORMATS + SHAPE_FORMATS, dest="fmt",
                   help="svg, dxf, pdf: the cut sheet; stl, ply: the predicted shape")
    p.add_argument("--out", help="output file (default: DESIGN_DIR/cut_pattern.dxf or .pdf, DESIGN_DIR/cut_sheet.svg "
                                 "(cut_pattern.svg is the design's own), DESIGN_DIR/shape.stl or .ply)")
    p.add_argument("--kerf", type=_length, help="cutter kerf in mm (default: the config's export.kerf_mm)")
    p.add_argument("--centre-line", action="store_true", dest="centre_line",
                   help="each slit as its centre line (tip to tip less half the kerf), for single-line cutters")
    p.add_argument("--seam", type=_length, help="glue flap beyond the seam, mm (default: export.seam_overlap_mm)")
    p.add_argument("--margin", type=_length, help="plain strips below/above the cells, mm (default: export.end_margin_mm)")
    p.add_argument("--bed", help="cutter bed WIDTHxHEIGHT in mm (e.g. 600x300): refuse a sheet that does not fit")
    p.add_argument("--paper", choices=["a4", "letter"], help="PDF page size (default: export.paper)")
    p.add_argument("--stroke", type=_length, help="SVG stroke width in mm (default: export.stroke_mm, hairline)")
    p.add_argument("--no-labels", action="store_false", dest="labels", help="leave out the labels layer")
    p.add_argument("--config", help="config YAML for the defaults (default: ./config.yaml, else the project's)")


def run_export_command(args: argparse.Namespace) -> int:
    """``kirigami export``: check the request, build the sheet (or convert the shape), write ``--out``."""
    d = Path(args.design_dir)
    if not d.is_dir():
        raise UsageError(f"DESIGN_DIR {d} is not a folder")
    section = kconfig.load(args.config or default_config()).get("export", {})
    if args.fmt in SHAPE_FORMATS:
        if not (d / "shape.vtp").is_file():
            raise UsageError(f"{d / 'shape.vtp'} does not exist (a design folder has the predicted shape there)")
        out = Path(args.out or d / f"shape.{args.fmt}")
        write_shape(d / "shape.vtp", out)
        print(f"{out}: the predicted shape as {args.fmt.upper()}")
        return 0
    if not (d / "cut_pattern.svg").is_file():
        raise UsageError(f"{d / 'cut_pattern.svg'} does not exist (a design folder has its cut file there)")
    out = Path(args.out or d / ("cut_sheet.svg" if args.fmt == "svg" else f"cut_pattern.{args.fmt}"))
    if out.resolve() == (d / "cut_pattern.svg").resolve():
        raise UsageError(f"--out {out}: that is the design's own cut file; choose another name")
    overrides = {k: v for k, v in (("kerf_mm", args.kerf), ("seam_mm", args.seam), ("margin_mm", args.margin))
                 if v is not None}
    overrides.update(centre_line=args.centre_line, labels=args.labels and bool(section.get("labels", True)))
    if args.bed:
        overrides["bed_mm"] = parse_bed(args.bed)
    options = SheetOptions.from_config(section, **overrides)
    style = SvgStyle(stroke_mm=args.stroke if args.stroke else float(section.get("stroke_mm", SvgStyle.stroke_mm)))
    sheet = cut_sheet(d, options)
    print(write_sheet(sheet, args.fmt, out, style, args.paper or section.get("paper", "a4")))
    return 0
