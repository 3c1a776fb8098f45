"""``kirigami design``: a user's target to a design folder (rows, cut file, predicted shape, figure).

It runs the same code as the workflow's ``design`` and ``design_figure`` rules
(:mod:`kirigami.pipeline.design`) on the request :func:`kirigami.pipeline.request.resolve_request`
makes of the arguments, and writes ``design.csv``, ``summary.json``, ``cut_pattern.svg``,
``shape.vtp`` and the figure ``<name>.png``/``.pdf`` into ``--out``; with ``--removal strips``, the
calabash's strategy (rows with strips cut out); with ``--fe-check``, the FE-true loop.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kirigami.cli.arguments import bounded_int
from kirigami.files import log_to
from kirigami.pipeline.design_figures import design_figure_files
from kirigami.pipeline.fe_loop import fe_check_design
from kirigami.inputs import config as kconfig
from kirigami.pipeline.removal import bulb_neck_design, strip_removal_design
from kirigami.pipeline.request import (RequestError, default_config, existing_file, is_bulb_neck, resolve_request,
                                       set_options, staged_design, table_path)

FE_FILES = ("column_check.csv", "fe_column_check.csv", "fe_design.csv", "fe_loop.json")


def add_design_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--target", required=True,
                   help="target CSV: 'r,z' profile (axisymmetric) or 'x,z' path, mm; or an SVG drawing (.svg): one half "
                        "of the silhouette (axisymmetric) or the centre line (path)")
    p.add_argument("--kind", choices=["axisymmetric", "path"],
                   help="axisymmetric: Eq. 1 with the cell table; path: Eq. 4 with the ring table (default: from the "
                        "target CSV's columns, r,z or x,z; an SVG drawing needs it)")
    p.add_argument("--rows", type=bounded_int(1),
                   help="number of kirigami rows n_z (>= 1; default: the middle of the counts that reach the target)")
    p.add_argument("--n-phi", type=bounded_int(3), dest="n_phi",
                   help="cells around n_phi (>= 3; default: the middle of those that cover the radii; a path design "
                        "uses the ring's n_cells)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--pressure", type=float, dest="pressure_kPa", metavar="KPA",
                   help="design at this inflation pressure (kPa): the tables are read off the recorded load paths "
                        "(<table>_path.csv beside each table) at Pbar = P R, linear in Pbar between recorded pressures; "
                        "a pressure outside the recorded range is refused (default: the study's Pbar, P = Pbar / R)")
    p.add_argument("--cell-table", help="cell strain table (default: <out_dir>/tables/cell_strains.csv of the config "
                                        "if it exists, else the study's, shipped with the package)")
    p.add_argument("--ring-table", help="ring table (default: <out_dir>/tables/ring.csv of the config if it exists, "
                                        "else the study's; path only)")
    p.add_argument("--config", help="config YAML (default: ./config.yaml, else the study's, shipped with the package)")
    p.add_argument("--name", help="design name (default: the target file's stem)")
    p.add_argument("--methods", help="comma-separated optimisers (default: the config's designs.optimisers.methods)")
    p.add_argument("--log", help="log file (default: standard error)")
    p.add_argument("--fe-check", action="store_true", dest="fe_check",
                   help="axisymmetric only: solve the design's column FE and close the design against it (the FE-true "
                        "loop; minutes: one column solve per iteration, config section fe_loop)")
    p.add_argument("--removal", choices=["none", "strips", "cells", "both"], default="none",
                   help="strips: a profile whose radius needs more hoop strain than the cells give gets elastomer strips "
                        "cut out of those rows (Eq. 8, the calabash's strategy, Fig. S19); both: a bulb-and-neck target "
                        "(columns part,x,z,r, like the squash) gets strips in the bulb and cells removed from the neck "
                        "(the squash's strategy, Fig. 4c-d; --rows the bulb's rows, --neck-rows the neck's)")
    p.add_argument("--neck-rows", type=bounded_int(1), dest="neck_rows",
                   help="--removal both: the neck's rows (default: the config's removal.squash.neck_rows)")
    p.add_argument("--target-tolerance", type=float, dest="target_tolerance", metavar="MM",
                   help="simplify the target (Douglas-Peucker) to MM whatever its point count (default: the config's "
                        "targets.tolerance_mm, 0.05, applied to a target of more than targets.exact_up_to_points points "
                        "and to every drawing)")
    p.add_argument("--smooth", type=float, metavar="MM",
                   help="smooth a digitised target's jitter: a Gaussian of width MM along z (profile) or its length "
                        "(path), endpoints kept; its effect is in summary.json (default: targets.smooth_mm, 0: none)")
    p.add_argument("--scale", type=float, metavar="MM_PER_UNIT",
                   help="SVG target: mm per drawing unit (default: from the document's width and viewBox)")
    p.epilog = ("examples:\n"
                "  kirigami design --target my_profile.csv --out my_design      (kind, rows and n_phi chosen for you)\n"
                "  kirigami design --target my_profile.csv --kind axisymmetric --rows 10 --n-phi 25 --out jar_design\n"
                "  kirigami design --target bottle.csv --removal strips --out bottle_design\n"
                "  kirigami design --target squash.csv --removal both --rows 16 --neck-rows 23 --n-phi 16 --out squash\n"
                "  kirigami design --target resources/targets/vase.svg --kind axisymmetric --rows 10 --n-phi 25 "
                "--out vase_design\n"
                "      (an SVG: one half of the silhouette, its axis a vertical line of the drawing or the path's\n"
                "       leftmost x, mm from the document's width and viewBox; a drawing without a physical width\n"
                "       needs --scale MM_PER_UNIT, e.g. 0.2646 for px at 96 per inch)\n"
                "  kirigami design --target scan.csv --kind axisymmetric --smooth 1.5 --rows 10 --n-phi 25 --out scan_design")
    p.formatter_class = argparse.RawDescriptionHelpFormatter


def run_fe_check(request, out) -> None:
    """``--fe-check``: the column FE of the design in ``out`` and the FE-true loop, its figure redrawn with both."""
    name = request.name
    s = fe_check_design(request.cfg, name, out, request.target, request.cell, request.n_phi)
    design_figure_files(name, out / "design.csv", out / "summary.json", out / f"{name}.png", out / f"{name}.pdf",
                        [out / f for f in FE_FILES])
    b = s["fe_target_before"]
    print(f"design {name}: column FE to target max {b['fe_target_max_mm']:.3g} mm, rms {b['fe_target_rms_mm']:.3g} "
          f"mm; after the FE-true loop (iteration {s['fe_loop']['kept_iteration']}) max {s['fe_target_max_mm']:.3g} "
          f"mm, rms {s['fe_target_rms_mm']:.3g} mm: {out}/fe_design.csv")


def run_bulb_neck(args: argparse.Namespace) -> int:
    """``--removal both`` on a bulb-and-neck target: the squash strategy into ``--out``."""
    cfg = kconfig.load(args.config or default_config())
    target = existing_file(args.target, "target file")
    cell = existing_file(table_path(args.cell_table, cfg, "cell"), "cell table (--cell-table)")
    ring = existing_file(table_path(args.ring_table, cfg, "ring"), "ring table (--ring-table)")
    set_options(cfg, args.methods, args.target_tolerance, args.smooth, args.scale)
    sq = cfg["removal"]["squash"]
    rows, n_phi = (args.rows or sq["bulb_rows"], args.neck_rows or sq["neck_rows"]), args.n_phi or sq["n_phi"]
    name = args.name or target.stem
    summ = bulb_neck_design(cfg, target, cell, ring, rows, n_phi, Path(args.out), name)
    mm = summ["mismatch_mm"]
    print(f"design {name}: {rows[0]} bulb rows + {rows[1]} neck rows x {n_phi} cells; silhouette mismatch "
          f"{mm['first']['silhouette_mm']:.3g} mm without removal, {mm['improved']['silhouette_mm']:.3g} mm with strips "
          f"and removed cells; outputs in {args.out}")
    return 0


def check_removal(args: argparse.Namespace, bulb_neck: bool) -> None:
    """The ``--removal`` asked for fits the target (a profile: strips; a bulb-and-neck target: both)."""
    if args.removal == "cells":
        raise RequestError("--removal cells: removed cells narrow the neck of a bulb-and-neck target, always with strips "
                           "in its bulb (the squash of Fig. 4c-d); pass --removal both")
    if bulb_neck and args.removal != "both":
        raise RequestError(f"target {args.target} is a bulb and a neck (columns part,x,z,r): it is designed with its "
                           "removal (the squash's strategy); pass --removal both")
    if not bulb_neck and args.removal == "both":
        raise RequestError("--removal both needs a bulb-and-neck target (columns part,x,z,r, like "
                           "resources/targets/squash.csv); for a profile pass --removal strips")
    if args.removal != "none" and args.kind == "path":
        raise RequestError("--removal strips: strips widen the hoop strain of an axisymmetric design; a path has none")
    if args.removal != "none" and args.pressure_kPa is not None:
        raise RequestError(f"--pressure with --removal {args.removal}: the strip table records one pressure (the study's "
                           "Pbar), no load path; design with removal at the study's pressure (drop --pressure)")
    if args.removal != "none" and args.fe_check:
        raise RequestError("--fe-check with --removal: the command's FE-true loop closes plain Eq. 1 designs; the "
                           "workflow's fe_loop rule closes the squash and calabash")


def run_design_command(args: argparse.Namespace) -> int:
    """``kirigami design``: resolve the request, warn of what the tables cannot reach, design into ``--out``."""
    bulb_neck = is_bulb_neck(existing_file(args.target, "target file"))
    check_removal(args, bulb_neck)
    if bulb_neck:
        return run_bulb_neck(args)
    request = resolve_request(args.target, kind=args.kind, rows=args.rows, n_phi=args.n_phi, config=args.config,
                              cell_table=args.cell_table, ring_table=args.ring_table, name=args.name,
                              methods=args.methods, target_tolerance=args.target_tolerance, smooth=args.smooth,
                              scale=args.scale, fe_check=args.fe_check, pressure_kPa=args.pressure_kPa)
    for note in request.notes:
        print(f"kirigami design: {note}", file=sys.stderr)
    out = Path(args.out)
    with log_to(args.log) as log:
        for w in request.warnings():
            print(f"kirigami design: warning: {w}", file=sys.stderr)
            if args.log:
                log.warning("%s", w)
        if args.removal == "strips":
            record = strip_removal_design(request, out)
            first, improved = record["first"]["shape_mismatch_mm"], record["improved"]["shape_mismatch_mm"]
            print(f"design {request.name}: shape mismatch {first:.3g} mm without removal, {improved:.3g} mm with "
                  f"strips in rows {record['strip_rows']}; outputs in {out}")
            if improved > first:
                print(f"kirigami design: warning: the strips made the fit worse ({improved:.3g} mm against {first:.3g} "
                      f"mm): the design without removal, {out}/design_first.csv, is the better one here",
                      file=sys.stderr)
        else:
            design = staged_design(request, out)
            objs = ", ".join(f"{k} {r.objective:.4g}" for k, r in design.runs.items())
            print(f"design {request.name}: kept {design.best}; objectives (mm): {objs}; outputs in {out}")
        if args.fe_check:
            run_fe_check(request, out)
    return 0
