"""What every pipeline step shares: the call from a rule's ``script:`` and sweep records (saving a figure is
:mod:`kirigami.pipeline.figure_files`, which only figure rules import).

A rule's ``script:`` is one file of ``workflow/scripts/`` that hands Snakemake's ``snakemake`` object to
:func:`run` with the stage module of this package; :func:`run` calls the module's function named after
the rule, with the rule's log receiving the progress lines.  A ``script:`` job runs in a plain Python
process, so a job does not re-parse the workflow (a ``run:`` job would spawn Snakemake again).
"""

from __future__ import annotations

import json
from pathlib import Path
from types import ModuleType

from kirigami.files import log_to


def run(stage: ModuleType, smk, rule: str | None = None) -> None:
    """Call ``stage.<rule name>(smk)`` with the rule's first log file as the log (``rule``: the function's
    name, for the rules made one per design in a loop, ``inflation_<name>``)."""
    step = getattr(stage, rule or smk.rule)
    with log_to(smk.log[0] if smk.log else None):
        step(smk)


def records(paths) -> list[dict]:
    """The JSON records of a sweep's points; a corrupted file is named."""
    out = []
    for p in paths:
        try:
            out.append(json.loads(Path(p).read_text()))
        except json.JSONDecodeError as e:
            raise ValueError(f"{p} is not valid JSON ({e}); delete it and rerun to recompute that point") from None
    return out
