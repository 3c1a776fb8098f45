"""The FE-true loop (kirigami.design.fe_loop): it closes a design against a column whose coupling is known,
and against the real column FE of a small design on a coarse mesh."""

import json

import numpy as np
import pytest
import yaml

from coarse import coarse
from conftest import ROOT
from design_tables import fast_config, write_cell_table, write_ring_table
from kirigami import cli
from kirigami.checks.column import ColumnSettings
from kirigami.design.fe_loop import FeRows, LoopSettings, fe_correction, fe_target_distances, fe_true_loop
from kirigami.design.optimisers import OptimiserSettings, optimise, best_run
from kirigami.design.problems import AxisymmetricProblem
from kirigami.design.smoothness import regularise
from kirigami.inputs.tables import load_cell_table
from kirigami.inputs.targets import Target
from kirigami.pipeline.fe_loop import column_solver

N_PHI = 25


def coupled_column(problem: AxisymmetricProblem, kappa: float = 0.3, shrink: float = 0.01):
    """A stand-in for the column FE with a known coupling: each row's hoop strain relaxes towards its
    neighbours' (``eps_phi + kappa (mean of neighbours - eps_phi)``), and every row extends ``shrink`` less,
    than its cell of the table (the rows' own strains, whatever correction the prediction carries)."""
    def solve(pred: dict) -> FeRows:
        pred = {**pred, "eps_phi": pred.get("eps_phi_table", pred["eps_phi"]), "eps_z": pred.get("eps_z_table", pred["eps_z"])}
        e = np.asarray(pred["eps_phi"], float)
        nb = np.r_[e[1], 0.5 * (e[:-2] + e[2:]), e[-2]] if e.size > 2 else e[::-1]
        eps_phi = e + kappa * (nb - e)
        h = np.asarray(pred["H_mm"], float) * (1 + np.asarray(pred["eps_z"], float) - shrink)
        zb = np.r_[0.0, np.cumsum(h)]
        return FeRows(problem.R * (1 + eps_phi), 0.5 * (zb[:-1] + zb[1:]), zb,
                      {"converged": True, "newton_iterations": 1, "solve_s": 0.0})
    return solve


def bulging_target(problem: AxisymmetricProblem) -> Target:
    """A profile the table reaches exactly: the superposition of known rows (a bulb between two necks)."""
    u = problem.encode(np.array([1.0, 1.2, 1.4, 1.4, 1.2, 1.0]), np.full(6, 0.10))
    p = problem.predict(u)
    pts = np.column_stack([np.r_[p["r_mm"][0], p["r_mm"], p["r_mm"][-1]], np.r_[0.0, p["z_mm"], p["z_top_mm"]]])
    return Target("axisymmetric", pts, "synthetic")


@pytest.fixture(scope="module")
def table_design(tmp_path_factory):
    cells = load_cell_table(write_cell_table(tmp_path_factory.mktemp("t") / "cells.csv"))
    probe = AxisymmetricProblem(Target("axisymmetric", np.array([[50.0, 0.0], [50.0, 1.0]]), ""), cells, 6, N_PHI, 12.0)
    target = bulging_target(probe)
    problem = AxisymmetricProblem(target, cells, 6, N_PHI, 12.0)
    settings = OptimiserSettings.from_config(fast_config()["designs"]["optimisers"])
    best = best_run(optimise(problem, settings))
    return problem, regularise(problem, best.u, settings, best.objective)[0], target, settings


def test_the_correction_puts_the_corrected_superposition_on_the_fe(table_design):
    problem, u0, target, _ = table_design
    solve = coupled_column(problem)
    fe = solve(problem.predict(u0))
    corrected = problem.with_correction(fe_correction(problem, u0, fe, None)).predict(u0)
    assert np.allclose(corrected["r_mm"], fe.r_mm, atol=1e-9)
    assert np.allclose(corrected["z_mm"], fe.z_mm, atol=1e-9)
    assert corrected["z_top_mm"] == pytest.approx(fe.z_bounds_mm[-1], abs=1e-9)


def test_the_loop_closes_a_known_coupling_and_stops_when_the_distance_stops_falling(table_design):
    problem, u0, target, settings = table_design
    solve = coupled_column(problem)
    fe0 = solve(problem.predict(u0))
    before = fe_target_distances(fe0, target)
    assert before["fe_target_max_mm"] > 0.5  # superposition misses the target under this coupling
    loop = LoopSettings(max_iterations=3, goal_max_mm=1e-9, goal_rms_mm=1e-9, min_improvement=0.05, relaxation=1.0)
    res = fe_true_loop(problem, u0, fe0, solve, target, loop, settings, name="known coupling")
    rms = [h["fe_target_rms_mm"] for h in res.history]
    assert len(res.history) == 4 and all(b < 0.5 * a for a, b in zip(rms, rms[1:]))  # a contraction
    assert fe_target_distances(res.fe, target)["fe_target_max_mm"] < 0.05 * before["fe_target_max_mm"]
    assert res.kept_iteration == 3
    # asked for a 60 % fall per iteration, it stops where the contraction slows below that
    slow = LoopSettings(max_iterations=12, goal_max_mm=1e-9, goal_rms_mm=1e-9, min_improvement=0.6, relaxation=1.0)
    res = fe_true_loop(problem, u0, fe0, solve, target, slow, settings, name="known coupling")
    rms = [h["fe_target_rms_mm"] for h in res.history]
    assert len(res.history) - 1 < slow.max_iterations and rms[-1] > 0.4 * rms[-2]
    assert all(b <= 0.4 * a for a, b in zip(rms[:-1], rms[1:-1]))
    assert res.kept_iteration == int(np.argmin(rms))


def test_a_goal_met_at_the_start_costs_no_column_solve(table_design):
    problem, u0, target, settings = table_design
    exact = coupled_column(problem, kappa=0.0, shrink=0.0)  # the FE is the superposition
    calls = []

    def counted(pred):
        calls.append(1)
        return exact(pred)

    res = fe_true_loop(problem, u0, exact(problem.predict(u0)), counted, target, LoopSettings(), settings)
    assert calls == [] and res.kept_iteration == 0 and len(res.history) == 1


def test_the_loop_on_the_real_column_fe_of_a_small_design(tmp_path):
    """Three rows of a steep profile on the coarse mesh, designed on the fixture table (not the coarse FE's:
    superposition misses by millimetres): two corrected redesigns bring the column FE closer to the target."""
    cfg = coarse(yaml.safe_load(open(ROOT / "config.yaml")))
    cfg["column"] = {**cfg["column"], "load_steps": 4}
    cells = load_cell_table(write_cell_table(tmp_path / "cells.csv"))
    probe = AxisymmetricProblem(Target("axisymmetric", np.array([[50.0, 0.0], [50.0, 1.0]]), ""), cells, 3, N_PHI, 12.0)
    R = probe.R
    target = Target("axisymmetric", np.array([[1.05 * R, 0.0], [1.05 * R, 8.0], [1.35 * R, 30.0], [1.35 * R, 42.0]]), "")
    problem = AxisymmetricProblem(target, cells, 3, N_PHI, 12.0)
    settings = OptimiserSettings.from_config(fast_config()["designs"]["optimisers"])
    u0 = best_run(optimise(problem, settings)).u
    solve = column_solver(cfg, "small", N_PHI, ColumnSettings.from_config(cfg["column"]))
    fe0 = solve(problem.predict(u0))
    assert fe0.converged
    loop = LoopSettings(max_iterations=2, goal_max_mm=0.01, goal_rms_mm=0.01, min_improvement=0.0, relaxation=1.0)
    res = fe_true_loop(problem, u0, fe0, solve, target, loop, settings, name="small")
    rms = [h["fe_target_rms_mm"] for h in res.history]
    assert rms[0] > 2.0 and all(h["converged"] for h in res.history)
    assert rms[2] < rms[1] < rms[0] and rms[2] < 0.7 * rms[0]
    assert res.kept_iteration == 2


def test_kirigami_design_fe_check_writes_the_loop_and_its_distances(tmp_path, capsys):
    """``kirigami design --fe-check`` on a user's target (coarse mesh, one corrected redesign): the column
    check, the FE-true rows and their cut file beside the design, and the distances in its summary.json."""
    cfg = coarse(yaml.safe_load(open(ROOT / "config.yaml")))
    cfg["designs"]["optimisers"].update(fast_config()["designs"]["optimisers"])
    cfg["column"] = {**cfg["column"], "load_steps": 4}
    cfg["fe_loop"] = {**cfg["fe_loop"], "max_iterations": 1}
    cfg["out_dir"] = str(tmp_path / "results")
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    cells = write_cell_table(tmp_path / "cells.csv")
    tgt = tmp_path / "target.csv"
    tgt.write_text("r,z\n50.0,0.0\n50.0,8.0\n62.0,30.0\n62.0,42.0\n")
    out = tmp_path / "out"
    rc = cli.main(["design", "--target", str(tgt), "--kind", "axisymmetric", "--rows", "3", "--n-phi", "25",
                   "--out", str(out), "--config", str(tmp_path / "config.yaml"), "--cell-table", str(cells),
                   "--methods", "lbfgsb-multistart", "--fe-check"])
    msg = capsys.readouterr()
    assert rc == 0, msg.err
    assert "after the FE-true loop" in msg.out
    for f in ("column_check.csv", "column_check.json", "fe_design.csv", "fe_column_check.csv", "fe_loop.json",
              "fe_cut_pattern.svg", "target.png"):
        assert (out / f).is_file(), f
    summary = json.loads((out / "summary.json").read_text())
    loop = json.loads((out / "fe_loop.json").read_text())
    assert summary["fe_target_max_mm"] == loop["fe_target_max_mm"] and summary["fe_loop"]["iterations"] == 1
    assert summary["fe_target_before"]["fe_target_max_mm"] > 0 and summary["fe_loop_s"] > 0


def test_fe_check_of_a_path_design_is_refused_before_any_compute(tmp_path, capsys):
    rc = cli.main(["design", "--target", str(ROOT / "resources" / "targets" / "hook.csv"), "--kind", "path",
                   "--rows", "5", "--n-phi", "8", "--out", str(tmp_path / "o"), "--ring-table",
                   str(write_ring_table(tmp_path / "ring.csv")), "--fe-check"])
    err = capsys.readouterr().err
    assert rc == 2 and "--fe-check" in err and "axisymmetric" in err
    assert not (tmp_path / "o").exists()


def test_a_trial_column_gives_up_after_fe_loop_trial_max_cutbacks(monkeypatch):
    # the loop's redesigns are trials: their column gets at most fe_loop.trial_max_cutbacks cut-backs
    import kirigami.pipeline.fe_loop as pipeline_fe_loop

    seen = {}

    def fake_solve_column(cfg, Hl, dl, n_phi, **kwargs):
        seen.update(kwargs)
        raise RuntimeError("stop here")

    monkeypatch.setattr(pipeline_fe_loop, "solve_column", fake_solve_column)
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    solve = column_solver(cfg, "jar", 25, ColumnSettings.from_config(cfg["column"]))
    with pytest.raises(RuntimeError, match="stop here"):
        solve({"H_over_L": [0.5, 1.0], "delta1_over_L": [0.02, 0.04]})
    assert seen["max_cutbacks"] == cfg["fe_loop"]["trial_max_cutbacks"] == 0
