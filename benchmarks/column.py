"""Wall time of the jar's column solve: :func:`kirigami.models.column.solve_column` on the rows of
``results/designs/jar/design.csv``, as the study's column check runs it (its ``n_phi`` from the jar's
``summary.json``, the config's ``column`` settings).  Minutes per solve, so ``python -m benchmarks`` runs it
only when named (``column``).
"""

import json

from kirigami.checks.column import ColumnSettings, design_rows, strip_rectangles, strip_widths
from kirigami.models.column import solve_column

from .common import ROOT, default_config, record, summary, timed


def design_column(cfg: dict, name: str = "jar"):
    """``(solve, rows, n_phi)``: a zero-argument callable solving the committed design ``name``'s column as
    its column check does, the design's rows and its ``n_phi``."""
    design = ROOT / "results" / "designs" / name
    n_phi = int(json.loads((design / "summary.json").read_text())["n_phi"])
    settings = ColumnSettings.from_config(cfg["column"])
    d = design_rows(design / "design.csv", None)
    Hl, dl = d["H_over_L"].to_numpy(), d["delta1_over_L"].to_numpy()
    removed = strip_rectangles(cfg, Hl, dl, strip_widths(d))
    return (lambda: solve_column(cfg, Hl, dl, n_phi, mesh_factor=settings.mesh_factor_of(name), removed=removed,
                                 top=settings.top, load_steps=settings.load_steps)), d, n_phi


def main(name: str = "jar", repeats: int = 1) -> dict:
    solve, d, n_phi = design_column(default_config(), name)
    times = []
    for _ in range(max(1, repeats)):
        t, res = timed(solve)
        times.append(t)
    rec = res.record
    out = {"column_solve_s": summary(times), "column_solve_design": name, "column_solve_rows": int(len(d)),
           "column_solve_n_phi": n_phi, "column_solve_unknowns": rec["unknowns"],
           "column_solve_newton_iterations": rec["newton_iterations"], "column_solve_converged": rec["converged"]}
    print(f"column solve of {name} ({len(d)} rows, n_phi {n_phi}): median {out['column_solve_s']['median']:.1f} s "
          f"[{min(times):.1f}, {max(times):.1f}], n = {len(times)} ({rec['unknowns']} unknowns, "
          f"{rec['newton_iterations']} Newton iterations, converged {rec['converged']})")
    record(out)
    return out


if __name__ == "__main__":
    main()
