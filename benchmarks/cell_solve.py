"""Wall time of one cell solve at the default mesh: median of repeats, with its DOFs and Newton iterations."""

import statistics
import sys

from kirigami import cell

from .common import default_config, record, timed


def main(H_over_L: float = 1.0, d1_over_L: float = 0.10, repeats: int = 3) -> dict:
    cfg = default_config()
    sm = cell.build_mesh(cfg, H_over_L, d1_over_L)
    times, rec = [], None
    for _ in range(repeats):
        t, rec = timed(cell.solve_cell, cfg, H_over_L, d1_over_L, sheet_mesh=sm)
        times.append(t)
    out = {
        "cell_solve_median_s": statistics.median(times),
        "cell_solve_cell": [H_over_L, d1_over_L],
        "cell_solve_unknowns": rec["unknowns"],
        "cell_solve_newton_iterations": rec["newton_iterations"],
        "cell_solve_load_steps": rec["load_steps"],
        "cell_solve_timing": rec["timing"],
        "cell_solve_linear_solver": rec["linear_solver"],
    }
    print(f"cell solve H/L={H_over_L} delta1/L={d1_over_L}: median {out['cell_solve_median_s']:.2f} s over {repeats} "
          f"({rec['unknowns']} unknowns, {rec['newton_iterations']} Newton iterations in {rec['load_steps']} load steps, "
          f"{rec['linear_solver']}); split {rec['timing']}")
    record(out)
    return out


if __name__ == "__main__":
    main(*map(float, sys.argv[1:3]))
