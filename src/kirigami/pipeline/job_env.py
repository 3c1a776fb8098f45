"""The environment a workflow job starts in, beyond what Snakemake gives it.

``workflow/rules/common.smk`` sets both groups for every job (``os.environ.setdefault``: a value the user
exported wins); ``make test`` and ``python -m benchmarks`` start under :data:`MALLOC` through this module's
command line, ``python -m kirigami.pipeline.job_env COMMAND [ARG ...]``, so that what they time is what a
job runs.

* :data:`THREADS`: one BLAS/PARDISO thread per job; Snakemake's ``-c`` spreads the cores over jobs.
* :data:`MALLOC`: glibc's ``malloc`` keeps freed blocks of up to 32 MiB on its heap (``M_MMAP_THRESHOLD``,
  at glibc's largest allowed value) and trims the heap only above 256 MiB free (``M_TRIM_THRESHOLD``).  By
  default a block above 128 KiB is a fresh ``mmap`` returned to the kernel when freed, so every assembly's
  temporaries fault their pages in again: a ring solve took 14.2 and 15.1 s with these against 16.0 and
  17.8 s without (paired, A B A B; docs/model.md section 10, "Session 16"), at the same peak memory.  It
  changes where memory comes from, not the arithmetic; other C libraries ignore the variables.
"""

from __future__ import annotations

import os
import sys

THREADS = {"MKL_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
MALLOC = {"MALLOC_MMAP_THRESHOLD_": str(32 * 2**20), "MALLOC_TRIM_THRESHOLD_": str(256 * 2**20)}


def set_defaults(values: dict[str, str], env=os.environ) -> None:
    """Each of ``values`` into ``env`` unless it is already set there."""
    for key, value in values.items():
        env.setdefault(key, value)


def exec_with_malloc(argv: list[str]) -> None:
    """Replace this process by ``argv`` with :data:`MALLOC` added to its environment (glibc reads it at
    start, so it cannot be set from inside a running process)."""
    env = dict(os.environ)
    set_defaults(MALLOC, env)
    os.execvpe(argv[0], argv, env)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: python -m kirigami.pipeline.job_env COMMAND [ARG ...]")
    exec_with_malloc(sys.argv[1:])
