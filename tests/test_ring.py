"""The ring's bending kinematics on a coarse 4-cell ring: symmetry and sign of the tilt."""

import pytest
import yaml

from kirigami.models import cell
from kirigami.models import ring

from coarse import coarse
from conftest import ROOT


@pytest.fixture(scope="module")
def cfg4():
    return coarse(yaml.safe_load(open(ROOT / "config.yaml")))


@pytest.fixture(scope="module")
def rings(cfg4):
    kw = dict(n_cells=4)
    return {
        "uniform": ring.solve_ring(cfg4, 0.04, stiff_d1_over_L=0.04, **kw),
        "stiff0": ring.solve_ring(cfg4, 0.04, stiff_at=0, **kw),
        "stiff2": ring.solve_ring(cfg4, 0.04, stiff_at=2, **kw),
    }


def test_identical_cells_do_not_bend_and_match_the_unit_cell(cfg4, rings):
    u = rings["uniform"]
    assert u["converged"]
    # zero up to the coarse mesh's asymmetry: a hundredth of what one stiff cell gives
    assert abs(u["dtheta_rad"]) < 0.01 * abs(rings["stiff0"]["dtheta_rad"])
    c = cell.solve_cell(cfg4, 0.5, 0.04)
    assert u["eps_z"] == pytest.approx(c["eps_z"], rel=0.01)
    assert u["eps_phi"] == pytest.approx(c["eps_phi"], rel=0.01)


def test_stiff_cell_bends_the_ring_towards_itself_and_flips_with_it(rings):
    a, b = rings["stiff0"], rings["stiff2"]
    assert a["converged"] and b["converged"]
    assert a["dtheta_rad"] > 1e-3
    assert b["dtheta_rad"] == pytest.approx(-a["dtheta_rad"], rel=0.05)
    # the stiff cell shortens the ring on average
    assert a["eps_z"] < rings["uniform"]["eps_z"]
