"""The whole study from scratch on a fresh clone: ``make setup``, then ``make reproduce`` (``snakemake -c2``).

The clone of this checkout's ``HEAD`` has its ``results/`` removed, so every
rule runs; ``full_study_s`` is the ``make reproduce`` wall time, and
``reproduce_setup_s`` the venv set-up before it.  It takes as long as the study
(tens of minutes on two cores), so ``python -m benchmarks`` runs it only when named: ``study``.
"""

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .common import ROOT, record, summary


def main(workdir: str | None = None) -> dict:
    base = Path(workdir or tempfile.mkdtemp(prefix="kirigami-fresh-"))
    clone = base / "clone"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    shutil.rmtree(clone / "results")
    t0 = time.perf_counter()
    subprocess.run(["make", "setup"], cwd=clone, check=True, stdout=subprocess.DEVNULL)
    t1 = time.perf_counter()
    with open(base / "reproduce.log", "w") as log:
        done = subprocess.run(["make", "reproduce"], cwd=clone, stdout=log, stderr=subprocess.STDOUT)
    t2 = time.perf_counter()
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=clone, capture_output=True, text=True).stdout.strip()
    out = {"full_study_s": t2 - t1, "full_study_s_stats": summary([t2 - t1]), "reproduce_setup_s": t1 - t0, "full_study_ok": done.returncode == 0,
           "full_study_commit": commit}
    print(f"make reproduce from scratch: {out['full_study_s'] / 60:.1f} min (set-up before it {t1 - t0:.0f} s), "
          f"{'ok' if out['full_study_ok'] else 'FAILED, see ' + str(base / 'reproduce.log')}; clone in {clone}")
    record(out)
    return out


if __name__ == "__main__":
    main(*sys.argv[1:2])
