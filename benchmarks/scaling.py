"""Time and peak memory of one cell solve against its unknowns, over mesh refinements: the exponents.

Every mesh size of the default (``size_slit``, ``size_hinge``, ``size_panel``) is
scaled by one factor; each solve runs in its own process.  Its memory is the
solve's own: the peak resident set (``VmHWM``, reset through
``/proc/self/clear_refs`` once the mesh is built) less the resident set before
the solve (the interpreter, the libraries and the mesh).  The exponents are
least-squares slopes of ``log t`` and ``log memory`` over ``log n``.
"""

import multiprocessing as mp
import time
from pathlib import Path

import numpy as np

from kirigami.models import cell

from .common import default_config, record, summary

FACTORS = (1.41, 1.0, 0.71, 0.5)


def _solve(factor: float, H_over_L: float, d1_over_L: float, queue) -> None:
    cfg = default_config()
    for k in ("size_slit_mm", "size_hinge_mm", "size_panel_mm"):
        cfg["mesh"][k] *= factor
    sm = cell.build_mesh(cfg, H_over_L, d1_over_L)
    Path("/proc/self/clear_refs").write_text("5")  # peak resident set := current
    before = _status_mb("VmRSS")
    t0 = time.perf_counter()
    rec = cell.solve_cell(cfg, H_over_L, d1_over_L, sheet_mesh=sm)
    queue.put({"factor": factor, "unknowns": rec["unknowns"], "solve_s": time.perf_counter() - t0,
               "newton_iterations": rec["newton_iterations"], "converged": rec["converged"],
               "solve_memory_mb": _status_mb("VmHWM") - before, "resident_before_mb": before})


def _status_mb(key: str) -> float:
    """``key`` (``VmRSS``, ``VmHWM``) of ``/proc/self/status`` in MB."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return float(line.split()[1]) / 1024.0
    raise KeyError(key)


def _one(ctx, f, H_over_L, d1_over_L) -> dict:
    q = ctx.Queue()
    p = ctx.Process(target=_solve, args=(f, H_over_L, d1_over_L, q))
    p.start()
    row = q.get()
    p.join()
    return row


def main(H_over_L: float = 1.0, d1_over_L: float = 0.10, factors=FACTORS, repeats: int = 1) -> dict:
    """Each mesh solved ``repeats`` times, each in its own process; a row's ``solve_s`` and
    ``solve_memory_mb`` are the medians (``*_stats``: median, min, max, n), the exponents fitted to them."""
    ctx = mp.get_context("spawn")
    rows = []
    for f in factors:
        reps = [_one(ctx, f, H_over_L, d1_over_L) for _ in range(max(1, repeats))]
        r = dict(reps[0])
        for key in ("solve_s", "solve_memory_mb"):
            r[key + "_stats"] = summary(x[key] for x in reps)
            r[key] = r[key + "_stats"]["median"]
        rows.append(r)
        print(f"mesh x{f}: {r['unknowns']} unknowns, {r['solve_s']:.2f} s, {r['newton_iterations']} iterations, "
              f"solve memory {r['solve_memory_mb']:.0f} MB (over {r['resident_before_mb']:.0f} MB before)")
    n = np.log([r["unknowns"] for r in rows])
    out = {
        "dof_exponent": float(np.polyfit(n, np.log([r["solve_s"] for r in rows]), 1)[0]),
        "memory_exponent": float(np.polyfit(n, np.log([r["solve_memory_mb"] for r in rows]), 1)[0]),
        "scaling": rows,
    }
    print(f"time ~ n^{out['dof_exponent']:.2f}, peak memory ~ n^{out['memory_exponent']:.2f}")
    record(out)
    return out


if __name__ == "__main__":
    main()
