"""The environment a workflow job (and `make test`, and the benchmarks) starts in: kirigami.pipeline.job_env."""

from __future__ import annotations

import os
import subprocess
import sys

from kirigami.pipeline import job_env

SHOW = "import os; print(os.environ['MALLOC_MMAP_THRESHOLD_'], os.environ['MALLOC_TRIM_THRESHOLD_'])"


def _run(env: dict) -> list[str]:
    cmd = [sys.executable, "-m", "kirigami.pipeline.job_env", sys.executable, "-c", SHOW]
    return subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout.split()


def test_the_command_starts_under_the_malloc_settings_and_a_users_value_wins():
    env = {k: v for k, v in os.environ.items() if k not in job_env.MALLOC}
    assert _run(env) == [str(32 * 2**20), str(256 * 2**20)]
    assert _run({**env, "MALLOC_TRIM_THRESHOLD_": "1"}) == [str(32 * 2**20), "1"]


def test_set_defaults_keeps_what_is_set():
    env = {"MKL_NUM_THREADS": "4"}
    job_env.set_defaults(job_env.THREADS, env)
    assert env == {"MKL_NUM_THREADS": "4", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def test_without_a_command_it_says_how_to_call_it():
    r = subprocess.run([sys.executable, "-m", "kirigami.pipeline.job_env"], capture_output=True, text=True)
    assert r.returncode != 0 and "usage: python -m kirigami.pipeline.job_env COMMAND" in r.stderr
