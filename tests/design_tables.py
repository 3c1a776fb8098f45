"""Test fixtures for the inverse design: small strain tables from smooth analytic functions.

These are NOT FE results and NOT the paper's numbers: they only have the
trends the FE tables have (DESIGN.md section 2, 4) so the design code can be
tested before the FE tables exist.  Cell: ``eps_z`` falls as ``delta1/L`` or
``H/L`` grow (about 0.05 .. 0.6), ``eps_phi`` grows mainly with ``H/L``
(about 0.02 .. 0.5).  Ring: ``dtheta`` falls steeply with ``d`` to 0 at the
stiff value 0.18.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

H_GRID = np.arange(0.5, 2.0001, 0.25)
D_GRID = np.round(np.arange(0.02, 0.18001, 0.02), 4)


def fixture_cell_strains(H_over_L, delta1_over_L):
    """``(eps_z, eps_phi)`` of the fixture: smooth, monotone, test-only."""
    s = (np.asarray(H_over_L) - 0.5) / 1.5
    a = (np.asarray(delta1_over_L) - 0.02) / 0.16
    eps_z = 0.05 + 0.55 * (1 - a) ** 2 * (1 - 0.5 * s)
    eps_phi = 0.02 + 0.45 * s**1.2 * (1 - 0.3 * a) + 0.03 * (1 - a)
    return eps_z, eps_phi


def fixture_ring(delta1_over_L):
    """``(eps_z, dtheta)`` of the fixture ring: dtheta 0.15 rad at d = 0.02, 0 at 0.18."""
    c = (0.18 - np.asarray(delta1_over_L)) / 0.16
    return 0.05 + 0.45 * c**1.5, 0.15 * c**2


def write_cell_table(path: Path, failed=(), noise: float = 0.0, seed: int = 0) -> Path:
    """The fixture cell table on the config grid; ``failed``: (H/L, d) points flagged not converged;
    ``noise``: every strain times ``1 + noise x`` with ``x`` uniform in ``[-1, 1]`` (a fixed pattern of ``seed``)."""
    H, D = np.meshgrid(H_GRID, D_GRID, indexing="ij")
    ez, ep = fixture_cell_strains(H, D)
    if noise:
        x = np.random.default_rng(seed).uniform(-1.0, 1.0, size=(2,) + H.shape)
        ez, ep = ez * (1 + noise * x[0]), ep * (1 + noise * x[1])
    df = pd.DataFrame({"H_over_L": H.ravel(), "delta1_over_L": D.ravel(), "eps_z": ez.ravel(),
                       "eps_phi": ep.ravel(), "converged": True, "newton_steps": 7})
    mark_failed(df, failed).to_csv(path, index=False)
    return Path(path)


def mark_failed(df: pd.DataFrame, failed) -> pd.DataFrame:
    """The table ``df`` with the points ``failed = [(H/L, delta1/L), ...]`` marked as not converged."""
    for h, d in failed:
        k = np.flatnonzero(np.isclose(df["H_over_L"], h) & np.isclose(df["delta1_over_L"], d))
        df.loc[k, "converged"] = False
        df.loc[k, ["eps_z", "eps_phi"]] = np.nan
    return df


def write_ring_table(path: Path, failed=()) -> Path:
    ez, th = fixture_ring(D_GRID)
    df = pd.DataFrame({"delta1_over_L": D_GRID, "eps_z": ez, "dtheta_rad": th, "converged": True})
    for d in failed:
        k = np.flatnonzero(np.isclose(df["delta1_over_L"], d))
        df.loc[k, "converged"] = False
        df.loc[k, ["eps_z", "dtheta_rad"]] = np.nan
    df.to_csv(path, index=False)
    return Path(path)


def fast_config() -> dict:
    """The parts of the study's config the design reads, with fast optimiser settings."""
    return {
        "geometry": {"L_mm": 12.0, "delta2_over_L": 0.03, "slit_width_mm": 0.3},
        "load": {"Pbar_N_per_mm": 0.3056},
        "ring": {"n_cells": 8, "H_over_L": 0.5, "stiff_delta1_over_L": 0.18},
        "designs": {"optimisers": {"methods": ["nelder-mead", "lbfgsb-multistart", "differential-evolution"],
                                   "seed": 3, "nelder_mead_maxiter": 3000, "lbfgsb_starts": 3,
                                   "lbfgsb_maxiter": 300, "de_maxiter": 60, "de_popsize": 8, "log_every": 100}},
    }
