r"""Did a rerun reproduce the committed results?  Tables and records compared value by value.

A value ``a`` computed now reproduces the reference value ``b`` when

.. math::  |a - b| \le a_\mathrm{tol} + r_\mathrm{tol}\,|b| ,

(``numpy.isclose``; two NaN agree).  A design is also reproduced when its values are not but every
distance of its summary to its target (:data:`DESIGN_DISTANCES`, mm) agrees within ``design_mm``:

.. math::  |d_\mathrm{computed} - d_\mathrm{committed}| \le \mathrm{design\_mm} .

The optimisers stop in flat valleys, where a change of the tables at 1e-9 moves a design's variables by
up to 1e-3 relative while its distances to the target move by less than 0.1 mm (docs/model.md
section 11): such a design is as good as the committed one, as far as the FE can tell.  The distances are
the summary's own and, for a design at two pressures, each state's and its column check's
(:func:`design_distances`).  A table of designs (:data:`DESIGN_TABLES`, one design per row) is reproduced
alike when its key columns reproduce and its distances agree within ``design_mm``
(:func:`table_distances_agree`).  On another machine the FE's round-off differs (1e-16 absolute, up to
1e-8 relative), and that is what moves the designs there.  A CSV table is compared column by column (same columns, same
rows): for every numeric column the largest absolute and relative difference, for a text column
the number of cells that differ.  A column holding a relative change (:data:`RELATIVE`, ``rel_*``: ``x / x_ref -
1``) is compared as the ratio ``x / x_ref`` it was made from, ``1 + rel``: close to zero, its own relative
difference measures nothing but the tolerance of ``x`` and ``x_ref`` over its size.  A JSON record is flattened to its leaves (``a.b[2].c``) and compared
leaf by leaf.  Keys that hold timings, dates, paths, hashes or versions are left out of the comparison
(:data:`UNCOMPARED`): they are properties of the run, not of the result.  So are the solver's counts
(Newton iterations, load steps, cut-backs, factorisations): the cost of reaching a state, which a change
of the linear solver or of the path's tolerance changes while the state agrees to the Newton tolerance.

:func:`compare_table` and :func:`compare_record` return plain records; :func:`tally` groups them by
what they hold (cells, rings, designs, tables...) for the one-line verdict of ``make reproduce``.
"""

from __future__ import annotations

import io
import json
import math
import re
from dataclasses import dataclass

import numpy as np
import pandas as pd

#: a key (or CSV column) whose name matches this is a property of the run, not a result
UNCOMPARED = re.compile(r"(^|_|\.)(time|times|timing|wall|seconds|elapsed|date|commit|sha|sha256|bytes|path|paths|"
                        r"host|machine|version|versions|python|platform|log|how|newton_iterations|cutbacks|"
                        r"load_steps|factorisations|cholesky)(_|$|\.)|_s$|_s_stats$",
                        re.IGNORECASE)


#: a CSV column that holds a relative change ``x / x_ref - 1``: compared as ``1 + rel``
RELATIVE = re.compile(r"^rel_")


#: the keys of a design's ``summary.json`` that measure how far it lands from its target (mm)
DESIGN_DISTANCES = ("shape_mismatch_mm", "column_check_max_mm", "column_check_rms_mm", "fe_target_max_mm",
                    "fe_target_rms_mm", "path_check_end_error_mm", "path_check_end_error_corrected_mm")


@dataclass(frozen=True)
class Tolerance:
    """``|a - b| <= atol + rtol |b|``, and a design's distances within ``design_mm`` (mm; 0: no such tier):
    the ``reproduction`` section of the config."""

    rtol: float = 1e-6
    atol: float = 1e-9
    design_mm: float = 0.0

    def close(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Element-wise: ``a`` reproduces ``b``."""
        return np.isclose(a, b, rtol=self.rtol, atol=self.atol, equal_nan=True)


def compared(name: str) -> bool:
    """Whether a key or column called ``name`` is compared (not a timing, path, hash...)."""
    return not UNCOMPARED.search(name)


def _differences(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Largest ``|a - b|`` and largest ``|a - b| / |b|`` (0 where both agree exactly; NaN pairs agree)."""
    both_nan = np.isnan(a) & np.isnan(b)
    d = np.where(both_nan, 0.0, np.abs(a - b))
    d = np.where(np.isnan(d), np.inf, d)
    rel = np.divide(d, np.abs(b), out=np.where(d > 0, np.inf, 0.0), where=np.abs(b) > 0)
    return (float(d.max()) if d.size else 0.0), (float(rel.max()) if rel.size else 0.0)


def compare_table(computed: bytes, reference: bytes, tol: Tolerance) -> dict:
    """Column-by-column comparison of two CSV tables: ``{"ok", "rows", "columns": {name: {...}}, "faults"}``."""
    a, b = pd.read_csv(io.BytesIO(computed)), pd.read_csv(io.BytesIO(reference))
    faults = []
    if list(a.columns) != list(b.columns):
        faults.append(f"columns differ: {sorted(set(a.columns) ^ set(b.columns))}")
    if len(a) != len(b):
        faults.append(f"{len(a)} rows against {len(b)} committed")
    columns = {}
    if not faults:
        for c in a.columns:
            if not compared(str(c)):
                continue
            x, y = a[c], b[c]
            if x.dtype.kind in "fiub" and y.dtype.kind in "fiub":
                xa, ya = x.to_numpy(float), y.to_numpy(float)
                if RELATIVE.match(str(c)):
                    xa, ya = 1.0 + xa, 1.0 + ya
                d_abs, d_rel = _differences(xa, ya)
                ok = bool(tol.close(xa, ya).all())
                columns[str(c)] = {"ok": ok, "max_abs_diff": d_abs, "max_rel_diff": d_rel}
            else:
                n = sum(_text(u) != _text(v) for u, v in zip(x, y))
                columns[str(c)] = {"ok": n == 0, "cells_differing": n}
    ok = not faults and all(v["ok"] for v in columns.values())
    return {"ok": ok, "rows": int(len(a)), "columns": columns, "faults": faults}


def leaves(data, prefix: str = "") -> dict:
    """``{"a.b[2].c": value}``: the leaves of a JSON value, keys that are not compared left out."""
    out = {}
    if isinstance(data, dict):
        for k, v in data.items():
            if compared(str(k)):
                out.update(leaves(v, f"{prefix}.{k}" if prefix else str(k)))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            out.update(leaves(v, f"{prefix}[{i}]"))
    else:
        out[prefix] = data
    return out


def _text(v) -> str:
    """A table cell as text, a missing cell as the empty string (NaN never equals itself)."""
    return "" if pd.isna(v) else str(v)


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def compare_record(computed: bytes, reference: bytes, tol: Tolerance) -> dict:
    """Leaf-by-leaf comparison of two JSON records: ``{"ok", "leaves", "max_abs_diff", "max_rel_diff", "faults"}``
    (at most 20 faults are listed, each ``key: computed vs committed``)."""
    a, b = leaves(json.loads(computed)), leaves(json.loads(reference))
    faults = [f"{k}: only in the {'computed' if k in a else 'committed'} record" for k in sorted(set(a) ^ set(b))]
    d_abs = d_rel = 0.0
    for k in sorted(set(a) & set(b)):
        x, y = a[k], b[k]
        if _number(x) and _number(y):
            xa, ya = np.array([x], float), np.array([y], float)
            da, dr = _differences(xa, ya)
            d_abs, d_rel = max(d_abs, da), max(d_rel, dr)
            if not tol.close(xa, ya)[0]:
                faults.append(f"{k}: {x!r} vs {y!r}")
        elif x != y and not (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y)):
            faults.append(f"{k}: {str(x)[:60]!r} vs {str(y)[:60]!r}")
    return {"ok": not faults, "leaves": len(a), "max_abs_diff": d_abs, "max_rel_diff": d_rel,
            "faults": faults[:20], "n_faults": len(faults)}


#: what a result file holds, by its folder under results/ (the verdict counts these)
KINDS = {"cells": "cells", "rings": "rings", "strips": "strips", "supercell": "supercells",
         "k_sensitivity": "k points", "designs": "designs", "tables": "tables"}


def kind_of(relpath: str) -> tuple[str, str]:
    """``(kind, unit)`` of a result file: ``designs/jar/summary.json`` is unit ``jar`` of kind ``designs``;
    ``cells/cell_H0.500_d0.020.json`` is its own unit of kind ``cells``."""
    parts = relpath.split("/")
    kind = KINDS.get(parts[0], "other records")
    unit = parts[1] if kind == "designs" and len(parts) > 2 else relpath
    return kind, unit


#: tables whose rows are designs (one optimisation each), reproduced by their distances like a design
DESIGN_TABLES = ("tables/jar_resolution.csv",)


def design_distances(summary: dict) -> dict[str, float]:
    """The :data:`DESIGN_DISTANCES` of a design's summary (mm): its own, and for a design at several pressures
    (``states``, the two-shape balloon) each state's and its column check's, as ``states.A.column_check.<key>``."""
    out = {k: summary[k] for k in DESIGN_DISTANCES if _number(summary.get(k))}
    for name, state in (summary.get("states") or {}).items():
        for where, part in ((f"states.{name}", state), (f"states.{name}.column_check", state.get("column_check") or {})):
            out.update({f"{where}.{k}": part[k] for k in DESIGN_DISTANCES if _number(part.get(k))})
    return out


def distances_agree(computed: dict, committed: dict, tol: Tolerance) -> bool:
    """Whether a design's summaries agree in every distance (:func:`design_distances`) the committed one holds,
    ``|a - b| <= tol.design_mm`` (False when that tier is off or the committed summary holds none)."""
    a, b = design_distances(computed), design_distances(committed)
    return tol.design_mm > 0 and bool(b) and all(_number(a.get(k)) and abs(a[k] - b[k]) <= tol.design_mm for k in b)


def table_distances_agree(computed: bytes, reference: bytes, tol: Tolerance) -> bool:
    """Whether a table of designs (:data:`DESIGN_TABLES`) agrees as its designs do: :func:`compare_table`'s
    verdict, except that a ``*_mm`` column may differ by ``tol.design_mm``, an ``*_over_R`` column by
    ``tol.design_mm / R_mm``, and the optimisers' evaluation counts not at all (a cost, like Newton's); every
    other column (the rows' keys: ``n_z``, ``n_phi``, ``R_mm``...) must reproduce as it is."""
    table = compare_table(computed, reference, tol)
    if tol.design_mm <= 0 or table["faults"]:
        return False
    a, b = pd.read_csv(io.BytesIO(computed)), pd.read_csv(io.BytesIO(reference))
    for c, v in table["columns"].items():
        if v["ok"] or c == "evaluations":
            continue
        if c.endswith("_mm") and c != "R_mm":
            limit = tol.design_mm
        elif c.endswith("_over_R") and "R_mm" in b:
            limit = tol.design_mm / b["R_mm"].to_numpy(float)
        else:
            return False
        if not np.all(np.abs(a[c].to_numpy(float) - b[c].to_numpy(float)) <= limit):
            return False
    return True


#: the kinds whose units may be reproduced by their distances: designs, and the tables of designs
BY_DISTANCES = ("designs", "tables")


def tally(files: dict[str, dict], by_distances: frozenset[str] = frozenset()) -> dict[str, dict]:
    """``{kind: {"reproduced": n, "total": m, "failed": [unit, ...]}}`` (designs and tables also
    ``"by_distances"``) over the compared files: a unit (a cell, a design...) is reproduced when every one of
    its files is, or, for a design or a table of designs named in ``by_distances``, when its distances to the
    target are (:func:`distances_agree`, :func:`table_distances_agree`)."""
    units: dict[str, dict[str, bool]] = {}
    for rel, rec in files.items():
        kind, unit = kind_of(rel)
        units.setdefault(kind, {})
        units[kind][unit] = units[kind].get(unit, True) and rec["ok"]
    out = {}
    for k, v in units.items():
        by = sorted(u for u, ok in v.items() if not ok and k in BY_DISTANCES and u in by_distances)
        out[k] = {"reproduced": sum(v.values()) + len(by), "total": len(v),
                  "failed": sorted(u for u, ok in v.items() if not ok and u not in by)}
        if k in BY_DISTANCES:
            out[k]["by_distances"] = by
    return out


def verdict(counts: dict[str, dict], tol: Tolerance = Tolerance()) -> str:
    """``reproduced: 63/63 cells, 9/9 rings, 7/7 designs (2 by their distances within 0.25 mm)`` (kinds in
    the order of :data:`KINDS`)."""
    order = list(KINDS.values()) + ["other records"]
    parts = [f"{counts[k]['reproduced']}/{counts[k]['total']} {k}"
             + (f" ({len(counts[k]['by_distances'])} by their distances within {tol.design_mm:g} mm)"
                if counts[k].get("by_distances") else "") for k in order if k in counts]
    return "reproduced: " + ", ".join(parts) + " within tolerance"
