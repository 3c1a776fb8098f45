"""Path designs with straight (uniform) rows: the uniform row's forward model, straight targets designed
with no turning at any reachable length, an arc between straight parts designed without stray turns, the
length reach of the rows and the sheet of a uniform row."""

import math

import numpy as np
import pytest

from design_tables import fast_config, write_cell_table, write_ring_table
from kirigami.design.designs import build_design
from kirigami.design.problems import PathProblem
from kirigami.design.settings import DesignSpec
from kirigami.design.summary import length_reach, reach_warnings
from kirigami.design.turning import path_measures, turning_variation
from kirigami.inputs.sections import Geometry
from kirigami.inputs.tables import load_cell_table, load_ring_table
from kirigami.inputs.targets import Target

L = 12.0
GEOMETRY = fast_config()["geometry"]


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    return (load_cell_table(write_cell_table(d / "cells.csv")),
            load_ring_table(write_ring_table(d / "ring.csv"), 0.5, 0.18))


def _spec(n_rows: int) -> DesignSpec:
    cfg = fast_config()
    cfg["designs"]["optimisers"]["methods"] = ["lbfgsb-multistart"]
    cfg["designs"]["optimisers"]["lbfgsb_starts"] = 2
    return DesignSpec.from_config("t", "path", n_rows, 8, cfg)


def _line(length: float) -> Target:
    return Target("path", np.array([[0.0, 0.0], [0.0, length]]), "straight line")


def _arc_target(shank: float, radius: float, angle: float, end: float) -> Target:
    """A straight shank along +z, an arc of ``radius`` turning ``angle`` towards +x, a straight end."""
    t = np.linspace(0.0, angle, 60)[1:]
    arc = np.column_stack([radius * (1 - np.cos(t)), shank + radius * np.sin(t)])
    tip = arc[-1] + end * np.array([np.sin(angle), np.cos(angle)])
    return Target("path", np.vstack([[0.0, 0.0], [0.0, shank], arc, tip]), "arc between straights")


def test_uniform_row_reproduces_the_cell_table_and_does_not_turn(tables):
    cells, ring = tables
    p = PathProblem(_line(50.0), ring, 5, 8, L, cells)
    d = np.array([0.02, 0.05, 0.1, 0.137, 0.18])
    u = p.encode_straight(d)
    pred = p.predict(u)
    ez, ep = cells.strains(np.full(5, 0.5), d)
    assert pred["straight"].all()
    np.testing.assert_allclose(pred["delta1_over_L"], d, atol=1e-12)
    np.testing.assert_allclose(pred["eps_z"], ez, rtol=1e-12)
    np.testing.assert_allclose(pred["eps_phi"], ep, rtol=1e-12)
    np.testing.assert_array_equal(pred["beta_rad"], 0.0)
    np.testing.assert_array_equal(pred["theta_rad"], 0.0)
    np.testing.assert_allclose(pred["h_mm"], 6.0 * (1 + ez))
    assert (pred["stiff_column"] == -1).all()


def test_the_row_variable_is_continuous_through_both_kinds(tables):
    cells, ring = tables
    p = PathProblem(_line(50.0), ring, 1, 8, L, cells)
    u = np.linspace(0.0, 1.0, 4001)[:, None]
    pred = p.predict(u)
    h, beta = pred["h_mm"][:, 0], pred["beta_rad"][:, 0]
    assert np.max(np.abs(np.diff(h))) < 1e-2 and np.max(np.abs(np.diff(beta))) < 1e-3
    assert h[2000] == pytest.approx(6.0 * (1 + cells.strains(0.5, 0.02)[0]))      # s = 0: the softest straight row
    assert beta[0] == pytest.approx(-ring.dtheta_max) and beta[-1] == pytest.approx(ring.dtheta_max)
    assert pred["straight"][1000:3001, 0].all() and not pred["straight"][:999, 0].any()


@pytest.mark.parametrize("fraction", [0.0, 0.3, 0.5, 1.0])
def test_a_straight_target_has_no_turning_row_at_any_reachable_length(tables, fraction):
    cells, ring = tables
    n = 8
    p0 = PathProblem(_line(1.0), ring, n, 8, L, cells)
    lo, hi = p0.length_range()
    length = lo + fraction * (hi - lo)
    spec = _spec(n)
    design = build_design(spec, _line(length), cells, ring)
    pred = design.prediction
    assert np.all(np.abs(pred["beta_rad"]) < 1e-3)
    assert pred["length_mm"] == pytest.approx(length, abs=1e-3)
    assert design.objective < 1e-3


def test_an_arc_between_straights_turns_only_on_the_arc(tables):
    cells, ring = tables
    # curvature 1/60 mm: a ring of h ~ 8 mm turns ~0.13 rad of its 0.15
    target = _arc_target(30.0, 60.0, 0.8, 30.0)
    n = 15
    spec = _spec(n)
    reach = length_reach(target, n, ring, cells, L)
    assert reach["within"]
    design = build_design(spec, target, cells, ring)
    m = path_measures(design.problem, design.u)
    assert len(m["rows_on_straight_parts"]) >= 4
    assert m["max_turn_on_straight_parts_rad"] <= 0.1 * ring.dtheta_max
    assert m["tip_direction_error_rad"] < 0.01
    assert design.smoothness["objective_after_mm"] <= design.smoothness["objective_before_mm"] + 0.1 + 1e-9
    # the regulariser is the total variation of the turning, padded with straight rows
    beta = design.prediction["beta_rad"] / ring.dtheta_max
    assert turning_variation(design.problem, design.u) == pytest.approx(np.abs(np.diff(np.r_[0, beta, 0])).sum())


def test_a_zig_zag_costs_turning_variation(tables):
    cells, ring = tables
    p = PathProblem(_line(50.0), ring, 4, 8, L, cells)
    b = ring.dtheta_max
    assert turning_variation(p, p.encode(np.array([b, -b, -b, b]))) == pytest.approx(6.0)
    assert turning_variation(p, p.encode_straight(np.full(4, 0.05))) == 0.0
    assert turning_variation(p, p.encode(np.array([b, -b, -b, b])), smoothing=0.1) < 6.0


def test_the_length_reach_is_stated_with_the_rows_that_fit(tables):
    cells, ring = tables
    spec = _spec(10)
    h_lo = 6.0 * (1 + cells.strains(0.5, 0.18)[0].item())
    h_hi = 6.0 * (1 + cells.strains(0.5, 0.02)[0].item())
    r = length_reach(_line(500.0), 10, ring, cells, L)
    np.testing.assert_allclose(r["length_range_mm"], [10 * h_lo, 10 * h_hi])
    assert not r["within"] and r["rows_that_fit"] == [math.ceil(500 / h_hi), math.floor(500 / h_lo)]
    (w,) = reach_warnings(spec, _line(500.0), cells, ring)
    assert "outside" in w and f"n_z in [{math.ceil(500 / h_hi)}, {math.floor(500 / h_lo)}]" in w
    assert reach_warnings(spec, _line(10 * (h_lo + h_hi) / 2), cells, ring) == []
    # without a cell table the rows are the paper's rings: a shorter reach
    assert length_reach(_line(500.0), 10, ring, None, L)["length_range_mm"][1] < 10 * h_hi


def test_a_uniform_row_is_cut_without_a_stiff_cell(tables):
    cells, ring = tables
    spec = _spec(3)
    design = build_design(spec, _line(3 * 6.0 * (1 + cells.strains(0.5, 0.08)[0].item())), cells, ring)
    sheet = design.sheet(Geometry.from_config(GEOMETRY), 0.18)
    d = design.prediction["delta1_over_L"]
    for j in range(3):
        np.testing.assert_allclose(sheet.delta1[j], d[j] * L)
    assert (design.rows()["row"] == "uniform").all() and (design.rows()["stiff_column"] == -1).all()

