"""The study's configuration: schema validation plus the cross-field checks.

The JSON schema (``kirigami/data/config.schema.yaml``, linked as ``workflow/schemas/config.schema.yaml``;
read by inputs/schema.py) fixes every field's type and range and refuses unknown keys; :func:`check_config` adds what a schema cannot say
(every cell the config names geometrically feasible, inputs/feasibility.py; the coating thicker than
the sheet, ordered bounds, valid target files).  Each error names the config key the user wrote and
what is allowed.  Both run before any compute, from the Snakefile and from the command line.
"""

from __future__ import annotations

import math

from pathlib import Path
from typing import Any

import yaml

from kirigami.inputs.feasibility import check_cells_feasible
from kirigami.inputs.packaged import packaged_target
from kirigami.inputs.schema import ROOT, SCHEMA_PATH, ConfigError, allowed, load_schema, validate_schema
from kirigami.inputs.targets import TargetError, load_target

__all__ = ["ROOT", "SCHEMA_PATH", "ConfigError", "allowed", "load_schema", "validate_schema", "check_config",
           "validate", "load", "design_names", "resolve_path", "point_tag", "as_plain"]


def _check_tag(value: float, key: str, fmt: str = ".3f") -> str:
    """A sweep value becomes a file name (``H0.500``) and is read back from it: it must survive the round
    trip, or the point solved would not be the point asked for.  Returns the tag."""
    tag = format(value, fmt)
    if abs(float(tag) - value) > 1e-12 * max(1.0, abs(value)):
        raise ConfigError(f"config field '{key}' = {value!r}: the sweep names its files by the value written "
                          f"'{tag}' and would solve {float(tag):g} instead; allowed: values with at most "
                          f"{'3 decimals' if fmt == '.3f' else '6 significant digits'}")
    return tag


def _check_tags(values, key: str, fmt: str = ".3f") -> None:
    """Every value of the list ``key`` survives its file name (:func:`_check_tag`), and no two share one."""
    seen: dict[str, int] = {}
    for k, v in enumerate(values):
        tag = _check_tag(v, f"{key}[{k}]", fmt)
        if tag in seen:
            raise ConfigError(f"config field '{key}[{k}]' = {v!r} has the same file name '{tag}' as "
                              f"{key}[{seen[tag]}]; allowed: distinct values")
        seen[tag] = k


def design_names(cfg: dict) -> list[str]:
    """Every key of ``designs`` that is a design (all but ``optimisers`` and ``resolution``)."""
    return [k for k, v in cfg["designs"].items() if k not in ("optimisers", "resolution") and isinstance(v, dict)]


def resolve_path(path: str | Path) -> Path:
    """A config path (relative to the project): as given if it exists from here, else under :data:`ROOT`,
    else (a ``resources/targets/`` path, with the package installed elsewhere) the shipped copy."""
    p = Path(path)
    if p.is_absolute() or p.exists():
        return p
    if (ROOT / p).exists():
        return ROOT / p
    return packaged_target(p) or p


def _check_designs(cfg: dict) -> None:
    designs, n_ring = cfg["designs"], cfg["ring"]["n_cells"]
    names = design_names(cfg)
    for name in names:
        spec = designs[name]
        kind = spec.get("kind")
        if kind == "path" and spec.get("n_phi") != n_ring:
            raise ConfigError(f"config field 'designs.{name}.n_phi' = {spec.get('n_phi')}: a path design bends with "
                              f"the ring table of ring.n_cells = {n_ring} cells; allowed: {n_ring}")
        if "target" in spec and kind in ("axisymmetric", "path"):
            path = resolve_path(spec["target"])
            if not path.is_file():
                raise ConfigError(f"config field 'designs.{name}.target' = {spec['target']!r}: no such file "
                                  f"(looked in {' and '.join(sorted({str(Path.cwd()), str(ROOT)}))}); allowed: an existing CSV target")
            try:
                load_target(path, kind)
            except TargetError as e:
                want = "an 'r,z' profile" if kind == "axisymmetric" else "an 'x,z' path"
                raise ConfigError(f"config field 'designs.{name}.target': {e}; allowed: {want} CSV "
                                  "(kirigami.inputs.targets)") from None
    for name, spec in (cfg.get("removal") or {}).items():  # the removal designs' own targets (read by pipeline/removal.py)
        if isinstance(spec, dict) and isinstance(spec.get("target"), str) and not resolve_path(spec["target"]).is_file():
            raise ConfigError(f"config field 'removal.{name}.target' = {spec['target']!r}: no such file; "
                              "allowed: an existing CSV target")
    res = designs.get("resolution")
    if isinstance(res, dict) and "design" in res:
        axi = [n for n in names if designs[n].get("kind") == "axisymmetric"]
        if res["design"] not in axi:
            raise ConfigError(f"config field 'designs.resolution.design' = {res['design']!r}: the resolution study "
                              f"rescales an axisymmetric design's target; allowed: one of {', '.join(axi) or '(none)'}")


def _check_grid_points(cfg: dict) -> None:
    """Sweep values that survive their file names; the field cells on the grid."""
    grid = cfg["cell_grid"]
    _check_tags(grid["H_over_L"], "cell_grid.H_over_L")
    _check_tags(grid["delta1_over_L"], "cell_grid.delta1_over_L")
    for k, (H, d) in enumerate(grid["fields_for"]):
        if H not in grid["H_over_L"] or d not in grid["delta1_over_L"]:
            raise ConfigError(f"config field 'cell_grid.fields_for[{k}]' = [{H}, {d}] is not a point of the grid; "
                              "allowed: [H/L, delta1/L] with H/L in cell_grid.H_over_L and delta1/L in "
                              "cell_grid.delta1_over_L")
    ks = cfg["k_sensitivity"]
    _check_tags(ks["factors"], "k_sensitivity.factors", "g")
    for k, (H, d) in enumerate(ks["cells"]):
        _check_tag(H, f"k_sensitivity.cells[{k}][0]")
        _check_tag(d, f"k_sensitivity.cells[{k}][1]")
    cal = cfg["calibration"]
    _check_tag(cal["H_over_L"], "calibration.H_over_L")
    _check_tag(cal["delta1_over_L"], "calibration.delta1_over_L")
    ring = cfg["ring"]
    _check_tags(ring["delta1_over_L"], "ring.delta1_over_L")
    if ring["field_for"] not in ring["delta1_over_L"]:
        raise ConfigError(f"config field 'ring.field_for' = {ring['field_for']} is not one of ring.delta1_over_L; "
                          f"allowed: one of {', '.join(map(str, ring['delta1_over_L']))}")


def _check_ordered(cfg: dict) -> None:
    """The coating thicker than the sheet, ordered calibration bounds, a reachable worked strip example."""
    t_e, t_p = cfg["elastomer"]["thickness_mm"], cfg["plastic"]["thickness_mm"]
    if t_e <= t_p:
        raise ConfigError(f"config field 'elastomer.thickness_mm' = {t_e} must exceed plastic.thickness_mm = {t_p} "
                          f"(the coating embeds the sheet); allowed: a number in ({t_p}, 100]")
    lo, hi = cfg["calibration"]["k_factor_bounds"]
    if not lo < hi:
        raise ConfigError(f"config field 'calibration.k_factor_bounds' = [{lo}, {hi}]: the low bound must be below "
                          "the high one; allowed: [low, high] with 0 < low < high")
    ex = cfg["strip"]["worked_example"]
    if not ex["eps_phi"] < ex["eps_tot"] <= ex["eps_phi_e"]:
        raise ConfigError(f"config field 'strip.worked_example.eps_tot' = {ex['eps_tot']}: a strip removed from a "
                          f"cell of strip.worked_example.eps_phi = {ex['eps_phi']} with bare strips of "
                          f"strip.worked_example.eps_phi_e = {ex['eps_phi_e']} reaches only that range (Eq. 8); "
                          f"allowed: a number in ({ex['eps_phi']}, {ex['eps_phi_e']}]")


def _check_two_shape(cfg: dict) -> None:
    """The two-shape design: P_A < P_B, both inside the load path the sweeps record
    (``load.path_fractions`` of ``Pbar``, at the design's ``R``), both targets valid profiles."""
    spec = cfg.get("two_shape")
    if not spec or not spec.get("enabled", False):
        return
    P_A, P_B = spec["pressure_A_kPa"], spec["pressure_B_kPa"]
    if not P_A < P_B:
        raise ConfigError(f"config field 'two_shape.pressure_A_kPa' = {P_A} must be below two_shape.pressure_B_kPa "
                          f"= {P_B}; allowed: 0 < pressure_A_kPa < pressure_B_kPa")
    R = spec["n_phi"] * cfg["geometry"]["L_mm"] / (2 * math.pi)
    fr = cfg["load"].get("path_fractions", [1.0])
    lo, hi = 1e3 * min(fr) * cfg["load"]["Pbar_N_per_mm"] / R, 1e3 * cfg["load"]["Pbar_N_per_mm"] / R
    for k, P in (("A", P_A), ("B", P_B)):
        if not lo * (1 - 1e-9) <= P <= hi * (1 + 1e-9):
            raise ConfigError(f"config field 'two_shape.pressure_{k}_kPa' = {P}: with n_phi = {spec['n_phi']} "
                              f"(R = {R:.2f} mm) the load path is recorded from {lo:.4g} to {hi:.4g} kPa "
                              "(load.path_fractions of load.Pbar_N_per_mm); allowed: a pressure in that range")
        path = resolve_path(spec[f"target_{k}"])
        if not path.is_file():
            raise ConfigError(f"config field 'two_shape.target_{k}' = {spec[f'target_{k}']!r}: no such file; "
                              "allowed: an existing 'r,z' profile CSV")
        try:
            load_target(path, "axisymmetric")
        except TargetError as e:
            raise ConfigError(f"config field 'two_shape.target_{k}': {e}; allowed: an 'r,z' profile CSV") from None


def check_config(cfg: dict) -> None:
    """Cross-field checks the schema cannot express; raises :class:`ConfigError` naming the config key(s).

    Every grid point, reference cell and ring geometrically feasible (inputs/feasibility.py); sweep
    values that survive their file names; the coating thicker than the sheet; ordered bounds; the
    worked example of the strip model solvable; every design's target a valid file of its kind, a
    path design on the ring's cell count, the resolution study on an axisymmetric design.
    """
    _check_ordered(cfg)
    _check_grid_points(cfg)
    check_cells_feasible(cfg)
    _check_designs(cfg)
    _check_two_shape(cfg)


def validate(cfg: dict) -> dict:
    """Schema then cross-field checks; returns ``cfg`` unchanged when valid."""
    validate_schema(cfg)
    check_config(cfg)
    return cfg


def load(path: str | Path) -> dict:
    """Read and validate a YAML config file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {path} does not exist")
    try:
        with open(path) as f:
            cfg = yaml.safe_load(f)
    except yaml.YAMLError as e:
        raise ConfigError(f"config file {path} is not valid YAML: {e}") from None
    if not isinstance(cfg, dict):
        raise ConfigError(f"config file {path} must hold a mapping of fields")
    return validate(cfg)


def point_tag(H_over_L: float, d1_over_L: float) -> str:
    """The file-name tag of a grid point, e.g. ``H0.500_d0.020``."""
    return f"H{H_over_L:.3f}_d{d1_over_L:.3f}"


def as_plain(obj: Any) -> Any:
    """A JSON-friendly copy (Snakemake hands configs as nested dict-likes)."""
    if isinstance(obj, dict):
        return {k: as_plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [as_plain(v) for v in obj]
    return obj
