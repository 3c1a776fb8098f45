"""What the workflow's rule files ask at parse time: the designs, their file names and the rules' sections.

Pure functions of the config and of Snakemake's rules, with no plotting, rendering or FE library behind
them: every Snakemake run parses the workflow (a dry run, a cluster job's own Snakemake), and the stage
modules that draw and render (:mod:`kirigami.pipeline.inflation`, :mod:`kirigami.pipeline.render`) take
about 2 s to import.

* ``inflation.smk``: :func:`inflation_designs` (every design and its kind), :func:`shape_files` (the names
  of a design's shapes, :func:`pressure_label`), :func:`check_settings` (the section against the load
  path, each error naming its key);
* ``render.smk``, ``export.smk``: :func:`shape_names` (the design folders some rule writes a shape into)
  and :func:`rule_sections` (per rule, its outputs and the config sections it reads, for provenance.json).
"""

from __future__ import annotations

import math
import re

from snakemake.io import regex_from_filepattern

from kirigami.units import KPA


class InflationConfigError(ValueError):
    """An ``inflation`` section that does not fit the load path; the message names the key."""


def inflation_designs(config: dict) -> dict[str, dict]:
    """Every design of the study with its kind (:data:`kirigami.design.inflation.KINDS`), cells around and target:
    ``designs`` (axisymmetric, path), ``balloons.cases`` (balloon), ``removal.squash`` (squash) and
    ``removal.calabash`` (strips)."""
    out = {}
    for name, spec in config["designs"].items():
        if isinstance(spec, dict) and spec.get("kind") in ("axisymmetric", "path"):
            out[name] = {"kind": spec["kind"], "n_phi": int(spec["n_phi"]), "target": spec["target"]}
    for name in config.get("balloons", {}).get("cases", {}):
        out[name] = {"kind": "balloon", "n_phi": int(config["ring"]["n_cells"]), "target": None}
    for name, kind in (("squash", "squash"), ("calabash", "strips")):
        spec = config.get("removal", {}).get(name)
        if isinstance(spec, dict) and "n_phi" in spec:
            out[name] = {"kind": kind, "n_phi": int(spec["n_phi"]), "target": spec.get("target")}
    return out


def recorded_fractions(config: dict) -> list[float]:
    """The fractions of ``Pbar`` the load-path tables record (``load.path_fractions`` and 1), ascending."""
    return sorted({float(f) for f in config["load"].get("path_fractions", [1.0])} | {1.0})


def pressure_label(P_kPa: float) -> str:
    """The pressure in a file name: kPa with two decimals (``6.40``, ``20.00``), 10 Pa apart at the least."""
    return f"{float(P_kPa):.2f}"


def shape_files(config: dict, name: str) -> list[str]:
    """``shape_P<kPa>.vtp`` of design ``name`` at each recorded pressure, ``P = f Pbar / R``."""
    spec = inflation_designs(config)[name]
    R = spec["n_phi"] * config["geometry"]["L_mm"] / (2 * math.pi)
    Pbar = config["load"]["Pbar_N_per_mm"]
    return [f"shape_P{pressure_label(f * Pbar / R / KPA)}.vtp" for f in recorded_fractions(config)]


def check_settings(config: dict) -> None:
    """The ``inflation`` section against the load path: figure fractions recorded (or 0), file names distinct."""
    section = config["inflation"]
    allowed = [0.0, *recorded_fractions(config)]
    bad = [f for f in section["figure_fractions"] if not any(abs(a - f) <= 1e-9 for a in allowed)]
    if bad:
        raise InflationConfigError(f"inflation.figure_fractions = {bad}: each must be 0 (deflated) or a recorded "
                                   f"fraction of load.path_fractions (allowed: {allowed})")
    for name in inflation_designs(config):
        files = shape_files(config, name)
        if len(set(files)) != len(files):
            raise InflationConfigError(f"load.path_fractions: two recorded pressures of design {name} share a "
                                       f"file name at 10 Pa resolution ({files}); space them further apart")


def shape_names(rules, designs_dir: str) -> list[str]:
    """Names ``<name>`` of the rules' literal outputs ``<designs_dir>/<name>/shape.vtp`` (the render rule's designs)."""
    pat = re.compile(re.escape(designs_dir.rstrip("/")) + r"/([^/{}]+)/shape\.vtp$")
    return [m.group(1) for r in rules for o in r.output if (m := pat.match(str(o)))]


def rule_sections(rules, config) -> dict:
    """For provenance.json, per rule (Snakemake's ``workflow.rules``): its output patterns, their regexes and
    the config sections its params hold (``section(...)`` dicts; a change in them reruns the rule)."""
    out = {}
    for r in rules:
        if r.name in ("all", "provenance"):
            continue
        sections = set()
        for value in r.params:
            if isinstance(value, dict) and value and set(value) <= set(config):
                sections |= set(value)
        out[r.name] = {"outputs": [str(o) for o in r.output],
                       "output_regex": [regex_from_filepattern(str(o)) for o in r.output],
                       "config_sections": sorted(sections)}
    return out
