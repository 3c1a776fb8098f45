"""The study's JSON schema, and its faults told in words.

The schema ships with the package (``kirigami/data/config.schema.yaml``, read through
:mod:`importlib.resources`, so an installed ``kirigami`` finds it from any folder; the workflow's
``workflow/schemas/config.schema.yaml`` is a link to it).  It fixes every config field's type and
range and refuses unknown keys; :func:`validate_schema` reports each fault with the field's dotted path, the
value's fault and what the field allows (:func:`allowed`), so a user sees the key they wrote.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import jsonschema
import yaml

ROOT = Path(__file__).resolve().parents[3]
SCHEMA_PATH = resources.files("kirigami") / "data" / "config.schema.yaml"


class ConfigError(ValueError):
    """An invalid configuration; the message names the field and what is allowed."""


def load_schema() -> dict:
    """The config schema, as a mapping."""
    return yaml.safe_load(SCHEMA_PATH.read_text())


def field_path(path) -> str:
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
            lines.append(f"config field '{field_path(path)}': {e.message}; allowed: {rule}"
                         + (f" [{desc}]" if desc else ""))
        more = f"\n  ... and {len(errors) - 10} more" if len(errors) > 10 else ""
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(lines) + more)
