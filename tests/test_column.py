"""The column model (DESIGN.md section 8) on coarse meshes: volume term, identical rows, two different rows."""

import numpy as np
import pandas as pd
import pytest
import yaml

from kirigami.checks.column import ColumnSettings, design_rows, summary_with_check
from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.models import cell
from kirigami.models import column
from kirigami.models.column_problem import ColumnProblem
from kirigami.models.sheet import Materials

from coarse import coarse
from conftest import ROOT

N_PHI = 25  # the jar's: R = 47.7 mm


@pytest.fixture(scope="module")
def cfgc():
    return coarse(yaml.safe_load(open(ROOT / "config.yaml")))


def _problem(cfg, H, d, **kw):
    sheet = column.column_sheet(cfg, H, d)
    return column.column_problem(cfg, sheet, N_PHI, column.build_mesh(cfg, sheet), **kw)


@pytest.fixture(scope="module")
def two_rows(cfgc):
    return _problem(cfgc, [0.5, 0.75], [0.06, 0.14])


def test_volume_term_and_total_potential_match_finite_differences(two_rows):
    prob = two_rows
    rng = np.random.default_rng(5)
    # a hoop stretch varying with height (r' != 0) and a perturbed field
    z = prob.affine_state(lambda Y: 1.1 + 0.02 * np.sin(Y / 2.0), 1.15) + 1e-4 * rng.standard_normal(prob.n)
    v = rng.standard_normal(prob.n)
    h = 1e-7
    e, g, K = prob.volume_potential(z, 0.8)
    fd = (prob.volume_potential(z + h * v, 0.8)[0] - prob.volume_potential(z - h * v, 0.8)[0]) / (2 * h)
    assert fd == pytest.approx(g @ v, rel=1e-6)
    dg = (prob.volume_potential(z + h * v, 0.8)[1] - prob.volume_potential(z - h * v, 0.8)[1]) / (2 * h)
    assert np.linalg.norm(dg - K @ v) <= 1e-5 * np.linalg.norm(K @ v)
    _, r, Kt = prob.assemble(z, 0.8)
    fd = (prob.energy(z + h * v, 0.8) - prob.energy(z - h * v, 0.8)) / (2 * h)
    assert fd == pytest.approx(r @ v, rel=1e-5)
    dr = (prob.assemble(z + h * v, 0.8)[1] - prob.assemble(z - h * v, 0.8)[1]) / (2 * h)
    assert np.linalg.norm(dr - Kt @ v) <= 1e-5 * np.linalg.norm(Kt @ v)
    ze = np.append(z, 0.0)  # the assembler keeps the upper triangle: every element tangent must be symmetric
    for term in prob.terms:
        K_e = term.assemble(ze)[2]
        assert np.abs(K_e - K_e.transpose(0, 2, 1)).max() <= 1e-10 * np.abs(K_e).max(), term.name


def test_volume_of_a_cylinder_and_the_cap_and_hoop_forces(two_rows, cfgc):
    prob = two_rows
    Pbar, W, Ht, R = cfgc["load"]["Pbar_N_per_mm"], prob.W, prob.Ht, prob.R
    lam, lam_z = 1.2, 1.1
    z = prob.affine_state(lambda Y: lam + 0 * Y, lam_z)
    assert prob.volume(z) == pytest.approx(np.pi * (R * lam) ** 2 * lam_z * Ht, rel=1e-12)
    e, g, _ = prob.volume_potential(z, 1.0)
    # the cell model's potential, -(Pbar W H/2) lam^2 lam_z
    assert e == pytest.approx(-Pbar * W * Ht / 2 * lam**2 * lam_z, rel=1e-12)
    # axial: stretching by d lam_z moves the cap by Ht d lam_z against the cap force Pbar W lam^2 / 2
    dz = prob.affine_state(lambda Y: lam + 0 * Y, lam_z + 1.0) - z
    assert g @ dz == pytest.approx(-Pbar * W * lam**2 / 2 * Ht, rel=1e-10)
    # hoop: the cell's Pbar H lam lam_z, summed over the column's height
    dl = prob.affine_state(lambda Y: lam + 1.0 + 0 * Y, lam_z) - z
    assert g @ dl == pytest.approx(-Pbar * Ht * W * lam * lam_z, rel=1e-10)
    # the rows' read-out of a uniform state
    rows = prob.rows(z)
    assert rows["eps_phi"] == pytest.approx(lam - 1, rel=1e-10)
    assert rows["eps_z"] == pytest.approx(lam_z - 1, rel=1e-8)


@pytest.fixture(scope="module")
def identical(cfgc):
    H, d = 0.5, 0.10
    c = cell.solve_cell(cfgc, H, d)
    settings = NewtonSettings.from_config(cfgc["solver"])
    out = {"cell": c}
    sheet = column.column_sheet(cfgc, [H] * 3, [d] * 3)
    sm = column.build_mesh(cfgc, sheet)
    for name, tie in (("field", False), ("tied", True)):
        p0 = column.column_problem(cfgc, sheet, N_PHI, sm)
        prob = ColumnProblem(sm, sheet, Materials.from_config(cfgc), cfgc["load"]["Pbar_N_per_mm"], N_PHI,
                                    lam_groups=np.zeros(p0.n_lam) if tie else None)
        path = solve_path(prob, prob.z0, settings)
        out[name] = (path, prob.rows(path.z))
    return out


def test_identical_rows_reproduce_the_cell(identical):
    c = identical["cell"]
    # one hoop stretch for the whole column (the cell's kinematics): the cell's strains within 1 %
    path, rows = identical["tied"]
    assert path.converged
    np.testing.assert_allclose(rows["eps_phi"], c["eps_phi"], rtol=0.01)
    np.testing.assert_allclose(rows["eps_z"], c["eps_z"], rtol=0.01)
    # lam_phi(Y) free per node pair: eps_z within 1 %, every row alike (the caps do not disturb),
    # the row-mean hoop strain higher than the cell's (lam_phi bulges between the slit levels) by under 12 %
    path, rows = identical["field"]
    assert path.converged
    np.testing.assert_allclose(rows["eps_z"], c["eps_z"], rtol=0.01)
    assert np.all(rows["eps_phi"] >= c["eps_phi"]) and np.all(rows["eps_phi"] <= 1.12 * c["eps_phi"])
    assert np.ptp(rows["eps_phi"]) < 0.01 * c["eps_phi"]


def test_two_different_rows_converge_and_keep_their_own_strains_away_from_the_junction(cfgc):
    soft, stiff = (0.5, 0.02), (0.5, 0.18)
    res = column.solve_column(cfgc, [0.5] * 4, [soft[1], soft[1], stiff[1], stiff[1]], N_PHI)
    assert res.record["converged"], res.record["reason"]
    rows = res.record["rows"]
    ez, ep = np.array(rows["eps_z"]), np.array(rows["eps_phi"])
    c_soft, c_stiff = cell.solve_cell(cfgc, *soft), cell.solve_cell(cfgc, *stiff)
    # the rows one row away from the junction: near their own cell (measured 9 % and 2 % off in eps_z)
    assert ez[0] == pytest.approx(c_soft["eps_z"], rel=0.15)
    assert ez[3] == pytest.approx(c_stiff["eps_z"], rel=0.10)
    # the junction rows share the difference: between the far rows, the soft one pulled down most
    assert ez[0] > ez[1] > ez[2] > ez[3]
    assert ep[0] > ep[1] > ep[2] > ep[3]
    assert abs(ez[1] - c_soft["eps_z"]) > abs(ez[0] - c_soft["eps_z"])


def test_summary_carries_the_column_check_distances():
    design = {"name": "jar", "objective_mm": 0.1}
    check = {"column_check_max_mm": 3.3, "column_check_rms_mm": 2.5, "converged": True, "path": [{"x": 1}]}
    out = summary_with_check(design, check)
    assert out["column_check_max_mm"] == 3.3 and out["column_check_rms_mm"] == 2.5
    assert out["objective_mm"] == 0.1 and out["column_check"]["converged"] is True
    assert "path" not in out["column_check"]
    plain = summary_with_check(design, None)
    assert plain["column_check"] is None and "column_check_max_mm" not in plain


def test_column_settings_take_a_design_s_own_mesh_factor():
    s = ColumnSettings.from_config({"designs": ["jar", "squash"], "row_ranges": {}, "mesh_factor": 1.0, "top": "flat",
                                    "reference_cells": True, "load_steps": 8, "mesh_factors": {"squash": 2.0}})
    assert s.mesh_factor_of("squash") == 2.0 and s.mesh_factor_of("jar") == 1.0
    assert s.designs == ("jar", "squash") and s.load_steps == 8 and s.top == "flat"
    assert ColumnSettings.from_config({}).mesh_factor_of("jar") == 1.0


def test_design_rows_slice_counts_z_from_the_slice_base(tmp_path):
    H, ez = np.array([10.0, 12.0, 8.0]), np.array([0.1, 0.05, 0.2])
    frame = {"index": [2, 0, 1], "H_mm": H[[2, 0, 1]], "H_over_L": [1.0, 1.0, 1.0], "delta1_over_L": [0.1] * 3,
             "eps_z": ez[[2, 0, 1]], "eps_phi": [0.1] * 3, "r_mm": [40.0] * 3, "z_mm": [30.0, 5.0, 20.0]}
    path = tmp_path / "design.csv"
    pd.DataFrame(frame).to_csv(path, index=False)
    d = design_rows(path, rows=[1, 3])
    assert d["index"].tolist() == [1, 2] and d.attrs["rows"] == [1, 3]
    np.testing.assert_allclose(d["z_mm"], np.array([20.0, 30.0]) - H[0] * (1 + ez[0]))
    with pytest.raises(ValueError, match="not inside"):
        design_rows(path, rows=[2, 5])
