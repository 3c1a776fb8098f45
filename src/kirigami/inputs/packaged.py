"""The files that ship with the package: the study's config and schema, its cell and ring tables, the targets.

An installed ``kirigami`` works from any folder: what a command does not find where the user points
(``--config``, ``--cell-table``, a ``resources/targets/...`` path of the config) it takes from here,
through :mod:`importlib.resources`.  In the repository these are links to the tracked files
(``config.yaml``, ``results/tables/``, ``resources/targets/``), so they are always the committed ones.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

DATA = resources.files("kirigami") / "data"
#: the study's tables a design reads by default, by the name of the CLI option
TABLES = {"cell": "cell_strains.csv", "ring": "ring.csv"}
TARGETS_PREFIX = "resources/targets/"


def packaged_file(*parts: str) -> Path | None:
    """The shipped file ``data/<parts>`` as a path on disk, or None when it is not shipped."""
    p = DATA.joinpath(*parts)
    return Path(str(p)) if p.is_file() else None


def packaged_config() -> Path | None:
    """The study's ``config.yaml`` as shipped."""
    return packaged_file("config.yaml")


def packaged_table(kind: str) -> Path | None:
    """The study's ``cell`` or ``ring`` table as shipped (``results/tables/`` of the committed study)."""
    return packaged_file("tables", TABLES[kind])


def packaged_target(path: str | Path) -> Path | None:
    """A config's ``resources/targets/<name>`` path, as shipped (None for any other path)."""
    text = Path(path).as_posix()
    return packaged_file("targets", text[len(TARGETS_PREFIX):]) if text.startswith(TARGETS_PREFIX) else None
