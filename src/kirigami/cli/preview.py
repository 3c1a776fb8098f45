"""``kirigami preview DESIGN_DIR``: the 3D render of one design folder, as the workflow's ``render`` rule draws it.

The folder holds what ``kirigami design`` (or the workflow) wrote: ``shape.vtp``, ``cut_pattern.svg``,
``summary.json`` and ``design.csv``; the picture (:func:`kirigami.pipeline.render.design_picture`: the
inflated shape with the cut pattern on it, the target when the summary names a file that exists) goes to
``DESIGN_DIR/render_<name>.png`` or ``--out``.  Off-screen: no display needed.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from kirigami.cli.arguments import UsageError
from kirigami.inputs import config as kconfig
from kirigami.pipeline.render import design_picture, save_png
from kirigami.pipeline.request import default_config

NEEDED = ("shape.vtp", "cut_pattern.svg")


def add_preview_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("design", metavar="DESIGN_DIR", help="a design folder written by kirigami design or the workflow")
    p.add_argument("--out", help="PNG to write (default: DESIGN_DIR/render_<name>.png)")
    p.add_argument("--config", help="config YAML for the cell width L (default: ./config.yaml, else the study's)")
    p.epilog = ("example:\n  kirigami design --target my_profile.csv --out my_design\n"
                "  kirigami preview my_design            # writes my_design/render_my_design.png")
    p.formatter_class = argparse.RawDescriptionHelpFormatter


def run_preview_command(args: argparse.Namespace) -> int:
    """Render the design folder ``args.design`` to a PNG; the path is printed."""
    folder = Path(args.design)
    if not folder.is_dir():
        raise UsageError(f"DESIGN_DIR {folder} is not a folder")
    missing = [f for f in NEEDED if not (folder / f).is_file()]
    if missing:
        raise UsageError(f"DESIGN_DIR {folder} has no {' or '.join(missing)}: not a design folder (kirigami design "
                         "writes one)")
    summary = folder / "summary.json"
    name = json.loads(summary.read_text()).get("name", folder.name) if summary.is_file() else folder.name
    L = kconfig.load(args.config or default_config())["geometry"]["L_mm"]
    out = Path(args.out) if args.out else folder / f"render_{name}.png"
    save_png(design_picture(name, folder, L), out)
    print(f"preview of {name}: {out}")
    return 0
