"""The balloon and render stage (rules ``balloon``, ``fig1_balloons``, ``render``, ``provenance``).

What ``render.smk`` asks at parse time (the design folders some rule writes a shape into, the rules'
sections for provenance.json) is in :mod:`kirigami.pipeline.plan`.
"""

from __future__ import annotations

import hashlib
import json
import platform
import re
import subprocess
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd
import pyvista as pv
from PIL import Image

from kirigami.design.balloons import BalloonSettings, balloon_summary, build_balloon
from kirigami.design.summary import table_record
from kirigami.files import atomic_path, write_csv, write_json
from kirigami.geometry.cut_file import read_cut_file, write_svg
from kirigami.inputs.tables import load_cell_table, load_ring_table
from kirigami.inputs.targets import load_design_target
from kirigami.pipeline.design import save_polydata
from kirigami.pipeline.figure_files import save_figure
from kirigami.plots import balloons as fig_balloons
from kirigami.plots import render as fig_render

#: the software whose versions provenance.json records
PACKAGES = ("kirigami", "numpy", "scipy", "scikit-fem", "gmsh", "pandas", "pyvista", "vtk", "shapely", "pypardiso",
            "snakemake")


# --------------------------------------------------------------------------- balloons (Fig. 1e-g)


def balloon(smk) -> None:
    """Rule ``balloon``: predict balloon ``name`` and write ``design.csv``, ``summary.json``, ``cut_pattern.svg``,
    ``shape.vtp``."""
    name, cfg = smk.wildcards.name, smk.params.cfg
    settings = BalloonSettings.from_config(cfg)
    case = cfg["balloons"]["cases"][name]
    cells = load_cell_table(smk.input.cell_table)
    ring = load_ring_table(smk.input.ring_table, settings.ring.H_over_L, settings.ring.stiff_delta1_over_L)
    b = build_balloon(name, case, settings, cells, ring)
    write_csv(smk.output.design, b.rows())
    sheet = b.sheet(settings.geometry)
    n_slits = write_svg(sheet, smk.output.pattern, title=f"kirigami sheet of balloon {name}")
    save_polydata(b.shape(), smk.output.shape)
    record = balloon_summary(b, case, cfg["load"]["Pbar_N_per_mm"])
    record["tables"] = {"cell": table_record(smk.input.cell_table), "ring": table_record(smk.input.ring_table)}
    record["cut_pattern"] = {"slits": n_slits, "width_mm": sheet.width, "height_mm": sheet.height}
    write_json(smk.output.summary, record)


def fig1_balloons(smk) -> None:
    """Rule ``fig1_balloons``: the balloons' cell maps and centre lines from their tables and summaries."""
    dirs = [Path(p).parent for p in smk.input.designs]
    balloons = [(pd.read_csv(d / "design.csv"), json.loads((d / "summary.json").read_text())) for d in dirs]
    save_figure(fig_balloons.plot_balloons(balloons), smk.output.png, smk.output.pdf)


# --------------------------------------------------------------------------- 3D renders


def design_picture(name: str, design_dir, L: float) -> np.ndarray:
    """The render of the design in ``design_dir`` (``shape.vtp``, ``cut_pattern.svg``, ``summary.json``, and
    ``design.csv`` for a centre line), its target taken from the summary when it names one."""
    design_dir = Path(design_dir)
    summ = {}
    if (design_dir / "summary.json").is_file():
        summ = json.loads((design_dir / "summary.json").read_text())
    tpath = (summ.get("target") or {}).get("path")
    target = load_design_target(tpath, summ.get("kind", "")) if tpath and Path(tpath).is_file() else None
    rows_csv = design_dir / "design.csv"
    centre = fig_render.centre_line_of(pd.read_csv(rows_csv) if rows_csv.is_file() else None)
    shape = pv.read(str(design_dir / "shape.vtp"))
    return fig_render.render_design(shape, read_cut_file(design_dir / "cut_pattern.svg"), L, target, centre,
                                    fig_render.render_title(name, summ))


def save_png(img: np.ndarray, path) -> None:
    """Write the image array as a PNG of 300 dpi, atomically."""
    with atomic_path(path) as tmp:
        Image.fromarray(img).save(tmp, format="png", dpi=(300, 300))


def render(smk) -> None:
    """Rule ``render``: ``render_<name>.png`` of the design folder of ``shape``."""
    save_png(design_picture(smk.wildcards.name, Path(smk.input.shape).parent, smk.params.L_mm), smk.output.png)


# --------------------------------------------------------------------------- provenance


def git_commit(directory) -> str | None:
    """``git rev-parse HEAD`` in ``directory``; None when git is absent or it is not in a repository."""
    try:
        done = subprocess.run(["git", "rev-parse", "HEAD"], cwd=directory, capture_output=True, text=True, check=False)
    except OSError:
        return None
    return (done.stdout.strip() or None) if done.returncode == 0 else None


def versions() -> dict[str, str | None]:
    """The installed version of each of :data:`PACKAGES` (None when absent)."""
    out = {}
    for pkg in PACKAGES:
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def result_files(out_dir: Path, rules: dict, skip: Path) -> dict:
    """Every result file under ``out_dir`` (not logs, benchmarks, hidden files or ``skip``): its sha256,
    size, the rule whose output regex matches it and that rule's config sections."""
    patterns = {name: [re.compile(x) for x in r["output_regex"]] for name, r in rules.items()}
    files = {}
    for f in sorted(out_dir.rglob("*")):
        rel = f.relative_to(out_dir)
        if not f.is_file() or rel.parts[0] in ("logs", "benchmarks") or f.name.startswith(".") or f == skip:
            continue
        rule = next((n for n, rx in patterns.items() if any(x.match(str(f)) for x in rx)), None)
        files[str(f)] = {"sha256": hashlib.sha256(f.read_bytes()).hexdigest(), "bytes": f.stat().st_size,
                         "rule": rule, "config_sections": rules[rule]["config_sections"] if rule else None}
    return files


def provenance(smk) -> None:
    """Rule ``provenance``: ``provenance.json``, every result file under ``out_dir`` with its sha256, the rule
    that wrote it and the config sections that rule reads; the whole config, its sha256, the software and
    the git commit."""
    rules = smk.params.rules
    files = result_files(Path(smk.params.out_dir), rules, Path(smk.output.json))
    cfg_text = json.dumps(smk.params.config, sort_keys=True)
    write_json(smk.output.json, {
        "note": "each file: the rule that wrote it and the config sections that rule reads; their values are "
                "under 'config' (the whole configuration this run used)",
        "config": smk.params.config, "config_sha256": hashlib.sha256(cfg_text.encode()).hexdigest(),
        "git_commit_at_run": git_commit(Path(smk.scriptdir)), "python": platform.python_version(),
        "versions": versions(),
        "rules": {n: {k: v for k, v in r.items() if k != "output_regex"} for n, r in rules.items()},
        "files": files})
