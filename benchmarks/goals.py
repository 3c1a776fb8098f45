"""The speed goals of the study (a run from scratch in 10 minutes, and four solves), against the figures.

``goals`` in the figures' file: for each goal the figure it reads, the measured value (median) and the range
of its repeats, the goal, whether it is met (by the whole range, as the README's table judges), and for a
miss what bounds it, from figures measured with it (no number here but the goals):

- ``full_study_s``: the jobs' own wall time (``study_job_minutes``) shared by two cores bounds the run from
  below at ``study_job_minutes / 2``; the goal needs the jobs' work cut to ``2 x 10`` job-minutes, and the
  rules that hold most of it are listed (``study_job_minutes_by_rule``, from the run's job benchmarks);
- ``cell_solve_median_s`` and ``ring_solve_s``: the solve's set-up, its one symbolic analysis, its
  factorisations (the chord steps reuse one) and the rest of its Newton iterations (``*_timing``);
- ``job_overhead_s``: no goal; *before* is a ``run:`` job's start (the imports plus the workflow's parse,
  ``workflow_parse_s``), *after* a ``script:`` job's (the imports only).

The goals are the issue's; the verdict is recomputed from whatever figures the file holds, so an
older figure keeps its older verdict until it is measured again.
"""

from __future__ import annotations

import json

from .common import record, target

#: figure -> (goal in seconds, what it times); met only when the whole range of its repeats is (RANGES)
GOALS = {
    "full_study_s": (600.0, "make reproduce from a fresh clone on 2 cores, the FE-true loops included"),
    "column_solve_s": (30.0, "the jar's column check at its mesh (median)"),
    "ring_solve_s": (10.0, "one ring solve at the default mesh (median)"),
    "cell_solve_median_s": (1.0, "one cell solve at the default mesh (median)"),
}
#: figure -> the ``{median, min, max, n}`` of its repeats
RANGES = {"full_study_s": "full_study_s_stats", "column_solve_s": "column_solve_s", "ring_solve_s": "ring_solve_s_stats",
          "cell_solve_median_s": "cell_solve_s"}
#: solve figure -> the prefix of its ``_timing``, ``_newton_iterations`` and ``_setup_s`` figures
SOLVES = {"cell_solve_median_s": "cell_solve", "ring_solve_s": "ring_solve"}
CORES = 2


def seconds(figures: dict, name: str) -> float | None:
    """A figure in seconds: a number, or the median of ``{median, min, max, n}``; None when absent."""
    value = figures.get(name)
    if isinstance(value, dict):
        value = value.get("median")
    return float(value) if isinstance(value, (int, float)) else None


def solve_split(timing: dict, iterations: int, setup_s: float | None) -> dict:
    """A solve's seconds by part: set-up, the symbolic analysis, the factorisations (how many, and the chord
    steps that reused one instead), and per Newton iteration the rest (assembly, line search, triangular
    solves)."""
    lin = timing["linear"]
    newton = timing["assemble_s"] + timing["solve_s"] + timing["line_search_s"] - lin["analyse_s"]
    return {"setup_s": setup_s, "analysis_s": lin["analyse_s"], "iterations": iterations,
            "factorisations": lin["factorisations"], "reuses": lin.get("reuses", 0), "factor_s": lin["factor_s"],
            "other_per_iteration_s": (newton - lin["factor_s"]) / iterations}


def study_bound(figures: dict) -> str:
    jobs = figures.get("study_job_minutes")
    if not isinstance(jobs, (int, float)):
        return "study_job_minutes not measured"
    run, goal = seconds(figures, "full_study_s") / 60.0, GOALS["full_study_s"][0] / 60.0
    budget = CORES * goal  # job-minutes two fully busy cores do in the goal's time
    by_rule = sorted(figures.get("study_job_minutes_by_rule", {}).items(), key=lambda kv: -kv[1])  # JSON keeps no order
    top = ", ".join(f"{r} {m:.1f}" for r, m in by_rule[:6])
    return (f"the jobs took {jobs:.1f} job-minutes (CPU at least {figures.get('study_job_cpu_minutes', float('nan')):.1f}); "
            f"on {CORES} cores that is at least {jobs / CORES:.1f} min of wall time (the run took {run:.1f}, the cores "
            f"busy {100 * jobs / CORES / run:.0f} % of it), so {goal:.0f} min needs the jobs' work cut to "
            f"{budget:.0f} job-minutes, {jobs / budget:.1f} times less." + (f" Largest rules (job-minutes): {top}" if top else ""))


def solve_bound(split: dict, goal: float) -> str:
    fixed = (split["setup_s"] or 0.0) + split["analysis_s"]
    floor = fixed + split["factor_s"]
    n = split["factorisations"]
    return (f"set-up {split['setup_s'] or 0.0:.2f} s and the symbolic analysis {split['analysis_s']:.2f} s, then "
            f"{split['iterations']} Newton iterations: {n} factorised tangents at {split['factor_s'] / n:.3f} s each "
            f"and {split['reuses']} chord step{'' if split['reuses'] == 1 else 's'} reusing one, the rest {split['other_per_iteration_s']:.3f} s per "
            f"iteration: the factorisations and the fixed parts alone take {floor:.2f} s against the goal's "
            f"{goal:.1f} s")


def assess(figures: dict) -> dict:
    """``goals``: per goal ``{figure, measured_s, goal_s, met, what, why}`` (``why`` only for a miss)."""
    out = {}
    for name, (goal, what) in GOALS.items():
        value = seconds(figures, name)
        spread = figures.get(RANGES[name]) if isinstance(figures.get(RANGES[name]), dict) else {}
        worst = float(spread.get("max", value)) if value is not None else None
        entry = {"figure": name, "measured_s": value, "range_s": [spread.get("min", value), worst], "goal_s": goal,
                 "what": what, "met": None if value is None else worst <= goal}
        if value is not None and worst > goal:
            if name == "full_study_s":
                entry["why"] = study_bound(figures)
            elif f"{SOLVES.get(name)}_timing" in figures:
                prefix = SOLVES[name]
                entry["why"] = solve_bound(solve_split(figures[f"{prefix}_timing"], figures[f"{prefix}_newton_iterations"],
                                                       figures.get(f"{prefix}_setup_s")), goal)
        out[name] = entry
    after, parse = seconds(figures, "job_overhead_s"), seconds(figures, "workflow_parse_s")
    if after is not None and parse is not None:
        out["job_overhead_s"] = {"figure": "job_overhead_s", "measured_s": after, "goal_s": None, "met": None,
                                 "before_s": after + parse, "after_s": after,
                                 "what": "median start of a job outside its work: before, a run: job (imports and the "
                                         "workflow's parse); after, a script: job (imports only)"}
    return out


def main() -> dict:
    path = target()
    figures = json.loads(path.read_text()) if path.exists() else {}
    goals = assess(figures)
    for name, g in goals.items():
        if g["goal_s"] is None:
            print(f"{name}: no goal; before {g['before_s']:.2f} s (a run: job), after {g['after_s']:.2f} s (a script: job)")
            continue
        verdict = "not measured" if g["met"] is None else ("met" if g["met"] else "missed")
        shown = "-" if g["measured_s"] is None else f"{g['measured_s']:.2f} s [{g['range_s'][0]:.2f}, {g['range_s'][1]:.2f}]"
        print(f"{name}: {shown} against {g['goal_s']:g} s: {verdict}" + (f" ({g['why']})" if g.get("why") else ""))
    record({"goals": goals})
    return goals


if __name__ == "__main__":
    main()
