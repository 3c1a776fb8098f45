"""The removal stage (Fig. 4c-d, S15-S16, S19): the squash, the calabash and the supercell check of Eq. 8.

Data rules ``squash``, ``calabash`` (a design directory: rows, cut patterns, shapes, design_summary.json and
figure.json, what its figure draws), ``supercell_point`` (one FE supercell) and ``supercell_table``,
``strip_point`` (one S15b supercell of the strip table's grid) and ``strip_table`` (what the designs read with
``removal.strip_model: supercell``); figure
rules ``squash_figure``, ``calabash_figure`` and ``supercell_figure`` read what those wrote.  Every file is
written atomically.
"""

from __future__ import annotations

import copy
import json
import logging
from pathlib import Path
from types import SimpleNamespace

import pandas as pd

from kirigami.design.calabash import calabash_layout, calabash_mesh, calabash_summary, cut_record, design_calabash
from kirigami.design.calabash import figure_record as calabash_figure_record
from kirigami.design.neck import SquashShape
from kirigami.inputs.sections import Geometry, RingSettings
from kirigami.design.squash import SHAPES, design_squash, squash_layout, squash_mesh, squash_summary
from kirigami.design.squash import figure_record as squash_figure_record
from kirigami.files import write_csv, write_json
from kirigami.geometry.cut_file import write_svg
from kirigami.inputs.tables import StripTable, load_cell_table, load_ring_table, load_strip_table
from kirigami.inputs.targets import TargetSettings, load_squash_target, load_target
from kirigami.pipeline.design import save_polydata
from kirigami.pipeline.design_figures import fe_records
from kirigami.pipeline.request import DesignRequest, staged
from kirigami.pipeline.figure_files import save_figure
from kirigami.pipeline.step import records
from kirigami.plots.removal import plot_calabash, plot_squash

log = logging.getLogger("kirigami")


def strip_input(smk, cfg: dict, paths: dict[str, str]) -> StripTable | None:
    """The strip table with ``removal.strip_model: supercell`` (its path added to ``paths``), else None (Eq. 8)."""
    if cfg["removal"].get("strip_model", "eq8") != "supercell":
        return None
    paths["strip_table"] = str(smk.input.strip_table)
    log.info("strip rows from the supercell FE table %s (removal.strip_model = supercell)", paths["strip_table"])
    return load_strip_table(paths["strip_table"])


def squash_files(cfg: dict, paths: dict[str, str], strips: StripTable | None, out) -> dict:
    """The squash strategy's designs (bulb by Eq. 1 with strips, neck by Eq. 4 with removed cells, joint,
    constant ``w_e``) on the bulb-and-neck target ``paths["target"]`` with ``removal.squash``'s rows, and
    their files ``out.design``, ``.first``, ``.joint``, ``.pattern``, ``.pattern_first``, ``.shape``,
    ``.shape_first``, ``.summary``, ``.figure`` (the rule's outputs, or a ``kirigami design`` folder)."""
    ring = load_ring_table(paths["ring_table"], cfg["ring"]["H_over_L"], cfg["ring"]["stiff_delta1_over_L"])
    d = design_squash(cfg, load_squash_target(paths["target"]), load_cell_table(paths["cell_table"]), ring, strips)
    geometry, ring_settings = Geometry.from_config(cfg["geometry"]), RingSettings.from_config(cfg["ring"])
    improved, first, joint = (squash_layout(d, k, geometry, ring_settings) for k in ("improved", "first", "joint"))
    write_csv(out.design, improved.rows)
    write_csv(out.first, first.rows)
    write_csv(out.joint, joint.rows)
    n_slits = write_svg(improved.sheet, out.pattern, removed=improved.removed,
                        title="kirigami sheet of the squash (strips and cells cut out)")
    write_svg(first.sheet, out.pattern_first, title="kirigami sheet of the squash, first design")
    save_polydata(squash_mesh(d.shapes["improved"]), out.shape)
    save_polydata(squash_mesh(d.shapes["first"]), out.shape_first)
    summ = squash_summary(d, cfg, paths, improved, n_slits)
    write_json(out.summary, summ)
    write_json(out.figure, squash_figure_record(d, cfg["removal"]["constant_w_e_mm"]))
    log.info("squash: silhouette mismatch first %.3f mm, strips only %.3f, strips + cells %.3f, joint %.3f, "
             "constant w_e %.3f", *(d.mismatch[k]["silhouette_mm"] for k in SHAPES if k != "joint_strips_only"))
    return summ


def squash(smk) -> None:
    """The squash's designs: rows (improved, first, joint), cut patterns, shapes, summary, figure record."""
    cfg = smk.params.cfg
    paths = {k: str(smk.input[k]) for k in ("target", "cell_table", "ring_table")}
    squash_files(cfg, paths, strip_input(smk, cfg, paths), smk.output)


def calabash_files(cfg: dict, paths: dict[str, str], strips: StripTable | None, out, name: str = "calabash") -> dict:
    """The calabash strategy's designs (Eq. 1, then strips) on ``paths["target"]``, with ``removal.calabash``'s rows
    and cells around, and their files ``out.design``, ``.first``, ``.pattern``, ``.shape``, ``.summary``,
    ``.figure`` (the rule's outputs, or the folder of ``kirigami design --removal strips``); the summary."""
    d = design_calabash(cfg, load_target(paths["target"], "axisymmetric", TargetSettings.from_config(cfg.get("targets"))),
                        load_cell_table(paths["cell_table"]), strips, name=name)
    write_csv(out.design, d.improved_rows())
    write_csv(out.first, d.first_rows())
    sheet, rects = calabash_layout(d, Geometry.from_config(cfg["geometry"]))
    n_slits = write_svg(sheet, out.pattern, removed=rects, title=f"kirigami sheet of design {name} (strips cut out)")
    save_polydata(calabash_mesh(d), out.shape)
    summ = calabash_summary(d, cfg, paths, cut_record(sheet, rects, n_slits))
    write_json(out.summary, summ)
    write_json(out.figure, calabash_figure_record(d))
    log.info("%s: shape mismatch %.3f mm without removal, %.3f mm with strips in rows %s", name,
             summ["first"]["shape_mismatch_mm"], summ["improved"]["shape_mismatch_mm"], summ["strip_rows"])
    return summ


def calabash(smk) -> None:
    """The calabash's designs: rows (with strips, first), cut pattern, shape, summary, figure record."""
    cfg = smk.params.cfg
    paths = {k: str(smk.input[k]) for k in ("target", "cell_table")}
    calabash_files(cfg, paths, strip_input(smk, cfg, paths), smk.output)


def _stage_files(stage: Path, names: dict[str, str]) -> SimpleNamespace:
    return SimpleNamespace(**{k: stage / f for k, f in names.items()})


def strip_removal_design(request: DesignRequest, out) -> dict:
    """``kirigami design --removal strips``: the calabash strategy on the request's profile, rows and cells around
    (Eq. 8 strips), its files and figure written into ``out`` atomically; the summary."""
    cfg = copy.deepcopy(request.cfg)
    cfg["removal"]["calabash"] = {"target": str(request.target), "rows": request.rows, "n_phi": request.n_phi}
    paths = {"target": str(request.target), "cell_table": str(request.cell)}
    with staged(out, request.name) as stage:
        files = _stage_files(stage, {"design": "design.csv", "first": "design_first.csv", "pattern": "cut_pattern.svg",
                                     "shape": "shape.vtp", "summary": "summary.json", "figure": "figure.json"})
        summ = calabash_files(cfg, paths, None, files, name=request.name)
        rec = json.loads(files.figure.read_text())
        save_figure(plot_calabash(load_target(paths["target"], "axisymmetric"), rec, None),
                    stage / f"{request.name}.png", stage / f"{request.name}.pdf")
    return summ


def bulb_neck_design(cfg: dict, target: Path, cell: Path, ring: Path, rows: tuple[int, int], n_phi: int, out,
                     name: str) -> dict:
    """``kirigami design --removal both`` on a bulb-and-neck target (``part,x,z,r``): the squash strategy
    (strips in the bulb's rows, cells removed from the neck's) with ``rows = (bulb, neck)``, its files and
    figure written into ``out`` atomically; the summary."""
    cfg = copy.deepcopy(cfg)
    cfg["removal"]["squash"] = {"target": str(target), "bulb_rows": rows[0], "neck_rows": rows[1], "n_phi": n_phi}
    paths = {"target": str(target), "cell_table": str(cell), "ring_table": str(ring)}
    with staged(out, name) as stage:
        files = _stage_files(stage, {"design": "design.csv", "first": "design_first.csv", "joint": "design_joint.csv",
                                     "pattern": "cut_pattern.svg", "pattern_first": "cut_pattern_first.svg",
                                     "shape": "shape.vtp", "shape_first": "shape_first.vtp",
                                     "summary": "summary.json", "figure": "figure.json"})
        summ = squash_files(cfg, paths, None, files)
        summ["name"] = name
        write_json(files.summary, summ)
        save_figure(squash_figure_of(files.figure, target, None), stage / f"{name}.png", stage / f"{name}.pdf")
    return summ


def squash_figure_of(figure_json, target, fe: dict | None):
    """The squash figure (:func:`~kirigami.plots.removal.plot_squash`) from its figure record and target file."""
    rec = json.loads(Path(figure_json).read_text())
    shapes_ = {k: SquashShape.from_record(v) for k, v in rec["shapes"].items()}
    bulbs = {"per-row $w_e$": rec["bulbs"]["per_row"],
             f"constant $w_e$ = {rec['constant_w_e_mm']:g} mm": rec["bulbs"]["constant"]}
    return plot_squash(load_squash_target(target), shapes_, rec["mismatch_mm"], rec["R_mm"], bulbs, fe)


def squash_figure(smk) -> None:
    """Target vs the first, improved and joint squash designs and the S16 bulbs (Fig. 4c-d, S16)."""
    fig = squash_figure_of(smk.input.figure, smk.input.target, fe_records(list(smk.input.get("fe", [])) or None))
    save_figure(fig, smk.output.png, smk.output.pdf)


def calabash_figure(smk) -> None:
    """Target vs the calabash without and with strips, and its design map (Fig. S19)."""
    rec = json.loads(Path(smk.input.figure).read_text())
    fe = fe_records(list(smk.input.get("fe", [])) or None)
    fig = plot_calabash(load_target(smk.input.target, "axisymmetric"), rec, fe)
    save_figure(fig, smk.output.png, smk.output.pdf)
