"""Pressure as a design variable (issue 17): load paths recorded at stops, tables at any pressure, the
``--pressure`` request, and the two-shape design."""

import numpy as np
import pandas as pd
import pytest
import yaml

from kirigami.design.optimisers import OptimiserSettings
from kirigami.design.problems import AxisymmetricProblem
from kirigami.design.two_shape import design_two_shape, load_path_spread, two_shape_problem
from kirigami.fem.newton import NewtonSettings, load_stops, solve_path
from kirigami.inputs.config import ConfigError, check_config
from kirigami.inputs.pressure_tables import PressureError, cell_table_at, frame_at, ring_table_at
from kirigami.inputs.tables import CellTable
from kirigami.inputs.targets import Target
from kirigami.models import cell
from kirigami.models.load_path import path_table
from kirigami.pipeline.request import RequestError, resolve_request

from coarse import coarse
from conftest import ROOT
from design_tables import D_GRID, H_GRID, fixture_cell_strains, fixture_ring, write_cell_table, write_ring_table

FRACTIONS = (0.25, 0.5, 0.75, 1.0)
PBAR = 0.3056


def fixture_exponent(H_over_L, delta1_over_L):
    """Load-path shape of the fixture: ``eps(f) = eps(1) f^p``, ``p`` from 0.7 (tall soft cells stiffen)
    to 1.0 (short stiff cells are linear): the spread between the load paths that two shapes need."""
    s = (np.asarray(H_over_L) - 0.5) / 1.5
    a = (np.asarray(delta1_over_L) - 0.02) / 0.16
    return 0.7 + 0.3 * (1 - s) * (0.5 + 0.5 * a)


def write_path_tables(folder, fractions=FRACTIONS):
    """Fixture one-pressure tables and their load-path tables beside them (cell and ring)."""
    cell_csv, ring_csv = write_cell_table(folder / "cell_strains.csv"), write_ring_table(folder / "ring.csv")
    H, D = np.meshgrid(H_GRID, D_GRID, indexing="ij")
    ez, ep = fixture_cell_strains(H, D)
    p = fixture_exponent(H, D)
    lines = [pd.DataFrame({"H_over_L": H.ravel(), "delta1_over_L": D.ravel(), "Pbar_N_per_mm": f * PBAR,
                           "load_fraction": f, "eps_z": (ez * f**p).ravel(), "eps_phi": (ep * f**p).ravel(),
                           "gamma": 0.0, "converged": True}) for f in fractions]
    pd.concat(lines).to_csv(folder / "cell_strains_path.csv", index=False)
    rz, rt = fixture_ring(D_GRID)
    lines = [pd.DataFrame({"delta1_over_L": D_GRID, "Pbar_N_per_mm": f * PBAR, "load_fraction": f, "eps_z": rz * f,
                           "eps_phi": 0.05 * f, "gamma": 0.0, "dtheta_rad": rt * f**1.5, "converged": True})
             for f in fractions]
    pd.concat(lines).to_csv(folder / "ring_path.csv", index=False)
    return cell_csv, ring_csv


# --------------------------------------------------------------------------- the solver's stops


class Quartic:
    """``Pi = sum(z^2/2 + z^4/4) - load b.z``: a stiffening spring per unknown; ``z(load)`` is monotone."""

    force_scale = 1.0

    def __init__(self, n=3):
        self.b = np.linspace(1.0, 2.0, n)

    def energy(self, z, load):
        return float(np.sum(z**2 / 2 + z**4 / 4) - load * self.b @ z)

    def assemble(self, z, load):
        import scipy.sparse as sp
        return self.energy(z, load), z + z**3 - load * self.b, sp.diags(1 + 3 * z**2).tocsr()


def test_the_ramp_lands_on_every_stop_converged_to_the_full_tolerance():
    prob = Quartic()
    s = NewtonSettings(rtol=1e-10, path_rtol=1e-4, load_steps=1, linear_solver="superlu")
    path = solve_path(prob, np.zeros(3), s, stops=(0.3, 0.6))
    stops = [st for st in path.steps if st["stop"]]
    assert [st["load"] for st in stops] == pytest.approx([0.3, 0.6, 1.0], abs=1e-14)
    assert all(st["residual"] <= 1e-10 * 1.5 for st in stops)
    # the last state is the one of a ramp without stops, to the Newton tolerance
    plain = solve_path(prob, np.zeros(3), s)
    assert np.allclose(path.z, plain.z, atol=1e-9)
    with pytest.raises(ValueError, match=r"\(0, 1\]"):
        load_stops([0.0, 0.5])


@pytest.fixture(scope="module")
def coarse_paths():
    cfg = coarse(yaml.safe_load(open(ROOT / "config.yaml")))
    mesh = cell.build_mesh(cfg, 2.0, 0.04)
    one = cell.point_state(cfg, 2.0, 0.04, mesh).record
    path = cell.point_state(cfg, 2.0, 0.04, mesh, stops=(0.25, 0.5, 0.75)).record
    direct = cell.point_state({**cfg, "load": {**cfg["load"], "Pbar_N_per_mm": 0.375 * cfg["load"]["Pbar_N_per_mm"]}},
                              2.0, 0.04, mesh).record
    return cfg, one, path, direct


def test_a_cell_path_ends_at_the_one_pressure_value_and_grows_monotonically(coarse_paths):
    cfg, one, path, _ = coarse_paths
    assert path["converged"]
    for k in ("eps_phi", "eps_z"):
        assert path[k] == pytest.approx(one[k], abs=1e-9)
    table = path_table([path], ("H_over_L", "delta1_over_L"), ("eps_z", "eps_phi", "gamma"), (0.25, 0.5, 0.75),
                       cfg["load"]["Pbar_N_per_mm"])
    assert len(table) == 4 and table["converged"].all()
    assert table["Pbar_N_per_mm"].iloc[-1] == pytest.approx(cfg["load"]["Pbar_N_per_mm"])
    # pressure inflates the cell: both strains grow along the path
    assert np.all(np.diff(table["eps_phi"]) > 0) and np.all(np.diff(table["eps_z"]) > 0)
    assert table["eps_phi"].iloc[-1] == path["eps_phi"]


def test_interpolation_in_Pbar_is_within_its_stated_error_of_a_direct_solve(coarse_paths):
    cfg, _, path, direct = coarse_paths
    table = path_table([path], ("H_over_L", "delta1_over_L"), ("eps_z", "eps_phi", "gamma"), (0.25, 0.5, 0.75),
                       cfg["load"]["Pbar_N_per_mm"])
    mid = frame_at(table, ("H_over_L", "delta1_over_L"), 0.375 * cfg["load"]["Pbar_N_per_mm"], "test")
    for k in ("eps_phi", "eps_z"):
        # stated in docs/model.md: linear in Pbar between recorded pressures a quarter of Pbar apart is within
        # 5 % of the strain at the midpoint (the load paths curve gently)
        assert float(mid[k].iloc[0]) == pytest.approx(direct[k], rel=0.05)
        assert float(mid[k].iloc[0]) != pytest.approx(direct[k], rel=1e-6)  # an interpolation, not a lookup


def test_a_failed_ramp_leaves_its_unreached_pressures_unconverged():
    rec = {"H_over_L": 1.0, "delta1_over_L": 0.1, "converged": False,
           "path": [{"Pbar_N_per_mm": 0.25 * PBAR, "stop": True, "eps_z": 0.01, "eps_phi": 0.02}]}
    t = path_table([rec], ("H_over_L", "delta1_over_L"), ("eps_z", "eps_phi"), FRACTIONS, PBAR)
    assert t["converged"].tolist() == [True, False, False, False]
    assert t["eps_phi"].isna().tolist() == [False, True, True, True]


# --------------------------------------------------------------------------- tables at a pressure


def test_tables_at_a_pressure_are_exact_at_the_grid_and_linear_between(tmp_path):
    cell_csv, ring_csv = write_path_tables(tmp_path)
    path = tmp_path / "cell_strains_path.csv"
    at = cell_table_at(path, 0.5 * PBAR)
    ez, ep = fixture_cell_strains(1.0, 0.1)
    f = 0.5 ** fixture_exponent(1.0, 0.1)
    assert at.strains(1.0, 0.1)[1] == pytest.approx(ep * f, rel=1e-12)
    mid = cell_table_at(path, 0.625 * PBAR)
    lo, hi = at.strains(1.0, 0.1)[1], cell_table_at(path, 0.75 * PBAR).strains(1.0, 0.1)[1]
    assert mid.strains(1.0, 0.1)[1] == pytest.approx(0.5 * (lo + hi), rel=1e-12)
    ring = ring_table_at(tmp_path / "ring_path.csv", 0.5 * PBAR, 0.5, 0.18)
    assert ring.dtheta_max == pytest.approx(0.15 * 0.5**1.5, rel=1e-12)
    # the deflated state below the lowest recorded pressure, only when asked for
    low = cell_table_at(path, 0.125 * PBAR, from_zero=True)
    assert low.strains(1.0, 0.1)[1] == pytest.approx(0.5 * ep * 0.25 ** fixture_exponent(1.0, 0.1), rel=1e-12)
    with pytest.raises(PressureError, match=r"outside the load path .* 0\.0764 to 0\.3056 N/mm"):
        cell_table_at(path, 0.125 * PBAR)
    with pytest.raises(PressureError, match="nothing is extrapolated"):
        cell_table_at(path, 1.01 * PBAR)


def test_a_point_that_failed_at_one_end_is_not_interpolated(tmp_path):
    write_path_tables(tmp_path)
    path = tmp_path / "cell_strains_path.csv"
    df = pd.read_csv(path)
    bad = np.isclose(df.H_over_L, 1.0) & np.isclose(df.delta1_over_L, 0.1) & np.isclose(df.load_fraction, 0.75)
    df.loc[bad, ["eps_z", "eps_phi"]] = np.nan
    df.loc[bad, "converged"] = False
    df.to_csv(path, index=False)
    assert np.isfinite(cell_table_at(path, 0.5 * PBAR).strains(1.0, 0.1)[1])
    assert np.isnan(cell_table_at(path, 0.625 * PBAR).strains(1.0, 0.1)[1])


def test_a_design_request_at_a_pressure_reads_the_load_paths_and_refuses_outside(tmp_path):
    cell_csv, _ = write_path_tables(tmp_path)
    target = tmp_path / "profile.csv"
    z = np.linspace(0.0, 100.0, 21)
    pd.DataFrame({"r": 52.0 + 3.0 * np.sin(z / 100 * np.pi), "z": z}).to_csv(target, index=False)
    req = resolve_request(target, rows=8, n_phi=25, cell_table=cell_csv, pressure_kPa=4.0)
    R = 25 * 12.0 / (2 * np.pi)
    assert req.spec.Pbar_N_per_mm == pytest.approx(4.0e-3 * R)
    assert str(req.loaded.tables["cell"][0]).endswith("cell_strains_path.csv")
    assert any("4 kPa" in n for n in req.notes)
    with pytest.raises(RequestError, match=r"--pressure 9: with n_phi = 25 .* record 1\.6 to 6\.4 kPa"):
        resolve_request(target, rows=8, n_phi=25, cell_table=cell_csv, pressure_kPa=9.0)
    with pytest.raises(RequestError, match="must be > 0"):
        resolve_request(target, rows=8, n_phi=25, cell_table=cell_csv, pressure_kPa=0.0)


def test_the_two_shape_config_is_refused_outside_the_recorded_path(cfg):
    spec = {"enabled": True, "name": "t", "target_A": "resources/targets/jar.csv", "target_B": "resources/targets/jar.csv",
            "pressure_A_kPa": 3.0, "pressure_B_kPa": 6.0, "rows": 10, "n_phi": 25}
    check_config({**cfg, "two_shape": spec})
    with pytest.raises(ConfigError, match=r"two_shape.pressure_B_kPa' = 7.*recorded from 0\.8.* to 6\.4"):
        check_config({**cfg, "two_shape": {**spec, "pressure_B_kPa": 7.0}})
    with pytest.raises(ConfigError, match="two_shape.pressure_A_kPa' = 6.5 must be below"):
        check_config({**cfg, "two_shape": {**spec, "pressure_A_kPa": 6.5}})


# --------------------------------------------------------------------------- the two-shape design


def fixture_tables_at(f_A, f_B):
    """The fixture cell table at two load fractions (exact, no interpolation)."""
    H, D = np.meshgrid(H_GRID, D_GRID, indexing="ij")
    ez, ep = fixture_cell_strains(H, D)
    p = fixture_exponent(H, D)
    ok = np.ones_like(H, dtype=bool)
    return {k: CellTable(H_GRID, D_GRID, ez * f**p, ep * f**p, ok) for k, f in (("A", f_A), ("B", f_B))}


def profile_target(problem: AxisymmetricProblem, u) -> Target:
    pts = problem.profile(u)
    return Target(kind="axisymmetric", points=pts, source="forward")


def test_the_two_shape_objective_is_the_sum_of_the_one_shape_objectives():
    tables = fixture_tables_at(0.4, 1.0)
    t = Target(kind="axisymmetric", points=np.array([[40.0, 0.0], [45.0, 50.0], [40.0, 100.0]]), source="x")
    prob = two_shape_problem({"A": t, "B": t}, tables, 6, 25, 12.0)
    u = np.random.default_rng(1).uniform(size=(5, prob.n_var))
    fa = AxisymmetricProblem(t, tables["A"], 6, 25, 12.0).objective(u)
    fb = AxisymmetricProblem(t, tables["B"], 6, 25, 12.0).objective(u)
    assert prob.objective(u) == pytest.approx(fa + fb, rel=1e-12)
    assert load_path_spread(tables)["eps_phi_B_max"].ge(load_path_spread(tables)["eps_phi_B_min"]).all()


def test_a_balloon_built_at_two_pressures_is_recovered():
    tables = fixture_tables_at(0.4, 1.0)
    n = 5
    rng = np.random.default_rng(7)
    u_true = np.r_[rng.uniform(0.2, 0.8, n), rng.uniform(0.2, 0.8, n)]
    fwd = {k: AxisymmetricProblem(Target("axisymmetric", np.array([[1.0, 0.0], [1.0, 1.0]]), "x"), tables[k], n, 25, 12.0)
           for k in ("A", "B")}
    targets = {k: profile_target(p, u_true) for k, p in fwd.items()}
    prob = two_shape_problem(targets, tables, n, 25, 12.0)
    settings = OptimiserSettings.from_config({"methods": ["lbfgsb-multistart"], "seed": 2, "lbfgsb_starts": 6,
                                              "lbfgsb_maxiter": 2000})
    _, best = design_two_shape(prob, settings)
    assert best.objective < 0.05   # mm, both profiles together
    for k in ("A", "B"):
        assert prob.states[k].shape_mismatch(best.u) < 0.05
