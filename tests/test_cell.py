"""The cut cell on a coarse gmsh mesh: derivatives, periodicity, symmetry, the paper's trends."""

import json
from types import SimpleNamespace

import meshio
import numpy as np
import pytest
import yaml

from kirigami.models import cell
from kirigami.geometry import sheet as geometry
from kirigami.inputs.sections import cell_params_mm
from kirigami.pipeline import cells

from coarse import coarse
from conftest import ROOT


@pytest.fixture(scope="module")
def solved(request):
    cfg = coarse(yaml.safe_load(open(ROOT / "config.yaml")))
    return cfg, {(H, d): cell.solve_cell(cfg, H, d) for H, d in [(0.5, 0.02), (0.5, 0.18), (2.0, 0.02)]}


def test_cut_cell_residual_and_tangent_match_finite_differences(cfg):
    cfg = coarse(cfg)
    prob = cell.cell_problem(cfg, cell.build_mesh(cfg, 0.5, 0.1))
    rng = np.random.default_rng(3)
    z = prob.z0 + 1e-4 * rng.standard_normal(prob.n)
    z[prob.macro] = [1.03, 0.002, 1.1]
    _, r, K = prob.assemble(z, 0.5)
    v = rng.standard_normal(prob.n)
    h = 1e-7
    fd = (prob.energy(z + h * v, 0.5) - prob.energy(z - h * v, 0.5)) / (2 * h)
    assert fd == pytest.approx(r @ v, rel=1e-5)
    dr = (prob.assemble(z + h * v, 0.5)[1] - prob.assemble(z - h * v, 0.5)[1]) / (2 * h)
    assert np.linalg.norm(dr - K @ v) <= 1e-5 * np.linalg.norm(K @ v)


def test_tangent_is_symmetric(cfg):
    """The assembler stores the upper triangle only: that is exact because every element tangent is symmetric."""
    cfg = coarse(cfg)
    prob = cell.cell_problem(cfg, cell.build_mesh(cfg, 1.0, 0.06))
    z = prob.z0 + 1e-3 * np.random.default_rng(0).standard_normal(prob.n)
    z[prob.macro] = [1.1, 0.01, 1.05]
    ze = np.append(z, 0.0)
    for term in prob.terms:
        K_e = term.assemble(ze)[2]
        assert np.abs(K_e - K_e.transpose(0, 2, 1)).max() <= 1e-12 * np.abs(K_e).max(), term.name
    K = prob.assemble(z, 1.0)[2].full()
    assert abs(K - K.T).max() == 0.0


def test_plastic_area_is_the_cell_less_its_slits(cfg):
    cfg = coarse(cfg)
    sm = cell.build_mesh(cfg, 1.0, 0.1)
    prob = cell.cell_problem(cfg, sm)
    p = cell_params_mm(cfg, 1.0, 0.1)
    slits = geometry.sheet_slits(geometry.unit_cell(p["L"], p["H"], p["delta1"], p["delta2"], p["b"]))
    # each slit image inside the cell: the cell holds exactly two whole slits' worth of area
    slit_area = 2 * (slits[0].area() + slits[1].area())
    assert prob.plastic.dx.sum() == pytest.approx(p["L"] * p["H"] - slit_area, rel=5e-3)
    assert prob.coat.dx.sum() == pytest.approx(p["L"] * p["H"], rel=1e-12)


def test_cells_converge_with_the_papers_signs_and_order(solved):
    _, rec = solved
    for r in rec.values():
        assert r["converged"], r["reason"]
        assert r["eps_phi"] > 0 and r["eps_z"] > 0
        # the cell is mirror-symmetric: no macro shear beyond the mesh's asymmetry
        assert abs(r["gamma"]) < 1e-3 * max(r["eps_phi"], r["eps_z"])
    # a balloon of delta1/L = 0.03-ish, H/L = 0.5 cells mostly elongates
    assert rec[(0.5, 0.02)]["eps_z"] > 3 * rec[(0.5, 0.02)]["eps_phi"]
    # axial strain falls as delta1/L grows; hoop strain grows with H/L
    assert rec[(0.5, 0.18)]["eps_z"] < 0.5 * rec[(0.5, 0.02)]["eps_z"]
    assert rec[(2.0, 0.02)]["eps_phi"] > 3 * rec[(0.5, 0.02)]["eps_phi"]
    # and falls as H/L grows
    assert rec[(2.0, 0.02)]["eps_z"] < rec[(0.5, 0.02)]["eps_z"]


def test_load_path_is_monotone_and_ends_at_the_answer(solved):
    cfg, rec = solved
    r = rec[(2.0, 0.02)]
    P = [s["Pbar_N_per_mm"] for s in r["path"]]
    e = [s["eps_phi"] for s in r["path"]]
    assert np.all(np.diff(P) > 0) and np.all(np.diff(e) > 0)
    assert P[-1] == pytest.approx(cfg["load"]["Pbar_N_per_mm"])
    assert e[-1] == r["eps_phi"]


def test_a_failed_solve_is_flagged_not_written_as_a_number(cfg):
    cfg = coarse(cfg)
    cfg["solver"] = {**cfg["solver"], "newton_max_iter": 2, "max_cutbacks": 1, "load_steps": 1}
    r = cell.solve_cell(cfg, 2.0, 0.02)
    assert not r["converged"]
    assert r["eps_phi"] is None and r["eps_z"] is None
    assert r["reason"] and r["load_reached"] < 1.0


def test_superlu_and_pardiso_give_the_same_cell(cfg):
    """Both linear solvers read the assembler's symmetric tangent (SuperLU through its full matrix)."""
    pytest.importorskip("pypardiso")
    cfg = coarse(cfg)
    sm = cell.build_mesh(cfg, 1.0, 0.1)
    out = {}
    for solver in ("superlu", "pardiso"):
        c = {**cfg, "solver": {**cfg["solver"], "linear_solver": solver}}
        out[solver] = cell.solve_cell(c, 1.0, 0.1, sheet_mesh=sm)
        assert out[solver]["converged"] and out[solver]["linear_solver"] == solver
    for k in ("eps_phi", "eps_z"):
        assert out["superlu"][k] == pytest.approx(out["pardiso"][k], rel=1e-7, abs=1e-10)


def test_the_field_rule_writes_the_record_and_the_displaced_mesh(cfg, tmp_path):
    """The cell_field rule: the cell meshed and solved in the job, its record (as cell_point's) and its VTU."""
    cfg = coarse(cfg)
    wildcards = SimpleNamespace(H="1.000", d="0.100")
    out = SimpleNamespace(json=tmp_path / "cell.json", vtu=tmp_path / "cell.vtu")
    cells.cell_field(SimpleNamespace(params=SimpleNamespace(cfg=cfg), wildcards=wildcards, output=out))
    record = json.loads(out.json.read_text())
    assert record["converged"] and record["H_over_L"] == 1.0 and record["interface_law"] == cfg["interface"]["law"]
    vtu = meshio.read(out.vtu)
    assert set(vtu.point_data) == {"u_plastic", "u_elastomer"}
    assert vtu.cell_data["plastic"][0].sum() == np.count_nonzero(cell.build_mesh(cfg, 1.0, 0.1).plastic)
    # the elastomer's mean hoop displacement gradient is the record's strain: u_x(x = L) - u_x(x = 0) = eps_phi L
    L = cfg["geometry"]["L_mm"]
    x, u = vtu.points[:, 0], vtu.point_data["u_elastomer"][:, 0]
    right, left = np.isclose(x, L), np.isclose(x, 0.0)
    assert u[right].mean() - u[left].mean() == pytest.approx(record["eps_phi"] * L, rel=1e-6)
