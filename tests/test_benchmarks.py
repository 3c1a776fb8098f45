"""The benchmark runner's arguments and the paired-ratio helper; nothing here runs an FE solve."""

import importlib
import json

import pytest

from benchmarks import __main__ as runner
from benchmarks import common


@pytest.fixture
def calls(monkeypatch, tmp_path):
    """Every benchmark's ``main`` replaced by a recorder that writes one figure; the tracked and the
    default files moved under ``tmp_path``."""
    seen = []
    monkeypatch.setattr(common, "OUT", tmp_path / "tracked" / "benchmarks.json")
    monkeypatch.setattr(common, "LOCAL_OUT", tmp_path / "local.json")
    for name, (module, *_rest) in runner.BENCHMARKS.items():
        mod = importlib.import_module(f"benchmarks.{module}")

        def fake(_name=name, **kw):
            seen.append((_name, kw))
            common.record({f"{_name}_figure": 1.0})

        monkeypatch.setattr(mod, "main", fake)
    return seen


def test_help_runs_nothing(calls, capsys):
    with pytest.raises(SystemExit) as e:
        runner.main(["--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "usage" in out and all(name in out for name in runner.BENCHMARKS)
    assert calls == []
    assert not common.OUT.exists() and not common.LOCAL_OUT.exists()


def test_unknown_name_is_refused_with_the_valid_ones(calls, capsys):
    with pytest.raises(SystemExit) as e:
        runner.main(["cell", "nonsense"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "nonsense" in err and all(name in err for name in runner.BENCHMARKS)
    assert calls == []


def test_a_subset_runs_only_those_in_order(calls, tmp_path):
    out = tmp_path / "sub" / "figures.json"
    assert runner.main(["fe_loop", "cell", "--repeat", "2", "--out", str(out)]) == 0
    assert calls == [("fe_loop", {}), ("cell", {"repeats": 2})]
    assert set(json.loads(out.read_text())) == {"fe_loop_figure", "cell_figure", "machine"}
    assert not common.OUT.exists()


def test_default_is_all_but_the_long_ones(calls):
    runner.main([])
    assert [n for n, _ in calls] == [n for n in runner.BENCHMARKS if n not in ("study", "column")]
    assert all(kw == {} for _, kw in calls)  # each benchmark's own repeats
    assert common.LOCAL_OUT.exists() and not common.OUT.exists()


def test_the_tracked_file_only_with_write(calls):
    runner.main(["solvers"])
    assert not common.OUT.exists()
    runner.main(["solvers", "--write"])
    assert json.loads(common.OUT.read_text())["solvers_figure"] == 1.0


def test_write_and_out_exclude_each_other(calls, tmp_path):
    with pytest.raises(SystemExit) as e:
        runner.main(["--write", "--out", str(tmp_path / "x.json")])
    assert e.value.code == 2 and calls == []


def test_repeat_must_be_positive(calls):
    with pytest.raises(SystemExit) as e:
        runner.main(["cell", "--repeat", "0"])
    assert e.value.code == 2 and calls == []


def test_paired_ratios_on_synthetic_timings():
    # pairs (2, 1), (3, 1), (10, 4): ratios 2, 3, 2.5
    r = common.paired_ratios([2.0, 3.0, 10.0], [1.0, 1.0, 4.0])
    assert r == {"median": 2.5, "min": 2.0, "max": 3.0, "n": 3}
    # a drift that hits both sides of every pair leaves the ratio alone
    drift = [1.0, 1.5, 0.8, 2.0]
    r = common.paired_ratios([0.9 * d for d in drift], drift)
    assert r["median"] == pytest.approx(0.9) and r["min"] == pytest.approx(0.9) and r["max"] == pytest.approx(0.9)
    assert r["n"] == 4
    # an even count: the median is the mean of the middle two
    assert common.paired_ratios([1, 2, 3, 4], [1, 1, 1, 1])["median"] == 2.5
    with pytest.raises(ValueError):
        common.paired_ratios([1.0, 2.0], [1.0])
    with pytest.raises(ValueError):
        common.paired_ratios([], [])


def test_summary():
    assert common.summary([3.0, 1.0, 2.0]) == {"median": 2.0, "min": 1.0, "max": 3.0, "n": 3}
