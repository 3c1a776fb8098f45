r"""A junction correction of a path design learned from its ring-column check (issue 19, step 3).

The check of a segment gives each row's FE turning less the table's, ``o^i``; their sum ``E`` is the
turning the junction adds that the design does not know of (the uniform rows' own share included: a
row without a stiff cell cannot be designed to turn).  The correction takes ``E`` off the segment's
ring rows in proportion to their turns, ``beta'^i = beta^i (1 - E / sum_ring beta)``, reads each row's
``delta1/L`` and ``eps_z`` for ``|beta'^i|`` off the ring table, and solves the corrected segment again:
the fixed point of the FE-true loop (DESIGN.md section 10), once, on the rows the junction moves.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd

from kirigami.checks.path import PathCheckSettings, check_path, check_segment, whole_path
from kirigami.design.forward import path_rows
from kirigami.inputs.tables import RingTable

log = logging.getLogger("kirigami")


def corrected_rows(rows: pd.DataFrame, seg: pd.DataFrame, ring: RingTable) -> tuple[pd.DataFrame, list[dict]]:
    """The design's path rows with the segment's ring rows redesigned for the turning the FE adds; the changes."""
    excess = float((seg.dtheta_fe_mesh_rad - seg.dtheta_table_rad).sum())
    rings = seg[seg.row == "ring"]
    beta = rings.dtheta_table_rad.to_numpy()
    new_beta = beta * (1.0 - excess / beta.sum())
    d_new, ez_new = ring.row(np.abs(new_beta))
    out = rows.copy()
    pos = out["index"].searchsorted(rings["index"].to_numpy())
    changes = [{"index": int(i), "delta1_over_L": [float(a), float(b)], "beta_rad": [float(p), float(q)]}
               for i, a, b, p, q in zip(rings["index"], rings.delta1_over_L, d_new, beta, new_beta)]
    out.loc[out.index[pos], "delta1_over_L"] = d_new
    out.loc[out.index[pos], "beta_rad"] = new_beta
    out.loc[out.index[pos], "eps_z"] = ez_new
    out["h_mm"] = out["H_mm"] * (1 + out["eps_z"])
    theta0 = float(rows["theta_rad"].iloc[0] - rows["beta_rad"].iloc[0] / 2.0)
    out["theta_rad"] = theta0 + path_rows(out["h_mm"], out["beta_rad"])[2]
    out["x_mm"] = np.cumsum(out["h_mm"] * np.sin(out["theta_rad"]))  # Eqs. 5-6 from the design's base
    out["z_mm"] = np.cumsum(out["h_mm"] * np.cos(out["theta_rad"]))
    return out, changes


def correct_junction(cfg: dict, name: str, rows: pd.DataFrame, frame: pd.DataFrame, segment: str, n_phi: int,
                     settings: PathCheckSettings, mesh: dict, ring: RingTable) -> dict:
    """The corrected segment solved again; the design's end point before and after (against the design's own)."""
    seg = frame[frame.segment == segment]
    new_rows, changes = corrected_rows(rows, seg, ring)
    span = settings.segments[name][segment]
    f_after, s_after = check_segment(cfg, name, segment, new_rows, span, n_phi, settings, mesh)
    before = whole_path(rows, frame, settings.bulk.get(name))
    out = {"segment": segment, "excess_turn_rad": float((seg.dtheta_fe_mesh_rad - seg.dtheta_table_rad).sum()),
           "rows": changes, "rows_after": new_rows, "converged": s_after["converged"], "segment_after": s_after,
           "end_design_mm": before["end_table_mm"], "end_fe_before_mm": before["end_fe_mm"],
           "end_error_before_mm": before["end_error_mm"]}
    if f_after is None:
        return out
    others = frame[frame.segment != segment].copy()
    after = whole_path(new_rows, pd.concat([others, f_after], ignore_index=True), settings.bulk.get(name))
    p = np.asarray(after["end_fe_mm"]) - np.asarray(before["end_table_mm"])
    out.update({"end_fe_after_mm": after["end_fe_mm"], "end_error_after_mm": float(np.hypot(*p)),
                "frame_after": f_after})
    log.info("junction correction of %s %s: end error %.3g mm -> %.3g mm", name, segment, out["end_error_before_mm"],
             out["end_error_after_mm"])
    return out


def check_and_correct(cfg: dict, name: str, design_csv, n_phi: int, settings: PathCheckSettings, mesh: dict,
                      ring: RingTable) -> dict:
    """:func:`~kirigami.checks.path.check_path`, then, when the whole design's end error exceeds
    ``correct_above_mm`` and ``correct`` names a segment of it, :func:`correct_junction` (its rows added to the
    table as segment ``<segment>_corrected``, its numbers as the record's ``correction``).  ``out["design"]``:
    the design's rows after the correction (its own rows when there is none)."""
    out = check_path(cfg, name, design_csv, n_phi, settings, mesh)
    rec, segment = out["record"], settings.correct.get(name)
    rec["correction"] = None
    out["design"] = out["rows"]
    err = rec["path_check_end_error_mm"]
    if segment is None or err is None or err <= settings.correct_above_mm:
        return out
    c = correct_junction(cfg, name, out["rows"], out["frame"], segment, n_phi, settings, mesh, ring)
    f_after = c.pop("frame_after", None)
    if c["converged"]:
        out["design"] = c["rows_after"]
    c.pop("rows_after")
    rec["correction"] = c
    if f_after is not None:
        f_after["segment"] = f"{segment}_corrected"
        out["frame"] = pd.concat([out["frame"], f_after], ignore_index=True)
    return out
