"""What a workflow job spends outside its own work: process start and the imports of its stage module.

Every rule runs ``script: ../scripts/<stage>.py``: Snakemake starts a Python process, which imports
``kirigami.pipeline.<stage>`` and calls the rule's function.  ``job_overhead_s`` is the median, over
the stages and ``repeats`` rounds, of the wall time of ``python -c "import kirigami.pipeline.<stage>"``
(the interpreter's start included, the work excluded); ``job_overhead_by_stage_s`` gives each stage's
median.  A job with a ``run:`` block (what the rules had before they became scripts) paid the workflow's
parse on top: ``workflow_parse_s``, the wall time of ``snakemake --list-rules`` (start, parse, the
config's validation), is that extra cost.  Stages are timed in turn, round after round, so drift of
the machine hits all of them.
"""

import statistics
import subprocess
import sys
import time

from .common import ROOT, record, summary

STAGES = ("cells", "ring", "sensitivity", "strip", "supercells", "tables", "figures", "design", "removal", "column",
          "fe_loop", "render")


def wall(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main(repeats: int = 3) -> dict:
    by_stage: dict[str, list[float]] = {s: [] for s in STAGES}
    parse = []
    for _ in range(max(1, repeats)):
        for s in STAGES:
            by_stage[s].append(wall([sys.executable, "-c", f"import kirigami.pipeline.{s}"]))
        parse.append(wall([sys.executable, "-m", "snakemake", "--list-rules", "--quiet"]))
    every = [t for ts in by_stage.values() for t in ts]
    out = {"job_overhead_s": statistics.median(every), "job_overhead_s_stats": summary(every),
           "job_overhead_by_stage_s": {s: statistics.median(ts) for s, ts in by_stage.items()},
           "workflow_parse_s": statistics.median(parse), "workflow_parse_s_stats": summary(parse),
           "job_overhead_how": "python -c 'import kirigami.pipeline.<stage>' over the 12 stages; workflow_parse_s: "
                               "snakemake --list-rules (what a run: job paid on top)"}
    print(f"job overhead: median {out['job_overhead_s']:.2f} s [{min(every):.2f}, {max(every):.2f}] over "
          f"{len(every)} imports; a run: job paid {out['workflow_parse_s']:.2f} s more (the workflow's parse)")
    record(out)
    return out


if __name__ == "__main__":
    main()
