"""Design time against the target's point count (issue 22): a 200,000-point smooth profile and its 50-point version.

The target of the issue, ``r = r0 + 5 sin(z / 20)`` mm for ``z`` in [0, 150] mm, designed with 10 rows of 25
cells on the study's cell table (``r0 = 57`` mm, as ``resources/targets/bottle_scan.csv``: the issue's
``r0 = 50`` lies partly below the smallest radius 25 cells reach, ``R (1 + eps_phi_min)`` = 48.7 mm, where
the optimum is degenerate, rows held at the limit, and two designs need not agree) and the config's optimisers, timed A B A B: loading (the CSV read and its
resampling to ``targets.tolerance_mm``) and the design itself.  Before the resampling, the dense design ran
past two minutes; now the dense target is simplified once, on loading, to a few tens of points, and its design
time is that of the 50-point version (their ratio is recorded) with the same rows (the largest difference in
``H/L`` and ``delta1/L`` is recorded too).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from kirigami.design.designs import build_design
from kirigami.design.settings import DesignSpec
from kirigami.inputs.tables import load_cell_table
from kirigami.inputs.targets import load_target

from .common import ROOT, default_config, paired_ratios, record, summary, timed

ROWS, N_PHI = 10, 25
DENSE, COARSE = 200_000, 50


def sine_profile(n_points: int, r0: float = 57.0, amplitude: float = 5.0, wave: float = 20.0,
                 height: float = 150.0) -> np.ndarray:
    """``(r, z)``: ``r = r0 + amplitude sin(z / wave)`` at ``n_points`` evenly spaced ``z`` in ``[0, height]``."""
    z = np.linspace(0.0, height, n_points)
    return np.column_stack([r0 + amplitude * np.sin(z / wave), z])


def write_profile(path: Path, pts: np.ndarray) -> Path:
    """The profile as a target CSV (``r,z``, 6 decimals)."""
    path.write_text("r,z\n" + "\n".join(f"{r:.6f},{z:.6f}" for r, z in pts) + "\n")
    return path


def row_difference(a, b) -> float:
    """Largest difference of two designs' rows in ``H/L`` and ``delta1/L``."""
    ra, rb = a.rows(), b.rows()
    return float(max(np.abs(ra[c].to_numpy() - rb[c].to_numpy()).max() for c in ("H_over_L", "delta1_over_L")))


def main(repeats: int = 2) -> dict:
    cfg = default_config()
    cells = load_cell_table(ROOT / cfg["out_dir"] / "tables" / "cell_strains.csv")
    spec = DesignSpec.from_config("dense", "axisymmetric", ROWS, N_PHI, cfg)
    times = {DENSE: [], COARSE: []}
    loads = {DENSE: [], COARSE: []}
    designs, targets = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        paths = {n: write_profile(Path(tmp) / f"sine_{n}.csv", sine_profile(n)) for n in (DENSE, COARSE)}
        for _ in range(max(1, repeats)):
            for n in (DENSE, COARSE):
                t_load, targets[n] = timed(load_target, paths[n], "axisymmetric", spec.target)
                t, designs[n] = timed(build_design, spec, targets[n], cells, None)
                loads[n].append(t_load)
                times[n].append(t)
    ratio = paired_ratios(times[DENSE], times[COARSE])
    out = {"dense_target": {
        "points": {str(n): targets[n].preparation["points_read"] for n in times},
        "points_used": {str(n): targets[n].preparation["points_used"] for n in times},
        "max_deviation_mm": targets[DENSE].preparation["max_deviation_mm"],
        "design_s": {str(n): summary(v) for n, v in times.items()},
        "load_s": {str(n): summary(v) for n, v in loads.items()},
        "design_time_ratio_dense_over_coarse": ratio,
        "rows_max_difference": row_difference(designs[DENSE], designs[COARSE]),
        "how": f"r = 57 + 5 sin(z/20), z in [0, 150] mm, {ROWS} rows x {N_PHI} cells, the study's cell table and "
               "the config's optimisers; A B A B, one core"}}
    d = out["dense_target"]
    print(f"dense target: {DENSE} points -> {d['points_used'][str(DENSE)]} (max deviation "
          f"{d['max_deviation_mm']:.3g} mm), design {d['design_s'][str(DENSE)]['median']:.2f} s against "
          f"{d['design_s'][str(COARSE)]['median']:.2f} s for {COARSE} points (ratio {ratio['median']:.2f}); load "
          f"{d['load_s'][str(DENSE)]['median']:.2f} s; rows differ by at most {d['rows_max_difference']:.4f}")
    record(out)
    return out


if __name__ == "__main__":
    main()
