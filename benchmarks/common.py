"""Shared helpers: the default config, timing, and the JSON of figures."""

import json
import os
import platform
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "results" / "benchmarks" / "benchmarks.json"


def default_config() -> dict:
    with open(ROOT / "config.yaml") as f:
        return yaml.safe_load(f)


def timed(fn, *args, **kw):
    t0 = time.perf_counter()
    out = fn(*args, **kw)
    return time.perf_counter() - t0, out


def machine() -> dict:
    return {"cpu_count": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version(),
            "mkl_threads": os.environ.get("MKL_NUM_THREADS", "default")}


def record(figures: dict) -> None:
    """Merge ``figures`` into ``results/benchmarks/benchmarks.json``."""
    from kirigami.files import write_json

    data = json.loads(OUT.read_text()) if OUT.exists() else {}
    data.update(figures)
    data["machine"] = machine()
    write_json(OUT, data)
