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
from scipy.optimize import brentq

from kirigami.models import cell

log = logging.getLogger("kirigami")


def fit_k_factor(cfg: dict, sheet_mesh=None) -> dict:
    """The k factor giving the paper's ``eps_phi`` at the calibration cell (Brent on ``log10 k``), on its mesh
    (made once here when ``sheet_mesh`` is None)."""
    cal = cfg["calibration"]
    if sheet_mesh is None:
        sheet_mesh = cell.build_mesh(cfg, cal["H_over_L"], cal["delta1_over_L"])
    evaluations = []

    def mismatch(log_k: float) -> float:
        rec = cell.solve_cell(cell.with_interface(cfg, k_factor=10.0**log_k), cal["H_over_L"], cal["delta1_over_L"],
                              sheet_mesh=sheet_mesh)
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
    return result
