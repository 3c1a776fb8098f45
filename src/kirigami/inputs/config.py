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

from kirigami.geometry.sheet import GeometryError, check_cell

ROOT = Path(__file__).resolve().parents[3]
SCHEMA_PATH = ROOT / "workflow" / "schemas" / "config.schema.yaml"


class ConfigError(ValueError):
    """An invalid configuration; the message names the field and what is allowed."""


def load_schema() -> dict:
    with open(SCHEMA_PATH) as f:
        return yaml.safe_load(f)


def _field(path) -> str:
    """``cell_grid.H_over_L[1]``: the dotted path of a field, list positions in brackets."""
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def _resolve(schema: dict, root: dict) -> dict:
    """Follow a local ``$ref`` (``#/$defs/...``) of ``schema``, merged with its own keys."""
    while isinstance(schema, dict) and "$ref" in schema and str(schema["$ref"]).startswith("#/"):
        node = root
        for part in schema["$ref"][2:].split("/"):
            node = node[part]
        schema = {**node, **{k: v for k, v in schema.items() if k != "$ref"}}
    return schema if isinstance(schema, dict) else {}


def _num(x) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


_TYPES = {"number": "a number", "integer": "an integer", "string": "a string", "boolean": "true or false",
          "array": "a list", "object": "a mapping"}


def allowed(schema: dict, root: dict | None = None) -> str:
    """What ``schema`` allows, in words: ``a number in [0, 0.5)``, ``one of linear, gent``, ``a list of ...``."""
    root = root or {}
    s = _resolve(schema, root)
    if "enum" in s:
        return "one of " + ", ".join(_num(v) for v in s["enum"])
    t = s.get("type")
    text = _TYPES.get(t, "a value")
    if any(k in s for k in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum")):
        lo = ("(" + _num(s["exclusiveMinimum"])) if "exclusiveMinimum" in s else (
            ("[" + _num(s["minimum"])) if "minimum" in s else "(-inf")
        hi = (_num(s["exclusiveMaximum"]) + ")") if "exclusiveMaximum" in s else (
            (_num(s["maximum"]) + "]") if "maximum" in s else "inf)")
        text += f" in {lo}, {hi}"
    if "multipleOf" in s:
        text += f", a multiple of {_num(s['multipleOf'])}"
    if t == "string" and "minLength" in s:
        text = "a non-empty string" if s["minLength"] == 1 else f"{text} of at least {s['minLength']} characters"
    if t == "array":
        n_lo, n_hi = s.get("minItems"), s.get("maxItems")
        if n_lo is not None and n_lo == n_hi:
            text += f" of exactly {n_lo} items"
        elif n_lo is not None and n_hi is not None:
            text += f" of {n_lo} to {n_hi} items"
        elif n_lo is not None:
            text += f" of at least {n_lo} item" + ("s" if n_lo != 1 else "")
        elif n_hi is not None:
            text += f" of at most {n_hi} items"
        if s.get("uniqueItems"):
            text += ", no repeats"
        if isinstance(s.get("prefixItems"), list):
            text += ", [" + "; ".join(allowed(p, root) for p in s["prefixItems"]) + "]"
        elif isinstance(s.get("items"), dict):
            text += ", each " + allowed(s["items"], root)
    if t == "object" and isinstance(s.get("properties"), dict):
        text += " with keys " + ", ".join(s["properties"])
        if s.get("required"):
            text += " (required: " + ", ".join(s["required"]) + ")"
    return text


def _schema_at(root: dict, path) -> dict:
    """The (resolved) schema that governs the instance at ``path``, or ``{}``."""
    s = _resolve(root, root)
    for p in path:
        if isinstance(p, int):
            pre = s.get("prefixItems")
            s = pre[p] if isinstance(pre, list) and p < len(pre) else s.get("items", {})
        else:
            s = s.get("properties", {}).get(p, {})
        s = _resolve(s, root)
        if not s:
            return {}
    return s


def _describe(root: dict, path) -> str:
    """The description of the field at ``path`` or, for a list item, of its list."""
    path = list(path)
    while path:
        d = _schema_at(root, path).get("description", "")
        if d:
            return " ".join(str(d).split())
        if not isinstance(path[-1], int):
            break
        path = path[:-1]
    return ""


def validate_schema(cfg: dict) -> None:
    """Refuse ``cfg`` where it breaks the schema; each line names the field, the value's fault and
    what the field allows (type, range or choices), e.g.

        config field 'plastic.nu': 0.7 is greater than or equal to the maximum of 0.5;
        allowed: a number in [0, 0.5) [Poisson's ratio of the sheet]
    """
    schema = load_schema()
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(cfg), key=lambda e: [str(p) for p in e.absolute_path])
    if errors:
        lines = []
        for e in errors[:10]:
            path = list(e.absolute_path)
            field_schema = _schema_at(schema, path) or (e.schema if isinstance(e.schema, dict) else {})
            rule = allowed(field_schema, schema)
            if e.validator == "additionalProperties" and isinstance(e.schema, dict):
                rule = "the keys " + ", ".join(e.schema.get("properties", {})) + " only"
            elif e.validator == "required" and isinstance(e.schema, dict):
                rule = "a mapping with the required keys " + ", ".join(e.schema.get("required", []))
            desc = _describe(schema, path)
            lines.append(f"config field '{_field(path)}': {e.message}; allowed: {rule}"
                         + (f" [{desc}]" if desc else ""))
        more = f"\n  ... and {len(errors) - 10} more" if len(errors) > 10 else ""
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(lines) + more)


def _check_point(cfg: dict, H_over_L: float, d1_over_L: float, where: str) -> None:
    g = cfg["geometry"]
    L = g["L_mm"]
    try:
        check_cell(L, H_over_L * L, d1_over_L * L, g["delta2_over_L"] * L, g["slit_width_mm"], where=where)
    except GeometryError as e:
        raise ConfigError(f"config field '{where}': geometrically impossible cell: {e}") from None


def _check_tags(values, where: str, fmt: str = ".3f") -> None:
    """Sweep values become file names (``H0.500``) and are read back from them: each must survive the
    round trip, or the point solved would not be the point asked for."""
    seen: dict[str, int] = {}
    for k, v in enumerate(values):
        tag = format(v, fmt)
        if abs(float(tag) - v) > 1e-12 * max(1.0, abs(v)):
            raise ConfigError(f"config field '{where}[{k}]' = {v!r}: the sweep names its files by the value written "
                              f"'{tag}' and would solve {float(tag):g} instead; allowed: values with at most "
                              f"{'3 decimals' if fmt == '.3f' else '6 significant digits'}")
        if tag in seen:
            raise ConfigError(f"config field '{where}[{k}]' = {v!r} has the same file name '{tag}' as "
                              f"{where}[{seen[tag]}]; allowed: distinct values")
        seen[tag] = k


def design_names(cfg: dict) -> list[str]:
    """Every key of ``designs`` that is a design (all but ``optimisers`` and ``resolution``)."""
    return [k for k, v in cfg["designs"].items() if k not in ("optimisers", "resolution") and isinstance(v, dict)]


def resolve_path(path: str | Path) -> Path:
    """A config path (relative to the project): as given if it exists from here, else under :data:`ROOT`."""
    p = Path(path)
    return p if p.is_absolute() or p.exists() or not (ROOT / p).exists() else ROOT / p


def _check_designs(cfg: dict) -> None:
    from kirigami.inputs.targets import TargetError, load_target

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
                                  "(kirigami.targets)") from None
    for name, spec in (cfg.get("removal") or {}).items():  # the removal designs' own targets (read by removal.py)
        if isinstance(spec, dict) and isinstance(spec.get("target"), str) and not resolve_path(spec["target"]).is_file():
            raise ConfigError(f"config field 'removal.{name}.target' = {spec['target']!r}: no such file; "
                              "allowed: an existing CSV target")
    res = designs.get("resolution")
    if isinstance(res, dict) and "design" in res:
        axi = [n for n in names if designs[n].get("kind") == "axisymmetric"]
        if res["design"] not in axi:
            raise ConfigError(f"config field 'designs.resolution.design' = {res['design']!r}: the resolution study "
                              f"rescales an axisymmetric design's target; allowed: one of {', '.join(axi) or '(none)'}")


def check_config(cfg: dict) -> None:
    """Cross-field checks the schema cannot express; raises :class:`ConfigError`.

    Every grid point, reference cell and ring geometrically feasible; sweep values that survive
    their file names; the coating thicker than the sheet; ordered bounds; the worked example of
    the strip model solvable; every design's target a valid file of its kind, a path design on
    the ring's cell count, the resolution study on an axisymmetric design.
    """
    if cfg["elastomer"]["thickness_mm"] <= cfg["plastic"]["thickness_mm"]:
        raise ConfigError(
            f"config field 'elastomer.thickness_mm' = {cfg['elastomer']['thickness_mm']} must exceed "
            f"plastic.thickness_mm = {cfg['plastic']['thickness_mm']} (the coating embeds the sheet); "
            f"allowed: a number in ({cfg['plastic']['thickness_mm']}, 100]"
        )
    grid = cfg["cell_grid"]
    _check_tags(grid["H_over_L"], "cell_grid.H_over_L")
    _check_tags(grid["delta1_over_L"], "cell_grid.delta1_over_L")
    for H in grid["H_over_L"]:
        for d in grid["delta1_over_L"]:
            _check_point(cfg, H, d, f"cell_grid (H/L = {H}, delta1/L = {d})")
    for k, (H, d) in enumerate(grid["fields_for"]):
        if H not in grid["H_over_L"] or d not in grid["delta1_over_L"]:
            raise ConfigError(f"config field 'cell_grid.fields_for[{k}]' = [{H}, {d}] is not a point of the grid; "
                              "allowed: [H/L, delta1/L] with H/L in cell_grid.H_over_L and delta1/L in "
                              "cell_grid.delta1_over_L")
    ks = cfg["k_sensitivity"]
    _check_tags(ks["factors"], "k_sensitivity.factors", "g")
    for k, (H, d) in enumerate(ks["cells"]):
        _check_tags([H], f"k_sensitivity.cells[{k}]")
        _check_tags([d], f"k_sensitivity.cells[{k}]")
        _check_point(cfg, H, d, f"k_sensitivity.cells[{k}]")
    for k, (H, d) in enumerate(cfg["mesh_convergence"]["cells"]):
        _check_point(cfg, H, d, f"mesh_convergence.cells[{k}]")
    cal = cfg["calibration"]
    _check_tags([cal["H_over_L"]], "calibration.H_over_L")
    _check_tags([cal["delta1_over_L"]], "calibration.delta1_over_L")
    _check_point(cfg, cal["H_over_L"], cal["delta1_over_L"], "calibration")
    lo, hi = cal["k_factor_bounds"]
    if not lo < hi:
        raise ConfigError(f"config field 'calibration.k_factor_bounds' = [{lo}, {hi}]: the low bound must be below "
                          "the high one; allowed: [low, high] with 0 < low < high")
    ring = cfg["ring"]
    _check_tags(ring["delta1_over_L"], "ring.delta1_over_L")
    for d in list(ring["delta1_over_L"]) + [ring["stiff_delta1_over_L"]]:
        _check_point(cfg, ring["H_over_L"], d, f"ring (delta1/L = {d})")
    if ring["field_for"] not in ring["delta1_over_L"]:
        raise ConfigError(f"config field 'ring.field_for' = {ring['field_for']} is not one of ring.delta1_over_L; "
                          f"allowed: one of {', '.join(map(str, ring['delta1_over_L']))}")
    ex = cfg["strip"]["worked_example"]
    if not ex["eps_phi"] < ex["eps_tot"] <= ex["eps_phi_e"]:
        raise ConfigError(f"config field 'strip.worked_example.eps_tot' = {ex['eps_tot']}: a strip removed from a "
                          f"cell of eps_phi = {ex['eps_phi']} with bare strips of eps_phi_e = {ex['eps_phi_e']} "
                          f"reaches only that range (Eq. 8); allowed: a number in ({ex['eps_phi']}, {ex['eps_phi_e']}]")
    _check_designs(cfg)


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
