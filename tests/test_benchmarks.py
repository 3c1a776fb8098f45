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
    assert [n for n, _ in calls] == [n for n in runner.BENCHMARKS if n not in ("study", "column", "chord")]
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


def test_goals_judge_each_figure_and_explain_a_miss_by_the_figures_behind_it():
    """A study whose jobs took 40 job-minutes on 2 cores cannot finish in 10 min (the bound 20 min is named with
    the largest rule); a cell solve whose factorisations alone exceed 1 s is explained by them; a column solve
    under 30 s meets its goal; a figure not in the file is not judged; the overhead has before and after."""
    from benchmarks import goals

    by_rule = {"cell_table": 10.0, "cell_point": 30.0}  # as a JSON file holds it: by name
    timing = {"assemble_s": 0.5, "solve_s": 1.5, "line_search_s": 0.2,
              "linear": {"analyse_s": 0.4, "factor_s": 1.0, "triangular_s": 0.1, "factorisations": 5}}
    figures = {"full_study_s": 1500.0, "study_job_minutes": 40.0, "study_job_cpu_minutes": 35.0, "study_job_minutes_by_rule": by_rule,
               "column_solve_s": {"median": 18.0, "min": 17.0, "max": 19.0, "n": 3},
               "cell_solve_median_s": 2.4, "cell_solve_timing": timing, "cell_solve_newton_iterations": 5,
               "cell_solve_setup_s": 0.3, "job_overhead_s": 1.0, "workflow_parse_s": 1.5}
    g = goals.assess(figures)
    assert g["full_study_s"]["met"] is False and g["column_solve_s"]["met"] is True
    assert g["column_solve_s"]["range_s"] == [17.0, 19.0]
    # met only by the whole range: a median under the goal with a repeat over it is not met
    over = goals.assess({**figures, "column_solve_s": {"median": 18.0, "min": 17.0, "max": 31.0, "n": 3}})
    assert over["column_solve_s"]["met"] is False
    assert "at least 20.0 min" in g["full_study_s"]["why"] and "(job-minutes): cell_point 30.0, cell_table 10.0" in g["full_study_s"]["why"]
    assert "2.0 times less" in g["full_study_s"]["why"]
    # set-up 0.3 + analysis 0.4 + 5 factorisations of 0.2 = 1.7 s against 1.0
    assert g["cell_solve_median_s"]["met"] is False and "1.70 s against the goal's 1.0 s" in g["cell_solve_median_s"]["why"]
    # two of the five iterations chord steps: three factorisations hold the same 1.0 s
    lin = {**timing["linear"], "factorisations": 3, "reuses": 2}
    chord = goals.assess({**figures, "cell_solve_timing": {**timing, "linear": lin}})["cell_solve_median_s"]["why"]
    assert "3 factorised tangents at 0.333 s each and 2 chord steps" in chord and "1.70 s against" in chord
    assert g["ring_solve_s"]["met"] is None and g["ring_solve_s"]["measured_s"] is None
    assert g["job_overhead_s"]["before_s"] == 2.5 and g["job_overhead_s"]["after_s"] == 1.0
    assert "why" not in g["column_solve_s"]


def test_the_study_counts_its_jobs_by_rule(tmp_path):
    """The run's job benchmarks summed per rule (``<rule>/<job>.tsv`` and ``<rule>.tsv``), files older than the
    run left out."""
    import os

    from benchmarks import full_study

    bench = tmp_path / "results" / "benchmarks"
    (bench / "cell_point").mkdir(parents=True)
    (bench / "cell_point" / "a.tsv").write_text("s\tcpu_time\n1200\t1100\n")
    (bench / "cell_point" / "b.tsv").write_text("s\tcpu_time\n600\t500\n")
    (bench / "cell_table.tsv").write_text("s\tcpu_time\n600\t590\n")
    (bench / "old.tsv").write_text("s\tcpu_time\n6000\t6000\n")
    os.utime(bench / "old.tsv", (1.0, 1.0))
    wall, cpu, by_rule = full_study.job_seconds(tmp_path, since=100.0)
    assert (wall, cpu) == (2400.0, 2190.0) and by_rule == {"cell_point": 30.0, "cell_table": 10.0}
