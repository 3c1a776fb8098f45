"""Inverse design: tables, Eqs. 2-3 and 5-6 by hand, optimisers recovering known designs, outputs, CLI."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy.interpolate import RegularGridInterpolator

from design_tables import (D_GRID, H_GRID, fast_config, fixture_cell_strains, fixture_ring, write_cell_table,
                           write_ring_table)
from kirigami import cli
from kirigami.design.forward import axisymmetric_rows, path_rows, polyline_distance
from kirigami.design.designs import build_design
from kirigami.design.optimisers import best_run, optimise, refine
from kirigami.design.problems import PENALTY, AxisymmetricProblem, DesignError, PathProblem
from kirigami.design.settings import DesignSpec
from kirigami.design.smoothness import Regularised, regularise, roughness
from kirigami.design.resolution import ResolutionStudy, resolution_table
from kirigami.pipeline.design_figures import run_design
from kirigami.pipeline.figure_files import save_figure
from kirigami.plots.design import plot_resolution
from kirigami.inputs.targets import load_target
from kirigami.inputs.tables import TableError, load_cell_table, load_ring_table
from kirigami.inputs.targets import Target

ROOT = Path(__file__).resolve().parents[1]
L = 12.0


@pytest.fixture(scope="module")
def tables_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    write_cell_table(d / "cell_strains.csv")
    write_ring_table(d / "ring.csv")
    return d


@pytest.fixture(scope="module")
def cells(tables_dir):
    return load_cell_table(tables_dir / "cell_strains.csv")


@pytest.fixture(scope="module")
def ring(tables_dir):
    return load_ring_table(tables_dir / "ring.csv", 0.5, 0.18)


# --------------------------------------------------------------------------- tables


def test_cell_table_is_bilinear_on_the_grid(cells):
    H, D = np.meshgrid(H_GRID, D_GRID, indexing="ij")
    ez, ep = fixture_cell_strains(H, D)
    got = cells.strains(H, D)
    np.testing.assert_allclose(got[0], ez, atol=1e-14)
    np.testing.assert_allclose(got[1], ep, atol=1e-14)
    rng = np.random.default_rng(0)
    q = np.column_stack([rng.uniform(0.5, 2.0, 50), rng.uniform(0.02, 0.18, 50)])
    ref = RegularGridInterpolator((H_GRID, D_GRID), ez, method="linear")(q)
    np.testing.assert_allclose(cells.strains(q[:, 0], q[:, 1])[0], ref, atol=1e-14)
    # halfway between two grid points: the mean
    assert cells.strains(0.625, 0.02)[0] == pytest.approx(0.5 * (ez[0, 0] + ez[1, 0]))
    assert np.isnan(cells.strains(2.1, 0.1)[0])


def test_failed_cell_point_is_excluded_around_it_only(tmp_path, caplog):
    p = write_cell_table(tmp_path / "c.csv", failed=[(1.0, 0.10)])
    with caplog.at_level("WARNING", logger="kirigami"):
        t = load_cell_table(p)
    assert "did not converge" in caplog.text and "H/L 1, delta1/L 0.1" in caplog.text
    assert t.failed_points == [(1.0, 0.1)]
    ez, _ = t.strains([1.0, 0.9, 1.1, 0.8, 0.75, 1.0, 1.5], [0.10, 0.09, 0.11, 0.10, 0.10, 0.12, 0.1])
    assert np.isnan(ez[:4]).all()          # at and around the failed point (any weight on it)
    assert np.isfinite(ez[4:]).all()       # on the neighbouring grid points / far away: fine


def test_cell_table_errors(tmp_path):
    p = write_cell_table(tmp_path / "c.csv")
    df = pd.read_csv(p)
    df.drop(columns="eps_phi").to_csv(tmp_path / "a.csv", index=False)
    with pytest.raises(TableError, match="lacks the column.*eps_phi"):
        load_cell_table(tmp_path / "a.csv")
    df.iloc[1:].to_csv(tmp_path / "b.csv", index=False)
    with pytest.raises(TableError, match="not full"):
        load_cell_table(tmp_path / "b.csv")
    d2 = df.copy()
    d2.loc[3, "eps_z"] = np.nan
    d2.to_csv(tmp_path / "c2.csv", index=False)
    with pytest.raises(TableError, match="flagged converged"):
        load_cell_table(tmp_path / "c2.csv")
    with pytest.raises(TableError, match="does not exist"):
        load_cell_table(tmp_path / "none.csv")


def test_ring_inversion(ring, tmp_path):
    ez, th = fixture_ring(D_GRID)
    assert ring.dtheta_max == pytest.approx(th[0])
    d, e = ring.row(th)                    # at the table's points: its d and eps_z
    np.testing.assert_allclose(d, D_GRID, atol=1e-12)
    np.testing.assert_allclose(e, ez, atol=1e-12)
    mid = 0.5 * (th[2] + th[3])            # linear in d on the segment between them
    d, e = ring.row(mid)
    assert d == pytest.approx(0.5 * (D_GRID[2] + D_GRID[3]))
    assert e == pytest.approx(0.5 * (ez[2] + ez[3]))
    assert np.isnan(ring.row(1.01 * th[0])[0])
    # a failed interior point: the turning range of its two segments is excluded
    r2 = load_ring_table(write_ring_table(tmp_path / "r.csv", failed=[0.08]), 0.5, 0.18)
    assert np.isnan(r2.row(0.5 * (th[3] + th[4]))[0]) and np.isnan(r2.row(0.5 * (th[2] + th[3]))[0])
    assert np.isfinite(r2.row(th[1])[0])
    # a non-monotone curve has no inverse
    df = pd.read_csv(tmp_path / "r.csv")
    df["converged"] = True
    df["eps_z"], df["dtheta_rad"] = ez, th
    df.loc[4, "dtheta_rad"] = th[2]
    df.to_csv(tmp_path / "bad.csv", index=False)
    with pytest.raises(TableError, match="fall strictly"):
        load_ring_table(tmp_path / "bad.csv", 0.5, 0.18)
    # the FE sign convention does not matter: the magnitude is used
    df["dtheta_rad"] = -th
    df.to_csv(tmp_path / "neg.csv", index=False)
    np.testing.assert_allclose(load_ring_table(tmp_path / "neg.csv", 0.5, 0.18).dtheta, th)


# --------------------------------------------------------------------------- Eqs. 2-3, 5-6 by hand


def test_eqs_2_3_by_hand():
    # rows: H = 10, 20 mm; eps_z = 0.1, 0.5; eps_phi = 0.2, 0.3; R = 50 mm
    # h = 11, 30;  z^0 = 11/2 = 5.5;  z^1 = 11 + 30/2 = 26;  z_top = 41;  r = 60, 65
    r, z, top = axisymmetric_rows(np.array([10.0, 20.0]), np.array([0.1, 0.5]), np.array([0.2, 0.3]), 50.0)
    np.testing.assert_allclose(r, [60.0, 65.0])
    np.testing.assert_allclose(z, [5.5, 26.0])
    assert top == pytest.approx(41.0)


def test_eqs_5_6_by_hand():
    # h = 10 mm each; beta = 0.2, -0.1, 0.3
    # theta^0 = 0.1; theta^1 = 0.2 - 0.05 = 0.15; theta^2 = 0.2 - 0.1 + 0.15 = 0.25
    # x = 10 sin(0.1) = 0.998334, + 10 sin(0.15) = 2.492715, + 10 sin(0.25) = 4.966755
    # z = 10 cos(0.1) = 9.950042, + 10 cos(0.15) = 19.837753, + 10 cos(0.25) = 29.526877
    x, z, theta = path_rows(np.full(3, 10.0), np.array([0.2, -0.1, 0.3]))
    np.testing.assert_allclose(theta, [0.1, 0.15, 0.25])
    np.testing.assert_allclose(x, [0.998334, 2.492715, 4.966755], atol=2e-6)
    np.testing.assert_allclose(z, [9.950042, 19.837753, 29.526877], atol=2e-6)


def test_distance_and_objective_by_hand(cells):
    poly = np.array([[0.0, 0.0], [0.0, 10.0], [10.0, 10.0]])
    pts = np.array([[3.0, 5.0], [-4.0, -3.0], [5.0, 12.0], [4.0, 9.0]])
    np.testing.assert_allclose(polyline_distance(pts, poly), [3.0, 5.0, 2.0, 1.0])
    # jar objective: one row H/L = 1, d = 0.1 of the fixture; target a vertical line r = R (1 + eps_phi) + 2
    ez, ep = fixture_cell_strains(1.0, 0.1)
    R = 25 * L / (2 * math.pi)
    r0 = R * (1 + ep) + 2.0
    t = Target("axisymmetric", np.array([[r0, 0.0], [r0, 30.0]]))
    p = AxisymmetricProblem(t, cells, 1, 25, L)
    u = p.encode([1.0], [0.1])
    # |z_top - H_A| = |12 (1 + eps_z) - 30|, distance 2 mm
    assert p.objective(u) == pytest.approx(abs(12 * (1 + ez) - 30.0) + 2.0)


# --------------------------------------------------------------------------- optimisers


def _known_jar(cells, Hl, d, n_phi=25):
    ez, ep = cells.strains(np.array(Hl), np.array(d))
    R = n_phi * L / (2 * math.pi)
    r, z, top = axisymmetric_rows(np.array(Hl) * L, ez, ep, R)
    return Target("axisymmetric", np.column_stack([np.r_[r[0], r, r[-1]], np.r_[0.0, z, top]]), "forward model")


def _known_path(ring, beta):
    d, ez = ring.row(np.abs(beta))
    x, z, _ = path_rows(6.0 * (1 + ez), beta)
    return Target("path", np.column_stack([np.r_[0.0, x], np.r_[0.0, z]]), "forward model")


def test_optimisers_recover_a_known_jar_within_bounds(cells):
    Hl, d = [1.5, 0.75, 1.25], [0.05, 0.12, 0.08]
    p = AxisymmetricProblem(_known_jar(cells, Hl, d), cells, 3, 25, L)
    assert p.objective(p.encode(Hl, d)) < 1e-12
    runs = optimise(p, fast_config()["designs"]["optimisers"])
    assert set(runs) == {"nelder-mead", "lbfgsb-multistart", "differential-evolution"}
    best = best_run(runs)
    assert best.objective < 1e-3
    assert best.objective <= runs["nelder-mead"].objective
    for r in runs.values():
        assert r.evaluations > 0 and r.wall_time_s > 0
        assert np.all((r.u >= 0) & (r.u <= 1))
        H, dd = p.decode(r.u)
        assert np.all((H >= 0.5) & (H <= 2.0)) and np.all((dd >= 0.02) & (dd <= 0.18))


def test_optimisers_recover_a_known_path_within_bounds(ring):
    beta = np.array([0.04, 0.09, -0.05, 0.11, 0.07])
    p = PathProblem(_known_path(ring, beta), ring, 5, 8, L)
    assert p.objective(p.encode(beta)) < 1e-12
    runs = optimise(p, fast_config()["designs"]["optimisers"])
    best = best_run(runs)
    assert best.objective < 1e-3
    np.testing.assert_allclose(p.decode(best.u), beta, atol=1e-3)  # the path fixes every turn
    for r in runs.values():
        assert np.all(np.abs(p.decode(r.u)) <= ring.dtheta_max + 1e-15)
    pred = p.predict(best.u)
    assert np.all(pred["phi_rad"][beta < 0] == np.pi) and np.all(pred["phi_rad"][beta > 0] == 0)


def test_optimisers_are_deterministic(cells):
    p = AxisymmetricProblem(_known_jar(cells, [1.0, 1.75], [0.1, 0.04]), cells, 2, 25, L)
    s = {**fast_config()["designs"]["optimisers"], "methods": ["lbfgsb-multistart", "differential-evolution"]}
    a, b = optimise(p, s), optimise(p, s)
    for k in a:
        np.testing.assert_array_equal(a[k].u, b[k].u)


def test_rows_on_failed_points_are_penalised_and_avoided(tmp_path):
    cells = load_cell_table(write_cell_table(tmp_path / "c.csv", failed=[(1.5, 0.06)]))
    p = AxisymmetricProblem(_known_jar(cells, [1.0, 1.25], [0.1, 0.14]), cells, 2, 25, L)
    assert p.objective(p.encode([1.5, 1.0], [0.06, 0.1])) >= PENALTY
    runs = optimise(p, fast_config()["designs"]["optimisers"])
    for r in runs.values():
        assert r.objective < PENALTY and p.terms(r.u)["invalid_rows"] == 0


# --------------------------------------------------------------------------- smoothness (issue 14, item 4)

#: a small target with a flat valley: 5 rows x 2 variables against 6 conditions, met exactly by these rows
SMALL_JAR = ([1.0, 1.25, 1.5, 1.25, 1.0], [0.08, 0.06, 0.05, 0.06, 0.08])


def _small_design(cells, **optimisers):
    cfg = fast_config()
    cfg["designs"]["optimisers"].update(optimisers)
    return build_design(DesignSpec.from_config("small", "axisymmetric", 5, 25, cfg), _known_jar(cells, *SMALL_JAR),
                        cells, None)


def _largest_move(a, b) -> float:
    ra, rb = a.rows(), b.rows()
    return float(max(np.abs(ra["H_over_L"] - rb["H_over_L"]).max(),
                     np.abs(ra["delta1_over_L"] - rb["delta1_over_L"]).max()))


def test_regularised_design_of_a_small_target_is_stable(cells, tmp_path):
    """Issue 14's test: perturbing the cell table by 1e-6 (relative, a fixed random pattern) moves no row of
    the regularised design by more than 0.01 in H/L or delta1/L.  Without the term the kept design is
    just one point of the valley: two optimisers' optima differ by far more than that, and regularising
    either of them gives the same rows."""
    noisy = load_cell_table(write_cell_table(tmp_path / "noisy.csv", noise=1e-6, seed=14))
    assert 0 < np.nanmax(np.abs(noisy.strains(1.1, 0.07)[0] / cells.strains(1.1, 0.07)[0] - 1)) < 2e-6
    a, b = _small_design(cells), _small_design(noisy)
    assert a.smoothness["enabled"] and b.smoothness["enabled"]
    assert _largest_move(a, b) < 0.01
    # unregularised: the valley is wide (the optimisers' own optima differ) ...
    plain = _small_design(cells, smoothness_weights=[], methods=["nelder-mead", "lbfgsb-multistart"])
    assert not plain.smoothness["enabled"]
    p = plain.problem
    u_nm, u_lb = plain.runs["nelder-mead"].u, plain.runs["lbfgsb-multistart"].u
    assert p.objective(u_nm) < 1e-3 and p.objective(u_lb) < 1e-3
    assert np.abs(np.subtract(p.decode(u_nm), p.decode(u_lb))).max() > 0.05
    # ... and the smoothness term picks one point of it, whichever optimum it starts from
    settings = fast_config()["designs"]["optimisers"]
    v_nm, _ = regularise(p, u_nm, settings)
    v_lb, _ = regularise(p, u_lb, settings)
    assert np.abs(np.subtract(p.decode(v_nm), p.decode(v_lb))).max() < 0.01


def test_regularised_design_stays_within_the_tolerance_of_the_optimum(cells):
    d = _small_design(cells)
    rec = d.smoothness
    best = d.runs[d.best]
    assert rec["objective_before_mm"] == pytest.approx(best.objective)
    assert rec["objective_after_mm"] == pytest.approx(d.objective)
    assert d.objective <= best.objective + rec["tolerance_mm"] and rec["tolerance_mm"] == 0.1
    assert rec["weight"] == max(t["weight"] for t in rec["tried"] if t["within_tolerance"])
    # the kept design is the regularised one: its rows, not the best run's
    assert not np.array_equal(d.u, best.u)
    np.testing.assert_allclose(d.rows()["H_over_L"], d.problem.decode(d.u)[0])
    # a tolerance no weight meets keeps the optimum itself
    tight = _small_design(cells, smoothness_tolerance_mm=0.0, smoothness_weights=[1000.0])
    assert not tight.smoothness["enabled"] and np.array_equal(tight.u, tight.runs[tight.best].u)


def test_smoothness_term_lowers_the_roughness(cells):
    d = _small_design(cells)
    rec, p = d.smoothness, d.problem
    assert rec["roughness_after"] == pytest.approx(roughness(p, d.u))
    assert rec["roughness_after"] < 0.5 * rec["roughness_before"]
    for k in ("H_over_L", "delta1_over_L"):
        assert rec["max_change_after"][k] < rec["max_change_before"][k]
    # rho by hand: rows H/L 1, 1.5 and delta1/L 0.02, 0.18 on spans 1.5, 0.16: (0.5/1.5)^2 + 1^2
    two = AxisymmetricProblem(_known_jar(cells, [1.0, 1.5], [0.02, 0.18]), cells, 2, 25, L)
    u = two.encode([1.0, 1.5], [0.02, 0.18])
    assert roughness(two, u) == pytest.approx(1 / 9 + 1.0)
    assert Regularised(two, 3.0).objective(u) == pytest.approx(two.objective(u) + 3.0 * (1 / 9 + 1.0))
    # refine: L-BFGS-B from one start only, a Run like the others
    run = refine(Regularised(p, rec["weight"]), d.runs[d.best].u, fast_config()["designs"]["optimisers"])
    assert run.name == "lbfgsb-refine" and run.evaluations > 0
    assert run.objective == pytest.approx(Regularised(p, rec["weight"]).objective(run.u))


def test_path_needs_the_ring_size(tables_dir):
    cfg = fast_config()
    with pytest.raises(DesignError, match="ring.n_cells = 8"):
        run_design("h", ROOT / "resources/targets/hook.csv", "path", 5, 16, cfg, tables_dir / "x",
                          tables_dir / "x" / "h", ring_table=tables_dir / "ring.csv")
    with pytest.raises(DesignError, match="at least one row"):
        run_design("j", ROOT / "resources/targets/jar.csv", "axisymmetric", 0, 25, cfg, tables_dir / "x",
                          tables_dir / "x" / "j", cell_table=tables_dir / "cell_strains.csv")


# --------------------------------------------------------------------------- outputs


def _check_outputs(out: Path, fig_stem: Path, kind: str, n_rows: int, n_phi: int):
    for f in ("design.csv", "summary.json", "cut_pattern.svg", "shape.vtp"):
        assert (out / f).is_file(), f
    assert fig_stem.with_suffix(".png").is_file() and fig_stem.with_suffix(".pdf").is_file()
    rows = pd.read_csv(out / "design.csv")
    assert len(rows) == n_rows and list(rows["index"]) == list(range(n_rows))
    need = {"H_mm", "delta1_over_L"} | ({"r_mm", "z_mm"} if kind == "axisymmetric" else {"x_mm", "z_mm", "phi_rad", "beta_rad"})
    assert need <= set(rows.columns)
    s = json.loads((out / "summary.json").read_text())
    assert "nelder-mead" in s["objectives"] and s["best"] in s["objectives"]
    assert s["objectives"][s["best"]] <= s["objectives"]["nelder-mead"]
    assert set(s["evaluations"]) == set(s["wall_time_s"]) == set(s["objectives"])
    assert s["n_rows"] == n_rows and s["n_phi"] == n_phi
    assert s["P_kPa"] == pytest.approx(1000 * 0.3056 / (n_phi * L / (2 * math.pi)))
    assert "cell" in s["tables"] and len(s["tables"]["cell"]["sha256"]) == 64
    return rows, s


def test_run_design_writes_every_output(tables_dir, tmp_path):
    cfg = fast_config()
    cfg["designs"]["optimisers"]["methods"] = ["nelder-mead", "lbfgsb-multistart"]
    out = tmp_path / "designs" / "jar"
    run_design("jar", ROOT / "resources/targets/jar.csv", "axisymmetric", 4, 25, cfg, out,
                      tmp_path / "figures" / "jar", cell_table=tables_dir / "cell_strains.csv")
    rows, s = _check_outputs(out, tmp_path / "figures" / "jar", "axisymmetric", 4, 25)
    assert s["P_kPa"] == pytest.approx(6.4, abs=0.05)
    sm = s["smoothness"]
    assert {"weight", "objective_before_mm", "objective_after_mm", "roughness_before", "roughness_after",
            "max_change_before", "max_change_after", "tried"} <= set(sm)
    assert s["objective"] == pytest.approx(sm["objective_after_mm"])
    assert sm["objective_after_mm"] <= sm["objective_before_mm"] + 0.1
    assert rows["H_mm"].between(6, 24).all() and rows["delta1_over_L"].between(0.02, 0.18).all()


def test_resolution_study(tables_dir, tmp_path):
    cfg = fast_config()
    cfg["designs"]["jar"] = {"target": "resources/targets/jar.csv", "kind": "axisymmetric", "rows": 10, "n_phi": 25}
    cfg["designs"]["resolution"] = {"design": "jar", "n_z": [3, 6], "n_phi": [15, 25],
                                    "methods": ["lbfgsb-multistart"], "lbfgsb_starts": 1}
    study = ResolutionStudy.from_config(cfg["designs"], cfg["geometry"])
    frame = resolution_table(study, load_target(ROOT / "resources/targets/jar.csv", "axisymmetric"),
                             load_cell_table(tables_dir / "cell_strains.csv"))
    frame.to_csv(tmp_path / "res.csv", index=False)
    got = pd.read_csv(tmp_path / "res.csv")
    assert len(got) == 4 and {"n_z", "n_phi", "objective_mm", "mean_distance_over_R"} <= set(got.columns)
    save_figure(plot_resolution(got), tmp_path / "res.png")
    assert (tmp_path / "res.png").is_file()
    # the target is kept in units of R: scaled by R(n_phi) / R(25)
    assert got.loc[got.n_phi == 15, "target_scale"].iloc[0] == pytest.approx(15 / 25)
    assert len(frame) == 4


# --------------------------------------------------------------------------- command line


@pytest.fixture()
def fast_config_file(tmp_path):
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["designs"]["optimisers"].update(fast_config()["designs"]["optimisers"])
    cfg["out_dir"] = str(tmp_path / "results")
    p = tmp_path / "config.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def test_cli_designs_end_to_end(tables_dir, tmp_path, fast_config_file, capsys):
    out = tmp_path / "mine"
    rc = cli.main(["design", "--target", str(ROOT / "resources/targets/hook.csv"), "--kind", "path", "--rows", "12",
                   "--n-phi", "8", "--out", str(out), "--cell-table", str(tables_dir / "cell_strains.csv"),
                   "--ring-table", str(tables_dir / "ring.csv"), "--config", str(fast_config_file),
                   "--methods", "nelder-mead,differential-evolution", "--log", str(tmp_path / "d.log")])
    assert rc == 0
    assert "kept" in capsys.readouterr().out
    rows, s = _check_outputs(out, out / "hook", "path", 12, 8)
    assert set(s["objectives"]) == {"nelder-mead", "differential-evolution"}
    assert "iteration" in (tmp_path / "d.log").read_text() or "objective" in (tmp_path / "d.log").read_text()


def test_cli_refuses_bad_requests(tables_dir, tmp_path, fast_config_file, capsys):
    base = ["design", "--out", str(tmp_path / "o"), "--config", str(fast_config_file),
            "--cell-table", str(tables_dir / "cell_strains.csv"), "--ring-table", str(tables_dir / "ring.csv")]
    jar = ["--target", str(ROOT / "resources/targets/jar.csv"), "--kind", "axisymmetric"]
    with pytest.raises(SystemExit) as e:
        cli.main(base + jar + ["--rows", "0", "--n-phi", "25"])
    assert e.value.code == 2 and "minimum 1" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main(base + jar + ["--rows", "3", "--n-phi", "2"])
    assert "minimum 3" in capsys.readouterr().err
    assert cli.main(base + ["--target", str(tmp_path / "none.csv"), "--kind", "axisymmetric", "--rows", "3",
                            "--n-phi", "25"]) == 2
    assert "target file" in capsys.readouterr().err
    assert cli.main(base + ["--target", str(ROOT / "resources/targets/hook.csv"), "--kind", "path", "--rows", "3",
                            "--n-phi", "16"]) == 2
    assert "--n-phi 8" in capsys.readouterr().err
    # a profile given as a path target: refused with the file's line
    assert cli.main(base + ["--target", str(ROOT / "resources/targets/jar.csv"), "--kind", "path", "--rows", "3",
                            "--n-phi", "8"]) == 2
    assert "line" in capsys.readouterr().err
    assert cli.main(base + jar + ["--rows", "3", "--n-phi", "25", "--methods", "simplex"]) == 2
    assert "known optimisers" in capsys.readouterr().err
