"""Command line of the study: ``kirigami <subcommand> ...``.

Subcommands are registered in :data:`SUBCOMMANDS` (name -> (add_arguments, run, help)), one module each
(:mod:`kirigami.cli.design`, :mod:`kirigami.cli.preview`, :mod:`kirigami.cli.export`); each
``run(args)`` returns the exit status.  Errors a user can fix (a malformed target, a missing table, an
impossible request) print one clear line and exit with status 2; ``--help`` of each shows an example.
"""

from __future__ import annotations

import argparse
import sys
from importlib import metadata
from typing import Callable

from kirigami.cli.arguments import UsageError
from kirigami.cli.design import add_design_arguments, run_design_command
from kirigami.cli.export import EXPORT_ERRORS, add_export_arguments, run_export_command
from kirigami.cli.preview import add_preview_arguments, run_preview_command
from kirigami.design.problems import DesignError
from kirigami.geometry.sheet import GeometryError
from kirigami.inputs.config import ConfigError
from kirigami.inputs.tables import TableError
from kirigami.inputs.targets import TargetError
from kirigami.pipeline.request import RequestError

#: what a user can fix: exit status 2 and one line
USER_ERRORS = (UsageError, RequestError, ConfigError, TargetError, TableError, DesignError, GeometryError,
               *EXPORT_ERRORS)

SUBCOMMANDS: dict[str, tuple[Callable[[argparse.ArgumentParser], None], Callable[[argparse.Namespace], int], str]] = {
    "design": (add_design_arguments, run_design_command,
               "inverse design of a target shape: optimised rows, cut file, predicted shape"),
    "preview": (add_preview_arguments, run_preview_command, "the 3D render of one design folder (PNG)"),
    "export": (add_export_arguments, run_export_command,
               "a design folder's cut sheet for a cutter (SVG, DXF, 1:1 PDF) or its shape (STL, PLY)"),
}


def package_version() -> str:
    """The installed distribution's version (``pyproject.toml``)."""
    try:
        return metadata.version("kirigami")
    except metadata.PackageNotFoundError:
        return "unknown (not installed)"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="kirigami", description="Kirigami inflatables (Jin et al., Adv. Mater. 2020)")
    parser.add_argument("--version", action="version", version=f"kirigami {package_version()}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="command")
    for name, (add, _, help_) in SUBCOMMANDS.items():
        add(sub.add_parser(name, help=help_, description=help_))
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return SUBCOMMANDS[args.command][1](args)
    except USER_ERRORS as e:
        print(f"kirigami {args.command}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a fault of the machine (permissions, a full disk): no partial output is left
        print(f"kirigami {args.command}: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
