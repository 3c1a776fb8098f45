"""Shared helpers: the default config, timing, statistics of repeated timings, and the JSON of figures.

Figures go to the *target* file: :data:`LOCAL_OUT` (untracked, under the system's temporary directory)
unless the runner is told otherwise (``python -m benchmarks --out PATH``, or ``--write`` for the tracked
:data:`OUT`).  Running one benchmark module on its own writes to :data:`LOCAL_OUT` too.
"""

import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
#: the tracked figures (``--write`` / ``make bench`` only)
OUT = ROOT / "results" / "benchmarks" / "benchmarks.json"
#: the default, untracked target
LOCAL_OUT = Path(tempfile.gettempdir()) / "kirigami-benchmarks.json"

_target = LOCAL_OUT


def set_target(path) -> Path:
    """Where :func:`record` writes from now on; returns the previous target."""
    global _target
    previous, _target = _target, Path(path)
    return previous


def target() -> Path:
    return _target


def default_config() -> dict:
    with open(ROOT / "config.yaml") as f:
        return yaml.safe_load(f)


def timed(fn, *args, **kw):
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return time.perf_counter() - t0, out


def summary(values) -> dict:
    """``{median, min, max, n}`` of repeated measurements."""
    v = [float(x) for x in values]
    if not v:
        raise ValueError("no measurements")
    return {"median": statistics.median(v), "min": min(v), "max": max(v), "n": len(v)}


def paired_ratios(a_times, b_times) -> dict:
    """``{median, min, max, n}`` of the pairwise ratios ``a_i / b_i`` (``a`` and ``b`` timed alternately,
    A B A B ..., so drift of the machine hits both members of a pair)."""
    a, b = list(a_times), list(b_times)
    if len(a) != len(b):
        raise ValueError(f"unpaired timings: {len(a)} against {len(b)}")
    return summary(x / y for x, y in zip(a, b))


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``; ``platform.processor()`` elsewhere): MKL's code paths, and so
    both the time and the last bits of a factorisation, depend on it."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict:
    return {"cpu_count": os.cpu_count(), "cpu_model": cpu_model(), "platform": platform.platform(),
            "python": platform.python_version(), "mkl_threads": os.environ.get("MKL_NUM_THREADS", "default")}


def record(figures: dict, out=None) -> Path:
    """Merge ``figures`` into ``out`` (default: the current target, see :func:`set_target`); returns the path."""
    from kirigami.files import write_json

    path = Path(out) if out is not None else _target
    path.parent.mkdir(parents=True, exist_ok=True)
    data = json.loads(path.read_text()) if path.exists() else {}
    data.update(figures)
    data["machine"] = machine()
    write_json(path, data)
    return path
