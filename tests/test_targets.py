"""Target files: the study's jar and hook, and refusal of malformed files with the line named."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from design_tables import fixture_ring
from kirigami.inputs.targets import TargetError, load_target

ROOT = Path(__file__).resolve().parents[1]
TARGETS = ROOT / "resources" / "targets"
R_JAR = 25 * 12 / (2 * math.pi)


def test_jar_target_has_the_features_and_sizes_the_design_can_reach():
    t = load_target(TARGETS / "jar.csv", "axisymmetric")
    r, z = t.points.T
    assert 1.0 * R_JAR <= r.min() and r.max() <= 1.4 * R_JAR
    # height reachable by 10 rows of H in [6, 24] mm with eps_z in about [0.05, 0.6]
    assert 10 * 6 * 1.05 < t.height < 10 * 24 * 1.6
    # base, a wider belly, a narrower neck, a lip wider than the neck
    belly = int(np.argmax(r))
    neck = belly + int(np.argmin(r[belly:]))
    assert r[belly] > r[0] + 0.1 * R_JAR
    assert r[neck] < r[belly] - 0.2 * R_JAR and r[neck] < r[0]
    assert r[-1] > r[neck] + 0.05 * R_JAR and neck < len(r) - 1


def test_hook_target_length_and_curvature_are_reachable():
    t = load_target(TARGETS / "hook.csv", "path")
    # 50 rows of H = 6 mm, each h = 6 (1 + eps_z) with eps_z in about [0.05, 0.5]
    assert 50 * 6 * 1.05 < t.length < 50 * 6 * 1.5
    # the curl: a row bending as hard as the FE ring can (d = 0.02, the study's ring table) is
    # h = 6 (1 + eps_z) long; the target must not ask it to turn more than that ring's dtheta
    assert t.max_curvature() == pytest.approx(1 / 105.0, rel=0.01)
    ring = pd.read_csv(ROOT / "results" / "tables" / "ring.csv").sort_values("delta1_over_L").iloc[0]
    assert 6.0 * (1 + ring.eps_z) * t.max_curvature() < ring.dtheta_rad
    seg = np.diff(t.points, axis=0)
    ang = np.unwrap(np.arctan2(seg[:, 0], seg[:, 1]))
    assert abs(ang[-1] - ang[0]) > 0.8 * math.pi  # it is a hook: turns by 150 degrees


def test_make_targets_reproduces_the_files(tmp_path):
    script = TARGETS / "make_targets.py"
    subprocess.run([sys.executable, str(script), str(tmp_path)], check=True, capture_output=True)
    for name in ("jar.csv", "hook.csv"):
        assert (tmp_path / name).read_text() == (TARGETS / name).read_text()


def _write(tmp_path, text, name="t.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


AXI_BAD = [
    ("", None, "empty"),
    ("# only a note\n\n", None, "empty"),
    ("r,z\n", 1, "at least 2"),
    ("r,z\n50,0\n", 1, "at least 2"),
    ("x,z\n50,0\n51,10\n", 1, "missing: r"),
    ("r\n50\n51\n", 1, "missing: z"),
    ("r,z,w\n50,0,1\n51,10,1\n", 1, "unexpected: w"),
    ("# note\nr,z\n50,0\n51,abc\n", 4, "'abc' is not a number"),
    ("r,z\n50,0\n51,10,3\n", 3, "expected 2"),
    ("r,z\n50,0\nnan,10\n", 3, "not finite"),
    ("r,z\n50,0\n51,inf\n", 3, "not finite"),
    ("r,z\n50,0\n0,10\n", 3, "must be > 0"),
    ("r,z\n50,0\n-3,10\n", 3, "must be > 0"),
    ("r,z\n50,0\n51,10\n52,10\n", 4, "does not increase"),
    ("r,z\n50,0\n51,10\n52,5\n", 4, "does not increase"),
    ("r,z\n50,2\n51,10\n", 2, "start at z = 0"),
]


PATH_BAD = [
    ("x,z\n1,0\n1,10\n", 2, "start at (x, z) = (0, 0)"),
    ("x,z\n0,0\n0,10\n0,10\n", 4, "repeats the point of line 3"),
    ("r,z\n0,0\n0,10\n", 1, "missing: x"),
    ("x,z\n0,0\n0,1e999\n", 3, "not finite"),
]



@pytest.mark.parametrize("kind,text,line,words",
                         [("axisymmetric", *case) for case in AXI_BAD] + [("path", *case) for case in PATH_BAD])
def test_malformed_target_is_refused_with_the_line(tmp_path, kind, text, line, words):
    p = _write(tmp_path, text)
    with pytest.raises(TargetError) as e:
        load_target(p, kind)
    msg = str(e.value)
    assert str(p) in msg and words in msg
    if line is not None:
        assert f"line {line}:" in msg


def test_missing_file_and_unknown_kind_are_refused(tmp_path):
    with pytest.raises(TargetError, match="does not exist"):
        load_target(tmp_path / "nope.csv", "path")
    with pytest.raises(TargetError, match="kind"):
        load_target(TARGETS / "jar.csv", "spiral")


def test_valid_files_load_with_comments_and_spaces(tmp_path):
    p = _write(tmp_path, "# a note\n R , Z \n 50, 0\n\n# mid\n52 ,10\n")
    t = load_target(p, "axisymmetric")
    np.testing.assert_allclose(t.points, [[50, 0], [52, 10]])
    assert t.height == 10
    q = _write(tmp_path, "x,z\n0,0\n3,4\n3,10\n", "p.csv")
    assert load_target(q, "path").length == pytest.approx(11.0)
