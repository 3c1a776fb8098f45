"""The CPU of Snakemake's own process: its re-evaluation timers as they are against one pending timer.

A toy workflow in a temporary folder (``chains`` chains of ``length`` jobs, each ``sleep``), run with
``snakemake -c2`` through a small wrapper that reports the process's own CPU time
(``RUSAGE_SELF``: not its jobs') and its wall time.  It is run alternately with the workflow's
timer patch off and on (``KIRIGAMI_SNAKEMAKE_TIMERS=as-is``, what the toy's Snakefile reads, as the
study's does), A B A B, so drift of the machine hits both (``kirigami.pipeline.scheduler_timers``).
"""

import os
import subprocess
import sys
import tempfile
from pathlib import Path

from kirigami.pipeline.scheduler_timers import SWITCH

from .common import paired_ratios, record, summary

SNAKEFILE = """
from kirigami.pipeline.scheduler_timers import coalesce_unless_disabled
coalesce_unless_disabled()
rule all:
    input: expand("out/c{{c}}_{last}.txt", c=range({chains}))
rule step:
    output: "out/c{{c}}_{{i}}.txt"
    input: lambda wc: [f"out/c{{wc.c}}_{{int(wc.i) - 1}}.txt"] if int(wc.i) > 0 else []
    shell: "sleep {sleep}; touch {{output}}"
"""

WRAPPER = """
import atexit, resource, sys, time
t0 = time.perf_counter()
def report():
    r = resource.getrusage(resource.RUSAGE_SELF)
    print(f"SELF {r.ru_utime + r.ru_stime} {time.perf_counter() - t0}", file=sys.stderr)
atexit.register(report)
from snakemake.cli import main
sys.argv = ["snakemake"] + sys.argv[1:]
main()
"""


def run(folder: Path, timers: str) -> tuple[float, float]:
    """One run from scratch of the toy workflow in ``folder``: (own CPU s, wall s)."""
    for stale in ("out", ".snakemake"):
        subprocess.run(["rm", "-rf", str(folder / stale)], check=True)
    done = subprocess.run([sys.executable, "wrapper.py", "-c2", "-q"], cwd=folder, capture_output=True, text=True,
                          env={**os.environ, SWITCH: timers}, check=True)
    line = [ln for ln in done.stderr.splitlines() if ln.startswith("SELF ")][-1]
    cpu, wall = map(float, line.split()[1:])
    return cpu, wall


def main(repeats: int = 3, chains: int = 3, length: int = 40, sleep: float = 0.5) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "Snakefile").write_text(SNAKEFILE.format(chains=chains, last=length - 1, sleep=sleep))
        (folder / "wrapper.py").write_text(WRAPPER)
        times = {"as-is": [], "one": []}
        for _ in range(max(1, repeats)):
            for timers in times:
                times[timers].append(run(folder, timers))
    cpu = {k: [c for c, _ in v] for k, v in times.items()}
    wall = {k: [w for _, w in v] for k, v in times.items()}
    out = {"scheduler_cpu_s": {"as_is": summary(cpu["as-is"]), "one_timer": summary(cpu["one"]),
                               "ratio_one_over_as_is": paired_ratios(cpu["one"], cpu["as-is"])},
           "scheduler_wall_s": {"as_is": summary(wall["as-is"]), "one_timer": summary(wall["one"])},
           "scheduler_how": f"snakemake -c2 on {chains} chains of {length} 'sleep {sleep}' jobs, the Snakemake "
                            "process's own CPU (RUSAGE_SELF), its timers as they are against one pending timer, "
                            "A B A B"}
    c = out["scheduler_cpu_s"]
    print(f"Snakemake's own CPU: {c['as_is']['median']:.2f} s as it is, {c['one_timer']['median']:.2f} s with one "
          f"timer (ratio {c['ratio_one_over_as_is']['median']:.2f}); wall {out['scheduler_wall_s']['as_is']['median']:.1f}"
          f" s against {out['scheduler_wall_s']['one_timer']['median']:.1f} s")
    record(out)
    return out


if __name__ == "__main__":
    main()
