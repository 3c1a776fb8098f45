"""The record of a design (its ``summary.json``), the provenance of the tables it read, and its reach.

:func:`summary` returns the record; :func:`table_record` is one table's path, digest and excluded points
(every design summary, removal ones too, records its tables so); :func:`reach_warnings` says whether the
tables can reach a target at all (:func:`kirigami.inputs.targets.check_reach`), and :func:`length_reach` the
lengths the rows of a path design can add up to.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from kirigami.design.designs import Design, path_turn_per_row
from kirigami.design.path_rows import TargetMarch, UniformRow, path_row_heights
from kirigami.design.settings import DesignSpec
from kirigami.design.turning import path_measures
from kirigami.inputs.tables import CellTable, RingTable, file_digest
from kirigami.inputs.targets import Target, check_reach


def table_record(path: str | Path, table: CellTable | RingTable | None = None) -> dict:
    """``{"path", "sha256"}`` of a table file, and its ``excluded_points`` (failed FE points) when ``table`` is given."""
    rec = {"path": str(path), "sha256": file_digest(path)}
    if table is not None:
        rec["excluded_points"] = [list(p) if isinstance(p, tuple) else p for p in table.failed_points]
    return rec


def summary(design: Design, spec: DesignSpec, target: Target, tables: dict[str, tuple]) -> dict:
    """The summary.json record of a design; ``tables``: ``{name: (path, table)}`` of the tables it read."""
    prob = design.problem
    out = {
        "name": design.name, "kind": design.kind, "n_rows": prob.n_rows, "n_phi": prob.n_phi,
        "R_mm": prob.R, "Pbar_N_per_mm": spec.Pbar_N_per_mm, "P_kPa": 1000.0 * spec.Pbar_N_per_mm / prob.R,
        "target": {"path": target.source, "sha256": file_digest(target.source),
                   ("height_mm" if design.kind == "axisymmetric" else "length_mm"): prob.target_size},
        "objectives": {k: r.objective for k, r in design.runs.items()},
        "evaluations": {k: r.evaluations for k, r in design.runs.items()},
        "iterations": {k: r.iterations for k, r in design.runs.items()},
        "wall_time_s": {k: r.wall_time_s for k, r in design.runs.items()},
        "messages": {k: r.message for k, r in design.runs.items()},
        "best": design.best, "objective": design.objective,
        "objective_terms": prob.terms(design.u),
        "optimiser_settings": spec.optimisers.as_dict(),
        "tables": {k: table_record(p, t) for k, (p, t) in tables.items()},
        "variables": "u in [0, 1]^n scaled to the bounds",
    }
    if target.preparation is not None:   # how the target was read and resampled (inputs.resample.prepare)
        out["target"]["preparation"] = target.preparation
    if design.smoothness is not None:
        out["turning" if design.kind == "path" else "smoothness"] = design.smoothness
    if design.kind == "axisymmetric":
        out["shape_mismatch_mm"] = prob.shape_mismatch(design.u)
        (h0, h1), (d0, d1) = prob.cells.bounds
        out["bounds"] = {"H_over_L": [h0, h1], "delta1_over_L": [d0, d1]}
    else:
        out["bounds"] = {"beta_rad": [-prob.beta_max, prob.beta_max]}
        out["row_variable"] = (f"s = 2u - 1: |s| <= {prob.straight_span:g} a uniform straight row (delta1 from the "
                               "softest at s = 0 to the stiff value), beyond it a ring turning by "
                               "sign(s) dtheta_max (|s| - c)/(1 - c)")
        out["dtheta_max_rad"] = prob.beta_max
        measures = path_measures(prob, design.u)
        out["max_turn_on_straight_parts_rad"] = measures["max_turn_on_straight_parts_rad"]
        out["tip_direction_error_rad"] = measures["tip_direction_error_rad"]
        out["path_measures"] = measures
        out["reach"] = length_reach(target, prob.n_rows, prob.ring, prob.cells, prob.L)
        out["target"]["max_curvature_per_mm"] = target.max_curvature()
        out["target"]["max_turn_per_row_rad"] = path_turn_per_row(target, prob)
        out["ring_H_over_L"] = prob.ring.H_over_L
        out["stiff_delta1_over_L"] = spec.ring.stiff_delta1_over_L
    return out


def reach_warnings(spec: DesignSpec, target: Target, cells: CellTable | None, ring: RingTable | None) -> list[str]:
    """Can the tables reach ``target`` at all (:func:`~kirigami.inputs.targets.check_reach`)?  Warnings, or a refusal.

    Axisymmetric: radii ``R (1 + eps_phi)`` over the converged cell table and heights
    ``rows x H (1 + eps_z)``; path: lengths ``rows x H_ring (1 + eps_z)`` over the converged ring
    table.  Raises :class:`~kirigami.inputs.targets.TargetError` for a target entirely out of reach.
    """
    L, rows = spec.L, spec.n_rows
    if spec.kind == "axisymmetric":
        ok = cells.converged
        R = spec.n_phi * L / (2 * np.pi)
        ep = cells.eps_phi[ok]
        h = (cells.H_over_L[:, None] * L * (1 + cells.eps_z))[ok]
        return check_reach(target, radius=(R * (1 + ep.min()), R * (1 + ep.max())),
                           size=(rows * h.min(), rows * h.max()), R=R, L=L)
    reach = length_reach(target, rows, ring, cells, L)
    fit = reach["rows_that_fit"]
    hint = (f" (n_z in [{fit[0]}, {fit[1]}] rows reach it)" if fit else
            " (no row count reaches it: a row is {:.4g} to {:.4g} mm)".format(*reach["row_height_range_mm"]))
    warnings = check_reach(target, size=tuple(reach["length_range_mm"]), size_hint=hint)
    along = reach.get("along_target")
    if not warnings and along is not None and not along["within"]:
        fit = along["rows_that_fit"]
        warnings.append(
            f"target file {target.source}: laid along the target, where its curves set the bending rows' heights, "
            f"{rows} rows reach {along['length_range_mm'][0]:.4g} to {along['length_range_mm'][1]:.4g} mm, not its "
            f"length {target.length:.4g} mm; the design will trade the length against the shape (size term of the "
            "objective, the tip's direction): " + (f"n_z in [{fit[0]}, {fit[1]}] rows fit it" if fit else
                                                   "no row count fits it: scale the target"))
    return warnings


def length_reach(target: Target, n_rows: int, ring: RingTable, cells: CellTable | None, L: float) -> dict:
    """The lengths ``n_rows`` rows of a path design can add up to (all straight-stiff to all straight-softest,
    :func:`~kirigami.design.path_rows.path_row_heights`), whether the target's length is inside, and the row
    counts whose range holds it.  With a cell table also ``along_target``: the arc length the rows reach laid
    along the target (:class:`~kirigami.design.path_rows.TargetMarch`: a curve sets its rings' heights, only
    the straight rows are free), and the row counts that end at the target's end that way."""
    h_lo, h_hi = path_row_heights(ring, cells, L)
    n_lo, n_hi = math.ceil(target.length / h_hi - 1e-12), math.floor(target.length / h_lo + 1e-12)
    out = {"length_range_mm": [n_rows * h_lo, n_rows * h_hi], "row_height_range_mm": [h_lo, h_hi],
           "target_length_mm": target.length, "within": bool(n_rows * h_lo <= target.length <= n_rows * h_hi),
           "rows_that_fit": [n_lo, n_hi] if n_lo <= n_hi else None}
    if cells is not None:
        H = ring.H_over_L * L
        lo, hi = TargetMarch(target.points, H, ring, UniformRow.of(cells, ring)).reach(max(n_rows, n_hi + 1))
        fit = np.flatnonzero((lo <= target.length + 1e-9) & (hi >= target.length - 1e-9)) + 1
        out["along_target"] = {"length_range_mm": [float(lo[n_rows - 1]), float(hi[n_rows - 1])],
                               "within": bool(lo[n_rows - 1] <= target.length + 1e-9 <= hi[n_rows - 1] + 2e-9),
                               "rows_that_fit": [int(fit.min()), int(fit.max())] if fit.size else None}
    return out
