"""The benchmark runner: ``python -m benchmarks [NAME ...] [--repeat N] [--out PATH | --write]``.

Figures go to an untracked file (``--out``, default under the temporary directory); only ``--write``
(``make bench``) merges them into the tracked ``results/benchmarks/benchmarks.json``.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from pathlib import Path

from kirigami.pipeline import job_env

from . import common

#: name -> (module, what, keyword of the repeat count or None, run by default)
BENCHMARKS = {
    "cell": ("cell_solve", "one cell solve at the default mesh; the Newton step against its factorisation", "repeats", True),
    "felupe": ("felupe_compare", "ours against FElupe on the same problem, paired A B A B", "repeats", True),
    "solvers": ("solvers", "the sparse direct solvers on one cell tangent", "repeats", True),
    "scaling": ("scaling", "time and memory against unknowns over 4 meshes", "repeats", True),
    "ring": ("ring_solve", "one ring solve (8 cells)", "repeats", True),
    "column": ("column", "the jar's column solve (minutes)", "repeats", False),
    "chord": ("chord", "Newton's chord steps against plain Newton on a cell, a ring and the jar's column, paired",
              "repeats", False),
    "study": ("full_study", "the whole study from scratch on a fresh clone (tens of minutes)", None, False),
    "dense_target": ("dense_target", "design time of a 200,000-point target against its 50-point version", "repeats", True),
    "overhead": ("job_overhead", "a workflow job's start and imports outside its work; the workflow parse", "repeats",
                 True),
    "scheduler": ("scheduler", "Snakemake's own CPU on a toy workflow: its timers as they are against one", "repeats",
                  True),
    "fe_loop": ("fe_loop", "the FE-true loop's cost per design, collected from results/designs", None, True),
    "goals": ("goals", "the speed goals against the figures in the file (last: it reads what the others wrote)", None,
              True),
}
DEFAULT = [k for k, v in BENCHMARKS.items() if v[3]]


def _shown(path: Path) -> str:
    try:
        return str(path.relative_to(common.ROOT))
    except ValueError:
        return str(path)


def parser() -> argparse.ArgumentParser:
    listing = "\n".join(f"  {k:<8} {v[1]}{'' if v[3] else ' (only when named)'}" for k, v in BENCHMARKS.items())
    p = argparse.ArgumentParser(
        prog="python -m benchmarks", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run the benchmarks and record their figures.",
        epilog=f"benchmarks:\n{listing}\n\ndefault: {' '.join(DEFAULT)}")
    p.add_argument("names", nargs="*", metavar="NAME", help="benchmarks to run (default: all but column, chord and study)")
    p.add_argument("--repeat", type=int, default=None, metavar="N",
                   help="repeats of each timed benchmark (default: each benchmark's own)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--out", type=Path, default=None, metavar="PATH",
                       help=f"JSON the figures are merged into (default {common.LOCAL_OUT}, untracked)")
    where.add_argument("--write", action="store_true",
                       help=f"merge the figures into the tracked {_shown(common.OUT)} (make bench)")
    return p


def parse(argv=None) -> argparse.Namespace:
    p = parser()
    args = p.parse_args(argv)
    unknown = [n for n in args.names if n not in BENCHMARKS]
    if unknown:
        p.error(f"unknown benchmark(s) {', '.join(unknown)}; valid: {', '.join(BENCHMARKS)}")
    if args.repeat is not None and args.repeat < 1:
        p.error("--repeat must be at least 1")
    args.names = list(dict.fromkeys(args.names)) or list(DEFAULT)
    args.out = common.OUT if args.write else (args.out or common.LOCAL_OUT)
    return args


def main(argv=None) -> int:
    args = parse(argv)
    previous = common.set_target(args.out)
    try:
        for name in args.names:
            module, _, repeat_kw, _ = BENCHMARKS[name]
            fn = importlib.import_module(f"{__package__}.{module}").main
            kw = {repeat_kw: args.repeat} if repeat_kw and args.repeat is not None else {}
            print(f"== {name}", flush=True)
            fn(**kw)
    finally:
        common.set_target(previous)
    print(f"figures merged into {args.out}")
    return 0


if __name__ == "__main__":
    if any(k not in os.environ for k in job_env.MALLOC):  # time what a workflow job runs (its malloc settings)
        job_env.exec_with_malloc([sys.executable, "-m", "benchmarks", *sys.argv[1:]])
    sys.exit(main())
