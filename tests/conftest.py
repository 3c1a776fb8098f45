import copy
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def cfg():
    """The study's default configuration (a fresh copy per test)."""
    with open(ROOT / "config.yaml") as f:
        return copy.deepcopy(yaml.safe_load(f))
