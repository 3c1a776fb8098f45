"""The interface stiffness: sensitivity of the cell's strains to ``k``, and the optional fit of ``k``.

DESIGN.md section 3: the response depends on the interface law and on the
factor on ``k = 4 mu / t_f``.  The sensitivity study solves reference cells over
a range of factors for both laws; the calibration finds the factor for which
the headline cell (``H/L = 2``, ``delta1/L = 0.03``) gives the paper's
``eps_phi = 0.428``, by Brent's method on ``log k``, each evaluation a full
cell solve.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from kirigami.models import cell
from kirigami.files import write_csv, write_json

log = logging.getLogger("kirigami")


def with_interface(cfg: dict, law: str | None = None, k_factor: float | None = None) -> dict:
    """``cfg`` with the interface law and/or k factor replaced."""
    iface = dict(cfg["interface"])
    if law is not None:
        iface["law"] = law
    if k_factor is not None:
        iface["k_factor"] = float(k_factor)
    return {**cfg, "interface": iface}


def sensitivity_point(cfg: dict, H_over_L: float, d1_over_L: float, law: str, k_factor: float, mesh_path, out_json) -> dict:
    """One cell at one ``(law, k factor)``: the cell record, written atomically."""
    return cell.run_point(with_interface(cfg, law, k_factor), H_over_L, d1_over_L, mesh_path, out_json)


def sensitivity_table(records: list[dict], out_csv) -> pd.DataFrame:
    cols = ["H_over_L", "delta1_over_L", "interface_law", "k_factor", "eps_phi", "eps_z", "converged", "reason"]
    frame = pd.DataFrame([{c: r.get(c) for c in cols} for r in records])
    frame = frame.sort_values(["H_over_L", "delta1_over_L", "interface_law", "k_factor"])
    write_csv(out_csv, frame)
    return frame


def fit_k_factor(cfg: dict, mesh_path, out_json) -> dict:
    """The k factor giving the paper's ``eps_phi`` at the calibration cell (Brent on ``log10 k``)."""
    from kirigami.geometry.mesh import load_mesh

    cal = cfg["calibration"]
    sm = load_mesh(mesh_path)
    evaluations = []

    def mismatch(log_k: float) -> float:
        rec = cell.solve_cell(with_interface(cfg, k_factor=10.0**log_k), cal["H_over_L"], cal["delta1_over_L"], sheet_mesh=sm)
        if not rec["converged"]:
            raise RuntimeError(f"calibration cell did not converge at k factor {10**log_k:.4g}: {rec['reason']}")
        evaluations.append({"k_factor": 10.0**log_k, "eps_phi": rec["eps_phi"], "eps_z": rec["eps_z"]})
        log.info("calibration: k factor %.5g gives eps_phi = %.5f (target %.4f)", 10**log_k, rec["eps_phi"], cal["eps_phi"])
        return rec["eps_phi"] - cal["eps_phi"]

    lo, hi = np.log10(cal["k_factor_bounds"])
    f_lo, f_hi = mismatch(lo), mismatch(hi)
    if f_lo * f_hi > 0:
        result = {"fitted": False, "reason": f"eps_phi does not cross {cal['eps_phi']} for k factors in {cal['k_factor_bounds']}",
                  "evaluations": evaluations}
    else:
        log_k = brentq(mismatch, lo, hi, xtol=1e-3)
        result = {"fitted": True, "k_factor": 10.0**log_k, "evaluations": evaluations}
    result.update({"target": cal, "interface_law": cfg["interface"]["law"]})
    write_json(out_json, result)
    return result
