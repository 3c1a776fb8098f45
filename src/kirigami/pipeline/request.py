"""A user's design request, resolved before any compute: the ``kirigami design`` command and the notebook API.

:func:`resolve_request` takes what a user gives (a target file, perhaps its kind, rows, cells around,
a config, tables, optimiser and target options) and fills in the rest the way a user expects:

- the config: ``./config.yaml``, else the project's, else the study's as shipped with the package;
- the tables: the option given, else ``<out_dir>/tables/`` of the config when it exists, else the
  study's tables shipped with the package (:mod:`kirigami.inputs.packaged`);
- the kind: from the target CSV's columns (``r,z``: axisymmetric, ``x,z``: path);
- the rows and cells around: the middle of what reaches the target (:mod:`kirigami.design.sizing`).

Everything a user can get wrong is refused here with a :class:`RequestError` that names the option
and what is allowed.  :func:`staged_design` then designs into a folder atomically.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from kirigami.design.designs import Design, build_design
from kirigami.design.optimisers import METHODS
from kirigami.design.settings import DesignSpec
from kirigami.design.sizing import Sizing, suggest_sizing
from kirigami.files import log
from kirigami.inputs import config as kconfig
from kirigami.inputs.config import ROOT
from kirigami.inputs.packaged import TABLES, packaged_config, packaged_table
from kirigami.inputs.pressure_tables import (PressureError, cell_path_frame, path_table_of, recorded_pressures,
                                             ring_path_frame)
from kirigami.pipeline.design import DesignInputs, design_warnings, load_design_inputs, write_design
from kirigami.pipeline.design_figures import design_figure_files

KINDS = ("axisymmetric", "path")


class RequestError(ValueError):
    """A design request that cannot run; the message names the option and what is allowed."""


def default_config() -> Path:
    """``./config.yaml``, else the project's (a checkout), else the study's as shipped (an install)."""
    for p in (Path("config.yaml"), ROOT / "config.yaml"):
        if p.is_file():
            return p
    return packaged_config()


def table_path(given: str | Path | None, cfg: dict, kind: str) -> Path:
    """The table given, else ``<out_dir>/tables/`` of the config when it exists, else the shipped one."""
    if given:
        return Path(given)
    local = Path(cfg["out_dir"]) / "tables" / TABLES[kind]
    return local if local.is_file() else (packaged_table(kind) or local)


def existing_file(path: str | Path, what: str) -> Path:
    """``path`` as a Path, or a :class:`RequestError` naming ``what`` when there is no such file."""
    p = Path(path)
    if not p.is_file():
        raise RequestError(f"{what} {p} does not exist")
    return p


def header_names(target: Path) -> set[str]:
    """The column names of a CSV target's first line that is not a comment (lower case)."""
    with open(target, errors="replace") as f:
        header = next((line for line in f if line.strip() and not line.lstrip().startswith("#")), "")
    return {c.strip().lower() for c in header.split(",") if c.strip()}


def is_bulb_neck(target: Path) -> bool:
    """A bulb-and-neck target (``part,x,z,r``, the squash's format: :func:`~kirigami.inputs.targets.load_squash_target`)."""
    return target.suffix.lower() == ".csv" and {"part", "x", "z", "r"} <= header_names(target)


def infer_kind(target: Path) -> str:
    """``axisymmetric`` for a CSV with an ``r`` column, ``path`` for one with ``x`` (both with ``z``)."""
    if target.suffix.lower() == ".svg":
        raise RequestError(f"--kind: an SVG drawing ({target}) may be a silhouette or a centre line: pass --kind "
                           "axisymmetric or --kind path")
    names = header_names(target)
    if {"r", "z"} <= names:
        return "axisymmetric"
    if {"x", "z"} <= names:
        return "path"
    raise RequestError(f"--kind not given and target {target} has columns {','.join(sorted(names)) or 'none'}: "
                       "expected 'r,z' (axisymmetric) or 'x,z' (path); pass --kind")


def set_options(cfg: dict, methods: str | list[str] | None, target_tolerance: float | None, smooth: float | None,
                scale: float | None) -> None:
    """The optimisers (``--methods``) and the target options (``--target-tolerance``, ``--smooth``, ``--scale``)
    written into ``cfg``, checked."""
    if methods:
        chosen = [m.strip() for m in (methods.split(",") if isinstance(methods, str) else methods) if m.strip()]
        unknown = [m for m in chosen if m not in METHODS]
        if unknown or not chosen:
            raise RequestError(f"--methods {methods}: known optimisers are {', '.join(METHODS)}")
        cfg["designs"]["optimisers"]["methods"] = chosen
    targets = cfg.setdefault("targets", {})
    if target_tolerance is not None:   # given: applied whatever the point count
        targets.update(tolerance_mm=target_tolerance, exact_up_to_points=0)
    if smooth is not None:
        targets["smooth_mm"] = smooth
    if scale is not None:
        targets["scale_mm_per_unit"] = scale


@dataclass
class DesignRequest:
    """A design request with every choice made, its target and tables read once: what :func:`staged_design`
    and the notebook API run."""

    name: str
    kind: str
    target: Path
    cell: Path | None
    ring: Path | None
    cfg: dict
    rows: int
    n_phi: int
    sizing: Sizing
    spec: DesignSpec
    loaded: DesignInputs                              # the target and tables as read
    notes: list[str] = field(default_factory=list)   # the choices made for the user, in words

    def warnings(self) -> list[str]:
        """What the tables cannot reach of the target, with the sizes that would (none when all is in reach)."""
        out = design_warnings(self.spec, self.loaded)
        if out:
            s = self.sizing
            out.append(f"{s.describe(self.kind)} (e.g. --rows {s.rows} --n-phi {s.n_phi})")
        return out


def _tables(kind: str, cell: Path, ring: Path, fe_check: bool, n_phi: int | None, n_ring: int):
    """The tables a design of ``kind`` reads, checked (a path's cell table is optional: its tube radius)."""
    if kind == "axisymmetric":
        return existing_file(cell, "cell table (--cell-table)"), None
    if fe_check:
        raise RequestError("--fe-check: the FE-true loop closes axisymmetric designs (the column FE); a path design "
                           "has no column check yet")
    if n_phi is not None and n_phi != n_ring:
        raise RequestError(f"--n-phi {n_phi}: a path design uses the ring table of ring.n_cells = {n_ring} cells; "
                           f"pass --n-phi {n_ring}")
    return (cell if cell.is_file() else None), existing_file(ring, "ring table (--ring-table)")


def pressure_Pbar(pressure_kPa: float, n_phi: int, L: float) -> float:
    """``Pbar = P R`` (N/mm) of the pressure ``P`` (kPa) in a balloon of ``n_phi`` cells, ``R = n_phi L / 2 pi``."""
    return pressure_kPa * 1e-3 * n_phi * L / (2.0 * math.pi)


def _inputs_at(cfg: dict, name: str, kind: str, rows, n_phi: int, target: Path, cell, ring, pressure_kPa):
    """The spec (``Pbar`` of ``pressure_kPa`` at ``n_phi`` when given) and its target and tables, read once."""
    if pressure_kPa is not None:
        if not pressure_kPa > 0:
            raise RequestError(f"--pressure {pressure_kPa:g}: the pressure must be > 0 kPa")
        cfg["load"]["Pbar_N_per_mm"] = pressure_Pbar(pressure_kPa, n_phi, cfg["geometry"]["L_mm"])
    spec = DesignSpec.from_config(name, kind, rows, n_phi, cfg)
    try:
        return spec, load_design_inputs(spec, target, cell, ring, at_pressure=pressure_kPa is not None)
    except PressureError as e:
        P = recorded_pressures((cell_path_frame if kind == "axisymmetric" else ring_path_frame)(
            path_table_of(cell if kind == "axisymmetric" else ring)))
        R = spec.R
        raise RequestError(f"--pressure {pressure_kPa:g}: with n_phi = {n_phi} (R = {R:.2f} mm) the tables record "
                           f"{1e3 * P[0] / R:.3g} to {1e3 * P[-1] / R:.3g} kPa ({e})") from None


def resolve_request(target: str | Path, *, kind: str | None = None, rows: int | None = None, n_phi: int | None = None,
                    config: str | Path | None = None, cell_table=None, ring_table=None, name: str | None = None,
                    methods=None, target_tolerance: float | None = None, smooth: float | None = None,
                    scale: float | None = None, fe_check: bool = False, pressure_kPa: float | None = None) -> DesignRequest:
    """Every choice of a design request made and checked (see the module); nothing is optimised yet.

    ``pressure_kPa``: design at that pressure, the tables read off the load-path tables at its
    ``Pbar = P R`` (:mod:`kirigami.inputs.pressure_tables`); with ``n_phi`` chosen here, the choice and
    the tables are made consistent (``R`` depends on ``n_phi``)."""
    cfg = kconfig.load(config or default_config())
    target = existing_file(target, "target file")
    if kind is not None and kind not in KINDS:
        raise RequestError(f"--kind {kind!r}: allowed: {', '.join(KINDS)}")
    kind = kind or infer_kind(target)
    n_ring = cfg["ring"]["n_cells"]
    cell, ring = _tables(kind, table_path(cell_table, cfg, "cell"), table_path(ring_table, cfg, "ring"), fe_check,
                         n_phi, n_ring)
    set_options(cfg, methods, target_tolerance, smooth, scale)
    name = name or target.stem
    # how the target and tables are read does not depend on the counts: read them once, with a probe's spec
    # (at a given pressure the tables depend on n_phi through R: read again until the choice settles)
    probe_n = n_phi or n_ring
    probe, inputs = _inputs_at(cfg, name, kind, rows or 1, probe_n, target, cell, ring, pressure_kPa)
    sizing = suggest_sizing(inputs.target, probe.L, inputs.cells, inputs.ring, n_ring)
    for _ in range(4 if pressure_kPa is not None and n_phi is None else 0):
        if sizing.n_phi == probe_n:
            break
        probe_n = sizing.n_phi
        probe, inputs = _inputs_at(cfg, name, kind, rows or 1, probe_n, target, cell, ring, pressure_kPa)
        sizing = suggest_sizing(inputs.target, probe.L, inputs.cells, inputs.ring, n_ring)
    chosen = {"rows": rows or sizing.rows, "n_phi": n_phi or sizing.n_phi}
    missing = [f"--{k.replace('_', '-')} {chosen[k]}" for k, given in (("rows", rows), ("n_phi", n_phi)) if given is None]
    notes = [f"{sizing.describe(kind)}; using {' '.join(missing)}"] if missing else []
    if chosen["n_phi"] != probe_n:
        probe, inputs = _inputs_at(cfg, name, kind, rows or 1, chosen["n_phi"], target, cell, ring, pressure_kPa)
    if pressure_kPa is not None:
        notes.append(f"at {pressure_kPa:g} kPa: Pbar = {cfg['load']['Pbar_N_per_mm']:.5g} N/mm, the tables read "
                     f"off the load paths ({', '.join(str(v[0]) for v in inputs.tables.values())})")
    spec = DesignSpec.from_config(name, kind, chosen["rows"], chosen["n_phi"], cfg)
    spec.check()
    return DesignRequest(name, kind, target, cell, ring, cfg, chosen["rows"], chosen["n_phi"], sizing, spec, inputs,
                         notes)


@contextmanager
def staged(out: Path, name: str):
    """A hidden folder inside ``out`` to write into; its files move into ``out`` only when the block ends
    without an error: an interrupted or failed design leaves the previous outputs whole and consistent."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise RequestError(f"--out {out} exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(dir=out, prefix=f".{name}.partial."))
    try:
        yield stage
        for f in sorted(stage.iterdir()):
            os.replace(f, out / f.name)
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def save_design(request: DesignRequest, design: Design, out: Path) -> None:
    """The files of ``design`` (:func:`~kirigami.pipeline.design.write_design`: rows, summary, cut file, shape;
    and the figure) written into ``out`` atomically (:func:`staged`)."""
    name = request.name
    with staged(out, name) as stage:
        write_design(design, request.spec, request.loaded, stage, "summary.json")
        design_figure_files(name, stage / "design.csv", stage / "summary.json", stage / f"{name}.png",
                            stage / f"{name}.pdf")
    log.info("design %s: kept %s, objective %.6g mm; written to %s", name, design.best, design.objective, out)


def staged_design(request: DesignRequest, out: Path) -> Design:
    """The design of ``request`` (its target and tables as read), and its files written into ``out``
    (:func:`save_design`)."""
    t = request.loaded
    design = build_design(request.spec, t.target, t.cells, t.ring)
    save_design(request, design, out)
    return design
