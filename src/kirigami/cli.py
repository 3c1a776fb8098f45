"""Command line of the study: ``kirigami <subcommand> ...``.

Subcommands are registered in :data:`SUBCOMMANDS` (name -> (add_arguments,
run)); each ``run(args)`` returns the exit status.  Errors a user can fix
(a malformed target, a missing table, an impossible request) print one
clear line and exit with status 2.

``kirigami design --target FILE --kind axisymmetric|path --rows N --n-phi M --out DIR``
runs the same code as the workflow's ``design`` and ``design_figure`` rules
(:mod:`kirigami.pipeline.design`) on a user's own target and writes the
same outputs into ``DIR``: ``design.csv``, ``summary.json``,
``cut_pattern.svg``, ``shape.vtp`` and the figure ``<name>.png``/``.pdf``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Callable

from kirigami.design.designs import Design
from kirigami.design.optimisers import METHODS
from kirigami.design.problems import DesignError
from kirigami.design.settings import DesignSpec
from kirigami.files import log_to
from kirigami.geometry.sheet import GeometryError
from kirigami.inputs import config as kconfig
from kirigami.inputs.config import ROOT, ConfigError
from kirigami.inputs.tables import TableError
from kirigami.inputs.targets import TargetError
from kirigami.pipeline.design import design_figure_files, design_files, design_warnings, load_design_inputs
from kirigami.pipeline.fe_loop import fe_check_design


class UsageError(ValueError):
    """A command-line request that cannot run; the message says why."""


def _positive_int(minimum: int, maximum: int = 500):
    """An integer in ``[minimum, maximum]`` (the config schema's range of the same quantity)."""
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer (allowed: {minimum} to {maximum})") from None
        if v < minimum:
            raise argparse.ArgumentTypeError(f"{v} is below the minimum {minimum} (allowed: {minimum} to {maximum})")
        if v > maximum:
            raise argparse.ArgumentTypeError(f"{v} is above the maximum {maximum} (allowed: {minimum} to {maximum})")
        return v
    return parse


def _default_config() -> Path:
    here = Path("config.yaml")
    return here if here.is_file() else ROOT / "config.yaml"


def _existing_file(path: str | Path | None, what: str) -> Path | None:
    if path is None:
        return None
    p = Path(path)
    if not p.is_file():
        raise UsageError(f"{what} {p} does not exist")
    return p


# --------------------------------------------------------------------------- design


def add_design_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--target", required=True, help="target CSV: 'r,z' profile (axisymmetric) or 'x,z' path, mm")
    p.add_argument("--kind", required=True, choices=["axisymmetric", "path"],
                   help="axisymmetric: Eq. 1 with the cell table; path: Eq. 4 with the ring table")
    p.add_argument("--rows", required=True, type=_positive_int(1), help="number of kirigami rows n_z (>= 1)")
    p.add_argument("--n-phi", required=True, type=_positive_int(3), dest="n_phi",
                   help="cells around n_phi (>= 3; a path design needs the ring's n_cells)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--cell-table", help="cell strain table (default: <out_dir>/tables/cell_strains.csv of the config)")
    p.add_argument("--ring-table", help="ring table (default: <out_dir>/tables/ring.csv of the config; path only)")
    p.add_argument("--config", help="config YAML (default: ./config.yaml, else the project's)")
    p.add_argument("--name", help="design name (default: the target file's stem)")
    p.add_argument("--methods", help="comma-separated optimisers (default: the config's designs.optimisers.methods)")
    p.add_argument("--log", help="log file (default: standard error)")
    p.add_argument("--fe-check", action="store_true", dest="fe_check",
                   help="axisymmetric only: solve the design's column FE and close the design against it (the FE-true "
                        "loop; minutes: one column solve per iteration, config section fe_loop)")


def _staged_design(spec: DesignSpec, target: Path, out: Path, cell, ring) -> Design:
    """Run the design into a hidden folder inside ``out`` and move its files into ``out`` only when
    all are written: an interrupted or failed design leaves the previous outputs whole and consistent."""
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(dir=out, prefix=f".{spec.name}.partial."))
    try:
        design = design_files(spec, target, cell, ring, stage, "summary.json")
        design_figure_files(spec.name, stage / "design.csv", stage / "summary.json", stage / f"{spec.name}.png",
                            stage / f"{spec.name}.pdf")
        for f in sorted(stage.iterdir()):
            os.replace(f, out / f.name)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return design


def run_design_command(args: argparse.Namespace) -> int:
    """``kirigami design``: check the request, warn of what the tables cannot reach, design into ``--out``."""
    cfg = kconfig.load(args.config or _default_config())
    target = _existing_file(args.target, "target file")
    tables = Path(cfg["out_dir"]) / "tables"
    cell = Path(args.cell_table) if args.cell_table else tables / "cell_strains.csv"
    ring = Path(args.ring_table) if args.ring_table else tables / "ring.csv"
    if args.kind == "axisymmetric":
        cell = _existing_file(cell, "cell table (--cell-table)")
        ring = None
    else:
        ring = _existing_file(ring, "ring table (--ring-table)")
        # the cell table only sets the tube's radius of a path design: optional
        cell = cell if cell.is_file() else None
        if args.fe_check:
            raise UsageError("--fe-check: the FE-true loop closes axisymmetric designs (the column FE); a path "
                             "design has no column check yet")
        if args.n_phi != cfg["ring"]["n_cells"]:
            raise UsageError(f"--n-phi {args.n_phi}: a path design uses the ring table of ring.n_cells = "
                             f"{cfg['ring']['n_cells']} cells; pass --n-phi {cfg['ring']['n_cells']}")
    if args.methods:
        methods = [m.strip() for m in args.methods.split(",") if m.strip()]
        unknown = [m for m in methods if m not in METHODS]
        if unknown or not methods:
            raise UsageError(f"--methods {args.methods}: known optimisers are {', '.join(METHODS)}")
        cfg["designs"]["optimisers"]["methods"] = methods
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} exists and is not a folder")
    name = args.name or target.stem
    spec = DesignSpec.from_config(name, args.kind, args.rows, args.n_phi, cfg)
    with log_to(args.log) as log:
        for w in design_warnings(spec, load_design_inputs(spec, target, cell, ring)):
            print(f"kirigami design: warning: {w}", file=sys.stderr)
            if args.log:
                log.warning("%s", w)
        design = _staged_design(spec, target, out, cell, ring)
        objs = ", ".join(f"{k} {r.objective:.4g}" for k, r in design.runs.items())
        print(f"design {name}: kept {design.best}; objectives (mm): {objs}; outputs in {out}")
        if args.fe_check:
            s = fe_check_design(cfg, name, out, target, cell, args.n_phi)
            design_figure_files(name, out / "design.csv", out / "summary.json", out / f"{name}.png", out / f"{name}.pdf",
                                [out / f for f in ("column_check.csv", "fe_column_check.csv", "fe_design.csv",
                                                   "fe_loop.json")])
            b = s["fe_target_before"]
            print(f"design {name}: column FE to target max {b['fe_target_max_mm']:.3g} mm, rms "
                  f"{b['fe_target_rms_mm']:.3g} mm; after the FE-true loop (iteration "
                  f"{s['fe_loop']['kept_iteration']}) max {s['fe_target_max_mm']:.3g} mm, rms "
                  f"{s['fe_target_rms_mm']:.3g} mm: {out}/fe_design.csv")
    return 0


# --------------------------------------------------------------------------- entry point

SUBCOMMANDS: dict[str, tuple[Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], int], str]] = {
    "design": (add_design_arguments, run_design_command,
               "inverse design of a target shape: optimised rows, cut file, predicted shape"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="kirigami", description="Kirigami inflatables (Jin et al., Adv. Mater. 2020)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="command")
    for name, (add, _, help_) in SUBCOMMANDS.items():
        add(sub.add_parser(name, help=help_, description=help_))
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return SUBCOMMANDS[args.command][1](args)
    except (UsageError, ConfigError, TargetError, TableError, DesignError, GeometryError) as e:
        print(f"kirigami {args.command}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a fault of the machine (permissions, a full disk): no partial output is left
        print(f"kirigami {args.command}: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
