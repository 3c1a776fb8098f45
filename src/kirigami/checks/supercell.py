r"""The supercell FE of strip removal (Fig. S15) against Eq. 8, the design's estimate.

One line per ``(H/L, delta1/L)`` of the supercell records of :mod:`kirigami.models.supercell`:

.. math::

    \varepsilon_\mathrm{tot} = \frac{(L - w_e)\,\varepsilon_\varphi + w_e\,\varepsilon_\varphi^e(\varepsilon_z)}{L},

``eps_phi``, ``eps_z`` of the intact cell's FE, ``eps_phi_e`` Eq. 7 at ``P = Pbar/R`` (:func:`strip_hoop`),
beside the FE ``eps_phi``, ``eps_z`` of the cases ``cell`` (S15a) and ``pair`` (S15b).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from kirigami.models.strip_removal import StripHoop, eps_total, strip_hoop

STRIP_CASES = ("cell", "pair")


def _by_point(records: list[dict]) -> dict[tuple[float, float], dict[str, dict]]:
    """The records grouped by ``(H/L, delta1/L)`` (rounded to 1e-6), then by case."""
    by: dict[tuple[float, float], dict[str, dict]] = {}
    for r in records:
        by.setdefault((round(r["H_over_L"], 6), round(r["delta1_over_L"], 6)), {})[r["case"]] = r
    return by


def _line(H: float, d: float, cases: dict[str, dict], hoop: StripHoop, L: float) -> dict:
    """The table line of one point: intact strains, Eq. 8 and, per strip case, FE strains and Eq. 8's error."""
    it = cases.get("intact", {})
    ok = bool(it.get("converged"))
    w_e = next(iter(cases.values()))["w_e_mm"]
    line = {"H_over_L": H, "delta1_over_L": d, "w_e_mm": w_e, "strip_width_pair_mm": 2 * w_e,
            "eps_phi_intact": it.get("eps_phi"), "eps_z_intact": it.get("eps_z")}
    if ok:
        e_e = float(hoop(it["eps_z"]))
        line["eps_phi_e"] = e_e
        line["eps_tot_eq8"] = float(eps_total(it["eps_phi"], e_e, w_e, L))
    for c in STRIP_CASES:
        rc = cases.get(c, {})
        line[f"eps_phi_{c}"] = rc.get("eps_phi")
        line[f"eps_z_{c}"] = rc.get("eps_z")
        line[f"converged_{c}"] = bool(rc.get("converged"))
        line[f"void_area_{c}_mm2"] = rc.get("void_area_mm2")
        if ok and rc.get("converged"):
            line[f"eps_tot_eq8_own_eps_z_{c}"] = float(eps_total(it["eps_phi"], float(hoop(rc["eps_z"])), w_e, L))
            line[f"rel_error_eq8_{c}"] = (line["eps_tot_eq8"] - rc["eps_phi"]) / rc["eps_phi"]
    line["converged_intact"] = ok
    return line


def compare(records: list[dict], cfg: dict) -> pd.DataFrame:
    """One line per ``(H/L, delta1/L)``: FE of the three cases against Eq. 8 (the design's estimate).

    ``eps_tot_eq8`` uses the intact cell's ``eps_phi`` and ``eps_phi_e`` at its ``eps_z`` (what the
    design does); ``eps_tot_eq8_own_eps_z`` the same with ``eps_phi_e`` at the supercell's own FE ``eps_z``.
    """
    L = cfg["geometry"]["L_mm"]
    hoop = strip_hoop(cfg, cfg["removal"]["n_phi"] * L / (2 * np.pi))
    return pd.DataFrame([_line(H, d, cases, hoop, L) for (H, d), cases in sorted(_by_point(records).items())])
