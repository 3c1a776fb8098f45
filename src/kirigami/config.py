"""The study's configuration: schema validation plus the cross-field checks.

The JSON schema (``workflow/schemas/config.schema.yaml``) fixes every field's
type and range and refuses unknown keys; :func:`check_config` adds what a schema
cannot say (every grid point geometrically feasible, the coating thicker than
the sheet, ordered bounds).  Both run before any compute, from the Snakefile
and from the command line.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import jsonschema
import yaml

from .geometry import GeometryError, check_cell

ROOT = Path(__file__).resolve().parents[2]
SCHEMA_PATH = ROOT / "workflow" / "schemas" / "config.schema.yaml"


class ConfigError(ValueError):
    """An invalid configuration; the message names the field and what is allowed."""


def load_schema() -> dict:
    with open(SCHEMA_PATH) as f:
        return yaml.safe_load(f)


def _field(path) -> str:
    return ".".join(str(p) for p in path) or "(top level)"


def validate_schema(cfg: dict) -> None:
    """Refuse ``cfg`` where it breaks the schema, naming the field and the rule."""
    schema = load_schema()
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        lines = []
        for e in errors[:10]:
            rule = {k: e.schema[k] for k in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "enum", "type") if isinstance(e.schema, dict) and k in e.schema}
            desc = e.schema.get("description", "") if isinstance(e.schema, dict) else ""
            lines.append(f"config field '{_field(e.absolute_path)}': {e.message}" + (f" (allowed: {rule})" if rule else "") + (f" [{desc}]" if desc else ""))
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(lines))


def _check_point(cfg: dict, H_over_L: float, d1_over_L: float, where: str) -> None:
    g = cfg["geometry"]
    L = g["L_mm"]
    try:
        check_cell(L, H_over_L * L, d1_over_L * L, g["delta2_over_L"] * L, g["slit_width_mm"], where=where)
    except GeometryError as e:
        raise ConfigError(f"config field '{where}': geometrically impossible cell: {e}") from None


def check_config(cfg: dict) -> None:
    """Cross-field checks the schema cannot express; raises :class:`ConfigError`."""
    if cfg["elastomer"]["thickness_mm"] <= cfg["plastic"]["thickness_mm"]:
        raise ConfigError(
            f"config field 'elastomer.thickness_mm' = {cfg['elastomer']['thickness_mm']} must exceed "
            f"plastic.thickness_mm = {cfg['plastic']['thickness_mm']} (the coating embeds the sheet)"
        )
    grid = cfg["cell_grid"]
    for H in grid["H_over_L"]:
        for d in grid["delta1_over_L"]:
            _check_point(cfg, H, d, f"cell_grid (H/L = {H}, delta1/L = {d})")
    for k, (H, d) in enumerate(grid["fields_for"]):
        if H not in grid["H_over_L"] or d not in grid["delta1_over_L"]:
            raise ConfigError(f"config field 'cell_grid.fields_for[{k}]' = [{H}, {d}] is not a point of the grid")
    for k, (H, d) in enumerate(cfg["k_sensitivity"]["cells"]):
        _check_point(cfg, H, d, f"k_sensitivity.cells[{k}]")
    cal = cfg["calibration"]
    _check_point(cfg, cal["H_over_L"], cal["delta1_over_L"], "calibration")
    lo, hi = cal["k_factor_bounds"]
    if not lo < hi:
        raise ConfigError(f"config field 'calibration.k_factor_bounds' = [{lo}, {hi}]: the low bound must be below the high one")
    ring = cfg["ring"]
    for d in list(ring["delta1_over_L"]) + [ring["stiff_delta1_over_L"]]:
        _check_point(cfg, ring["H_over_L"], d, f"ring (delta1/L = {d})")
    if ring["field_for"] not in ring["delta1_over_L"]:
        raise ConfigError(f"config field 'ring.field_for' = {ring['field_for']} is not one of ring.delta1_over_L")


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


def cell_params_mm(cfg: dict, H_over_L: float, d1_over_L: float) -> dict[str, float]:
    """Physical sizes (mm) of the cell ``(H/L, delta1/L)``."""
    g = cfg["geometry"]
    L = g["L_mm"]
    return {"L": L, "H": H_over_L * L, "delta1": d1_over_L * L, "delta2": g["delta2_over_L"] * L, "b": g["slit_width_mm"]}


def as_plain(obj: Any) -> Any:
    """A JSON-friendly copy (Snakemake hands configs as nested dict-likes)."""
    if isinstance(obj, dict):
        return {k: as_plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [as_plain(v) for v in obj]
    return obj
