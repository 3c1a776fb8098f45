"""Newton's chord steps (``solver.chord_rtol``) against plain Newton, paired A B A B in one process.

Three solves the study runs: the slowest cell of the sweep, ``(2.0, 0.02)``, and the ring ``delta1/L =
0.04``, both through the recorded pressures (``load.path_fractions``), and the jar's column check.  Each
pair solves the problem with ``chord_rtol = 0`` (every iteration a new tangent) and with the config's
value; the figure is the median of the pairs' time ratios, chord over plain, with its range.  It also
records the factorisations and reuses of each, and the largest relative difference between the two
answers (the strains of every recorded pressure; the column's strains per row).
"""

from __future__ import annotations

import numpy as np

from kirigami.models import cell, ring

from .column import design_column
from .common import default_config, paired_ratios, record, summary, timed


def _with_chord(cfg: dict, chord_rtol: float) -> dict:
    return {**cfg, "solver": {**cfg["solver"], "chord_rtol": chord_rtol}}


def _path_values(rec: dict) -> np.ndarray:
    return np.array([[p[k] for k in ("eps_phi", "eps_z")] for p in rec["path"]], dtype=float)


def problems(cfg: dict) -> dict:
    """name -> ``(solve(cfg) -> record, values(record) -> array)``."""
    stops = cell.path_fractions(cfg)
    sm = cell.build_mesh(cfg, 2.0, 0.02)

    def column(c):
        return design_column(c, "jar")[0]().record

    def column_values(rec):  # every row's strains at Pbar
        return np.concatenate([np.asarray(v, float).ravel() for k, v in sorted(rec["rows"].items())
                               if isinstance(v, list) and k.startswith("eps")])

    return {
        "cell (2.0, 0.02), path": (lambda c: cell.solve_cell_state(c, 2.0, 0.02, sheet_mesh=sm, stops=stops).record,
                                   _path_values),
        "ring 0.04, path": (lambda c: ring.solve_ring_state(c, 0.04, stops=stops).record, _path_values),
        "jar column": (column, column_values),
    }


def main(repeats: int = 3) -> dict:
    cfg = default_config()
    plain_cfg = _with_chord(cfg, 0.0)
    out = {}
    for name, (solve, values) in problems(cfg).items():
        t_plain, t_chord = [], []
        for _ in range(max(1, repeats)):
            t, rec_p = timed(solve, plain_cfg)
            t_plain.append(t)
            t, rec_c = timed(solve, cfg)
            t_chord.append(t)
        a, b = values(rec_c), values(rec_p)
        lin_p, lin_c = rec_p["timing"]["linear"], rec_c["timing"]["linear"]
        ratio = paired_ratios(t_chord, t_plain)
        out[name] = {
            "plain_s": summary(t_plain), "chord_s": summary(t_chord), "ratio_chord_over_plain": ratio,
            "plain_factorisations": lin_p["factorisations"], "chord_factorisations": lin_c["factorisations"],
            "chord_reuses": lin_c.get("reuses", 0),
            "plain_newton_iterations": rec_p["newton_iterations"], "chord_newton_iterations": rec_c["newton_iterations"],
            "largest_relative_difference": float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300))),
        }
        print(f"{name}: chord/plain {ratio['median']:.2f} [{ratio['min']:.2f}, {ratio['max']:.2f}] (n = {ratio['n']}; "
              f"plain {summary(t_plain)['median']:.1f} s, chord {summary(t_chord)['median']:.1f} s), factorisations "
              f"{lin_p['factorisations']} -> {lin_c['factorisations']} (+{out[name]['chord_reuses']} reuses), "
              f"answers within {out[name]['largest_relative_difference']:.1e}")
    figures = {"chord": out, "chord_solver_rtol": cfg["solver"].get("chord_rtol"),
               "chord_how": "each pair: chord_rtol = 0, then the config's; ratio of the pair's times, chord over plain"}
    record(figures)
    return figures


if __name__ == "__main__":
    main()
