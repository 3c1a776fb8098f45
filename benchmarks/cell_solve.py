"""One cell solve at the default mesh: median wall time, and one Newton step against its factorisation.

The step's cost is the whole Newton time less the one symbolic analysis,
over the iterations: tangent assembly, the factorisation, the triangular
solves, the line search's trial gradient (which the next iteration reuses) and
the gradient that opens the load step.  The floor is the mean numerical
factorisation of the same run's tangents.

Each repeat is one solve, and its step and its factorisations interleave within it, so the ratio is
paired per solve: ``newton_step_over_factorisation_stats`` is the median, min and max over the repeats
of each solve's own ratio (:func:`benchmarks.common.paired_ratios`).
"""

import statistics
import sys

from kirigami.models import cell

from .common import default_config, paired_ratios, record, summary, timed


def step_split(rec: dict) -> dict:
    """Per Newton iteration: seconds in each part, and the step over one factorisation."""
    t, lin, its = rec["timing"], rec["timing"]["linear"], rec["newton_iterations"]
    newton_s = t["assemble_s"] + t["solve_s"] + t["line_search_s"] - lin["analyse_s"]
    factor = lin["factor_s"] / lin["factorisations"]
    return {
        "newton_step_s": newton_s / its,
        "factorisation_s": factor,
        "newton_step_over_factorisation": newton_s / its / factor,
        "step_split_s": {"assembly (gradients at step starts, tangents)": t["assemble_s"] / its,
                         "factorisation": factor, "triangular solves": lin["triangular_s"] / its,
                         "line search (trial gradient)": t["line_search_s"] / its},
        "analysis_s": lin["analyse_s"],
    }


def main(H_over_L: float = 1.0, d1_over_L: float = 0.10, repeats: int = 5) -> dict:
    cfg = default_config()
    sm = cell.build_mesh(cfg, H_over_L, d1_over_L)
    times, recs = [], []
    for _ in range(repeats):
        t, rec = timed(cell.solve_cell, cfg, H_over_L, d1_over_L, sheet_mesh=sm)
        times.append(t)
        recs.append(rec)
    rec = recs[times.index(statistics.median(times))] if repeats % 2 else recs[-1]
    split = step_split(rec)
    splits = [step_split(r) for r in recs]
    step_s, factor_s = [x["newton_step_s"] for x in splits], [x["factorisation_s"] for x in splits]
    ratio = paired_ratios(step_s, factor_s)
    out = {
        "cell_solve_median_s": statistics.median(times),
        "cell_solve_s": summary(times),
        "cell_solve_times_s": times,
        "cell_solve_cell": [H_over_L, d1_over_L],
        "cell_solve_unknowns": rec["unknowns"],
        "cell_solve_newton_iterations": rec["newton_iterations"],
        "cell_solve_load_steps": rec["load_steps"],
        "cell_solve_setup_s": rec["setup_s"],
        "cell_solve_timing": rec["timing"],
        "cell_solve_linear_solver": rec["linear_solver"],
        "newton_step_over_factorisation": ratio["median"],
        "newton_step_over_factorisation_stats": ratio,
        "newton_step_s": summary(step_s),
        "factorisation_s": summary(factor_s),
        "newton_step": {k: v for k, v in split.items() if k != "newton_step_over_factorisation"},
        "newton_step_how": "newton_step (its split) is the median solve's; the *_stats and *_s figures are over "
                           "the repeats, the ratio paired per solve",
    }
    print(f"cell solve H/L={H_over_L} delta1/L={d1_over_L}: median {out['cell_solve_median_s']:.2f} s over {repeats} "
          f"({rec['unknowns']} unknowns, {rec['newton_iterations']} Newton iterations in {rec['load_steps']} load steps, "
          f"{rec['linear_solver']}; setup {rec['setup_s']:.2f} s, symbolic analysis {split['analysis_s']:.2f} s)")
    print(f"one Newton step {split['newton_step_s'] * 1e3:.0f} ms = {ratio['median']:.2f} "
          f"[{ratio['min']:.2f}, {ratio['max']:.2f}] x one factorisation ({split['factorisation_s'] * 1e3:.0f} ms), "
          f"paired per solve, n = {ratio['n']}; per step: "
          + ", ".join(f"{k} {v * 1e3:.0f} ms" for k, v in split["step_split_s"].items()))
    record(out)
    return out


if __name__ == "__main__":
    main(*map(float, sys.argv[1:3]))
