"""The column stage (DESIGN.md section 8): the column check of a design and its summary.json.

Rules ``column_check`` (``column_check.csv``/``.json``, ``column.vtu``, ``column_profile.vtu`` of a design) and
``design_summary`` (a design's ``summary.json``, with the check's distances when it has one); the
superposition figure drawn from them is :mod:`kirigami.pipeline.column_figures`'s (these jobs load no
plotting library).  Every file is written atomically.
"""

from __future__ import annotations

import json
from pathlib import Path

import meshio

from kirigami.checks.column import ColumnSettings, check_design, summary_with_check
from kirigami.checks.path import path_summary
from kirigami.fem.vtu import write_sheet_vtu
from kirigami.files import atomic_path, write_csv, write_json


def write_polyline_vtu(mesh: meshio.Mesh, path) -> None:
    """A meshio line mesh (the FE meridian) as VTU, atomically."""
    with atomic_path(path) as tmp:
        meshio.write(str(tmp), mesh, file_format="vtu")


def column_check_files(cfg: dict, name: str, design_csv, n_phi: int, rows, out: dict) -> dict:
    """The column FE of design ``name`` against its superposition, written to ``out["csv"|"json"|"vtu"|"profile"]``;
    the check's summary.  A column that does not converge still writes its summary (the distances ``None``)
    and raises."""
    check = check_design(cfg, name, design_csv, n_phi, ColumnSettings.from_config(cfg["column"]), rows=rows)
    if not check.converged:
        write_json(out["json"], check.summary)
        raise RuntimeError(f"column of design {name} did not converge: {check.summary['reason']}")
    problem, z = check.result.problem, check.result.z
    write_csv(out["csv"], check.frame)
    write_sheet_vtu(problem.sm.mesh, problem.vtu_fields(z), out["vtu"])
    write_polyline_vtu(problem.profile_mesh(z), out["profile"])
    write_json(out["json"], check.summary)
    return check.summary


def column_check(smk) -> None:
    """Rule ``column_check``: the column FE of design ``wildcards.name`` against its superposition."""
    column_check_files(smk.params.cfg, smk.wildcards.name, smk.input.design, smk.params.n_phi, smk.params.rows,
                       {k: smk.output[k] for k in ("csv", "json", "vtu", "profile")})


def design_summary(smk) -> None:
    """A design's ``summary.json``: its ``design_summary.json`` plus, when column-checked, the check's distances,
    and, when path-checked, the whole design's end error (``path_check_end_error_mm``)."""
    check = json.loads(Path(smk.input.column[0]).read_text()) if smk.input.column else None
    loop = json.loads(Path(smk.input.fe_loop[0]).read_text()) if smk.input.get("fe_loop") else None
    out = summary_with_check(json.loads(Path(smk.input.summary).read_text()), check, loop)
    if smk.input.get("path_check"):  # a path design's ring-column check (issue 19)
        out.update(path_summary(json.loads(Path(smk.input.path_check[0]).read_text())))
    write_json(smk.output[0], out)
