"""The record of a design (its ``summary.json``), the provenance of the tables it read, and its reach.

:func:`summary` returns the record; :func:`table_record` is one table's path, digest and excluded points
(every design summary, removal ones too, records its tables so); :func:`reach_warnings` says whether the
tables can reach a target at all (:func:`kirigami.inputs.targets.check_reach`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from kirigami.design.designs import Design, path_turn_per_row
from kirigami.design.settings import DesignSpec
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
    if design.smoothness is not None:
        out["smoothness"] = design.smoothness
    if design.kind == "axisymmetric":
        out["shape_mismatch_mm"] = prob.shape_mismatch(design.u)
        (h0, h1), (d0, d1) = prob.cells.bounds
        out["bounds"] = {"H_over_L": [h0, h1], "delta1_over_L": [d0, d1]}
    else:
        out["bounds"] = {"beta_rad": [-prob.beta_max, prob.beta_max]}
        out["dtheta_max_rad"] = prob.beta_max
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
    h = ring.H_over_L * L * (1 + ring.eps_z[ring.converged])
    return check_reach(target, size=(rows * float(np.min(h)), rows * float(np.max(h))))
