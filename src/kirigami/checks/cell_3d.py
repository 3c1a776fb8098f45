"""The 3D check of the sheet model: the bonded 3D cell against the 2D two-field cell and the paper.

For each point ``(H/L, delta1/L)``: the 3D strains (:mod:`kirigami.models.cell3d`), the 2D
model's at ``k_factor = 1``, the paper's ``eps_phi`` where it gives one, and the
``k_factor`` at which the 2D model's hoop strain equals the 3D one (Brent's method on
``log10 k``, each evaluation a 2D cell solve; ``eps_phi`` falls monotonically with ``k``).
The convergence runs (more film layers, a finer in-plane mesh, twice the bulk modulus)
enter as relative changes of the strains against the base run; the second, finer mesh
(``fine``) against the first (``mesh``), with the three meshes' observed order of convergence.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from kirigami.models import cell

log = logging.getLogger("kirigami")

STRAINS = ("eps_phi", "eps_z")


def run_name(kind: str, H_over_L: float, d1_over_L: float) -> str:
    """The file stem of a 3D run: ``<kind>_H<H/L>_d<delta1/L>`` (kind ``base``, ``film``, ``mesh``, ``fine``, ``bulk``)."""
    return f"{kind}_H{H_over_L:.3f}_d{d1_over_L:.3f}"


def match_k_factor(cfg: dict, H_over_L: float, d1_over_L: float, eps_phi: float, bounds, sheet_mesh=None) -> dict:
    """The 2D ``k_factor`` in ``bounds`` whose ``eps_phi`` is the given one, and every 2D solve made for it.

    ``matched`` is false (``k_factor`` null) when ``eps_phi`` lies outside the 2D range over
    ``bounds``; ``side`` then says whether the 3D cell is stiffer (``above``: the match needs
    ``k`` past the upper bound) or softer (``below``) than the 2D model can be.
    """
    sheet_mesh = sheet_mesh or cell.build_mesh(cfg, H_over_L, d1_over_L)
    evaluations = []

    def mismatch(log_k: float) -> float:
        rec = cell.solve_cell(cell.with_interface(cfg, k_factor=10.0**log_k), H_over_L, d1_over_L, sheet_mesh=sheet_mesh)
        if not rec["converged"]:
            raise RuntimeError(f"2D cell ({H_over_L}, {d1_over_L}) did not converge at k factor {10**log_k:.4g}: "
                               f"{rec['reason']}")
        evaluations.append({"k_factor": 10.0**log_k, "eps_phi": rec["eps_phi"], "eps_z": rec["eps_z"]})
        log.info("2D (%.3f, %.3f) k factor %.5g: eps_phi = %.5f (3D %.5f)", H_over_L, d1_over_L, 10**log_k,
                 rec["eps_phi"], eps_phi)
        return rec["eps_phi"] - eps_phi

    lo, hi = np.log10(bounds)
    f_lo, f_hi = mismatch(lo), mismatch(hi)
    if f_lo * f_hi > 0:
        side = "above" if f_hi > 0 else "below"
        return {"matched": False, "k_factor": None, "side": side, "evaluations": evaluations}
    log_k = brentq(mismatch, lo, hi, xtol=2e-3)
    return {"matched": True, "k_factor": 10.0**log_k, "side": "", "evaluations": evaluations}


def run_strains(run: dict | None) -> dict:
    """A 3D run's strains: at the stated ``K`` when it converged, else at the stiffest ``K`` it reached
    (``reached``), with that ``bulk_ratio_reached``; empty without the run or any converged state."""
    if run is None:
        return {}
    if run.get("converged"):
        return {"eps_phi": run["eps_phi"], "eps_z": run["eps_z"], "gamma": run["gamma"],
                "bulk_ratio_reached": run["bulk_ratio"]}
    if run.get("reached"):
        return {**run["reached"], "bulk_ratio_reached": run["bulk_ratio_reached"]}
    return {}


def bulk_extrapolation(run: dict, key: str, above: float = 250.0) -> float | None:
    """``eps_inf`` of the least-squares fit ``eps = eps_inf + b K^-1/2`` to a converged run's bulk-ramp states
    with ``K / mu > above``: the strain's incompressible limit (the ramps' strains fall like ``K^-1/2``,
    docs/model.md section 12); None without a converged run or with fewer than three such states."""
    if not run.get("converged"):
        return None
    states = [(st["bulk_ratio"], st[key]) for st in run.get("bulk_path") or [] if st["bulk_ratio"] > above]
    if len(states) < 3:
        return None
    K, eps = np.array(states).T
    A = np.vstack([np.ones_like(K), K**-0.5]).T
    return float(np.linalg.lstsq(A, eps, rcond=None)[0][0])


def strain_at(run: dict | None, key: str, K: float) -> float | None:
    """A run's strain at ``K / mu = K``: its last state's when it reached that ``K``, else its bulk-ramp
    states' interpolated in ``ln K`` (None without a state on both sides of ``K``)."""
    got = run_strains(run)
    if key not in got:
        return None
    if np.isclose(got["bulk_ratio_reached"], K, rtol=1e-9):
        return got[key]
    path = [st for st in run.get("bulk_path") or [] if st.get(key) is not None]
    lnK = np.log([st["bulk_ratio"] for st in path])
    if not path or not lnK[0] <= np.log(K) <= lnK[-1]:
        return None
    return float(np.interp(np.log(K), lnK, [st[key] for st in path]))


def _relative(run: dict | None, base: dict, key: str, equal_K: bool = True):
    """``(run - base) / base`` of one strain at equal ``K``, the ``K`` the run reached (:func:`strain_at`), or
    None; with ``equal_K`` false the two runs' last states (the ``2 K`` run against the base)."""
    a = run_strains(run)
    if key not in a:
        return None
    b = strain_at(base, key, a["bulk_ratio_reached"]) if equal_K else run_strains(base).get(key)
    return None if b is None else (a[key] - b) / b


def mesh_limit(runs: dict, key: str, ratio: float) -> dict:
    """The three in-plane meshes of a point (``base``, ``mesh``, ``fine``, each finer by the size ``ratio``)
    at the ``K`` the finest reached: the observed order of convergence ``p`` and the strain's limit
    ``e_h->0`` by Richardson's extrapolation,

        p = ln((e_base - e_mesh) / (e_mesh - e_fine)) / ln(ratio),   e_h->0 = e_fine + (e_fine - e_mesh) / (ratio^p - 1),

    ``{}`` without the three runs or when the differences change sign (no monotone convergence).
    """
    K = run_strains(runs.get("fine")).get("bulk_ratio_reached")
    vals = [strain_at(runs.get(kind), key, K) for kind in ("base", "mesh", "fine")] if K else [None]
    if any(v is None for v in vals):
        return {}
    coarse, fine = vals[0] - vals[1], vals[1] - vals[2]
    if coarse * fine <= 0:
        return {}
    p = float(np.log(coarse / fine) / np.log(ratio))
    return {"order": p, "limit": vals[2] - fine / (ratio**p - 1.0), "bulk_ratio": K}


def point_row(point, runs: dict, two_d: dict, match: dict, paper) -> dict:
    """One line of the table: a point's 3D strains and cost, the 2D ones at ``k = 1``, the paper's, the match.

    ``runs``: the point's 3D records by kind (``base`` and any of ``film``, ``mesh``, ``fine``, ``bulk``).
    Per run kind the relative changes ``rel_<strain>_<kind>`` at equal ``K`` (``fine`` against ``mesh``,
    the others against ``base``; ``order_<strain>`` and ``<strain>_3d_hlim`` the three meshes' observed order
    and Richardson limit at the finest mesh's ``K``, :func:`mesh_limit`), the ``K / mu`` they
    are taken at (``bulk_ratio_<kind>``: the run's stated ``K``, or the stiffest it reached) and
    whether the run's last state is a stable equilibrium (``stable_<kind>``: its tangent positive
    definite); ``stable`` and ``shifted_iterations`` the base run's.
    """
    base = runs["base"]
    got = run_strains(base)
    row = {"H_over_L": point[0], "delta1_over_L": point[1], "converged": bool(base.get("converged")),
           "bulk_ratio": base.get("bulk_ratio"), "bulk_ratio_reached": got.get("bulk_ratio_reached")}
    for key in STRAINS:
        row[f"{key}_3d"] = got.get(key)
        row[f"{key}_3d_Kinf"] = bulk_extrapolation(base, key)
        row[f"{key}_2d_k1"] = two_d.get(key)
    row["gamma_3d"] = got.get("gamma")
    row["eps_phi_paper"] = paper
    row["k_factor_match"] = match.get("k_factor")
    row["k_match_side"] = match.get("side", "")
    row["stable"], row["shifted_iterations"] = base.get("stable"), base.get("shifted_iterations")
    for kind in ("film", "mesh", "fine", "bulk"):
        against = runs.get("mesh") if kind == "fine" else base
        for key in STRAINS:
            row[f"rel_{key}_{kind}"] = _relative(runs.get(kind), against, key, kind != "bulk") if against else None
        run = runs.get(kind) or {}
        row[f"bulk_ratio_{kind}"] = run_strains(run).get("bulk_ratio_reached")  # the K of its comparison
        row[f"stable_{kind}"] = run.get("stable")
    if runs.get("fine") and runs.get("mesh"):
        ratio = runs["base"]["size_factor"] / runs["mesh"]["size_factor"]
        if not np.isclose(runs["mesh"]["size_factor"] / runs["fine"]["size_factor"], ratio, rtol=0.05):
            log.warning("3D meshes %s: not refined by one ratio, no observed order", point)
        else:
            for key in STRAINS:
                limit = mesh_limit(runs, key, ratio)
                row[f"order_{key}"], row[f"{key}_3d_hlim"] = limit.get("order"), limit.get("limit")
    last = (base.get("bulk_path") or base.get("path") or [{}])[-1]
    row["max_abs_dilatation"] = last.get("max_abs_dilatation")
    row["max_lock_fraction"] = last.get("max_lock_fraction")
    row.update({"unknowns": base.get("unknowns"), "tetrahedra": base.get("tetrahedra"),
                "solve_s": base.get("solve_s"), "peak_rss_mb": base.get("peak_rss_mb"),
                "layers_film": base.get("n_film"), "size_factor": base.get("size_factor")})
    return row


def comparison_table(rows: list[dict]) -> pd.DataFrame:
    """The check's table, sorted by ``(H/L, delta1/L)``."""
    return pd.DataFrame(rows).sort_values(["H_over_L", "delta1_over_L"]).reset_index(drop=True)


def paper_value(section: dict, point) -> float | None:
    """The paper's ``eps_phi`` at ``point`` from the ``cell_3d.paper`` list, or None."""
    for H, d, eps in section["paper"]:
        if np.isclose(H, point[0]) and np.isclose(d, point[1]):
            return float(eps)
    return None
