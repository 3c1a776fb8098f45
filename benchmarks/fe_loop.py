"""The FE-true loop's cost per design, as the study measured it (``results/designs/<name>/fe_loop.json``).

The loop is one column solve per iteration (minutes each), so it is timed where it runs, in the study's
``fe_loop`` rule, and collected here: ``fe_loop_s`` per design (the loop after the column check),
its iterations and each iteration's column solve.
"""

import json

from .common import ROOT, record, summary


def _stats_or_none(values):
    values = [v for v in values if v is not None]
    return summary(values) if values else None


def main() -> None:
    loops = {}
    for path in sorted((ROOT / "results" / "designs").glob("*/fe_loop.json")):
        rec = json.loads(path.read_text())
        loops[rec["name"]] = {
            "fe_loop_s": rec["fe_loop_s"], "fe_loop_s_stats": summary([rec["fe_loop_s"]]), "iterations": rec["iterations"], "kept_iteration": rec["kept_iteration"],
            "column_solve_s": [h.get("column_solve_s") for h in rec["history"][1:]],
            "column_solve_s_stats": _stats_or_none([h.get("column_solve_s") for h in rec["history"][1:]]),
            "fe_target_max_mm": [rec["before"]["fe_target_max_mm"], rec["fe_target_max_mm"]],
            "fe_target_rms_mm": [rec["before"]["fe_target_rms_mm"], rec["fe_target_rms_mm"]]}
    record({"fe_loop_s": {k: v["fe_loop_s"] for k, v in loops.items()}, "fe_loop": loops,
            "fe_loop_how": "collected from the study's fe_loop rule (results/designs/<name>/fe_loop.json): "
                           "seconds of the loop after the design's column check, one core; one measurement "
                           "per design (n = 1: the study runs each loop once); column_solve_s_stats over its "
                           "iterations"})


if __name__ == "__main__":
    main()
