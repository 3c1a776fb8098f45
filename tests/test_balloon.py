"""The Fig. 1e-g balloons and the non-planar centre line (kirigami.design.balloons), on the fixture tables."""

import json
from types import SimpleNamespace

import numpy as np
import pytest
import pyvista as pv

from design_tables import fast_config, fixture_cell_strains, fixture_ring, write_cell_table, write_ring_table
from kirigami.design import balloons as balloon
from kirigami.design.balloons import BalloonSettings
from kirigami.design.forward import path_rows
from kirigami.inputs.tables import load_cell_table, load_ring_table
from kirigami.pipeline import render as stage

CASES = {"fig1e": {"stiff": False, "figure": "Fig. 1e"},
         "fig1f": {"stiff": True, "first_column": 0, "columns_per_row": 0.0, "figure": "Fig. 1f"},
         "fig1g": {"stiff": True, "first_column": 0, "columns_per_row": 0.25, "figure": "Fig. 1g"}}


@pytest.fixture
def cfg():
    c = fast_config()
    c["balloons"] = {"rows": 20, "delta1_over_L": 0.03, "cases": CASES}
    return c


@pytest.fixture
def tables(tmp_path):
    cells, ring = write_cell_table(tmp_path / "cells.csv"), write_ring_table(tmp_path / "ring.csv")
    return cells, ring, load_cell_table(cells), load_ring_table(ring, 0.5, 0.18)


def test_rotation_is_a_rotation():
    Q = balloon.rotation(np.random.default_rng(1).normal(size=(5, 3)), np.linspace(-2, 2, 5))
    assert np.allclose(Q @ np.swapaxes(Q, -1, -2), np.eye(3))
    assert np.allclose(np.linalg.det(Q), 1.0)
    # about +e2 by a: e3 turns towards +e1 (the stiff cell at phi = 0)
    assert np.allclose(balloon.rotation([0, 1, 0], 0.3) @ [0, 0, 1], [np.sin(0.3), 0, np.cos(0.3)])


def test_planar_frames_reproduce_eqs_5_6():
    rng = np.random.default_rng(0)
    h, beta = rng.uniform(5, 7, 30), rng.uniform(-0.12, 0.12, 30)
    p, F = balloon.frame_path(h, np.abs(beta), np.where(beta < 0, np.pi, 0.0))
    x, z, theta = path_rows(h, beta)
    assert np.allclose(p[1:, 0], x, atol=1e-12) and np.allclose(p[1:, 2], z, atol=1e-12)
    assert np.allclose(p[:, 1], 0.0, atol=1e-12)
    # the end frame's axis is at the summed turning angle
    assert np.allclose(F[-1][:, 2], [np.sin(beta.sum()), 0.0, np.cos(beta.sum())])
    assert np.allclose(np.einsum("kij,kil->kjl", F, F), np.eye(3))


def test_bends_towards_the_stiff_cell_and_twists_when_it_moves():
    n = 12
    for phi in (0.3, np.pi / 2, 2.0):
        p, _ = balloon.frame_path(np.full(n, 6.0), np.full(n, 0.08), np.full(n, phi))
        assert np.allclose(np.arctan2(p[-1, 1], p[-1, 0]), phi)      # in the plane of the stiff cell
        assert balloon.out_of_plane(p) < 1e-9
    p, _ = balloon.frame_path(np.full(n, 6.0), np.full(n, 0.08), np.linspace(0, np.pi, n))
    assert balloon.out_of_plane(p) > 0.5
    assert np.nanmax(np.abs(balloon.torsion(p))) > 0


def test_stiff_columns():
    assert (balloon.stiff_columns({"stiff": False}, 4, 8) == -1).all()
    assert balloon.stiff_columns({"stiff": True, "first_column": 3}, 3, 8).tolist() == [3, 3, 3]
    assert balloon.stiff_columns({"stiff": True, "first_column": 6, "columns_per_row": 0.5}, 6, 8).tolist() == \
        [6, 6, 7, 7, 0, 0]


def test_the_three_balloons(cfg, tables):
    _, _, cells, ring = tables
    H = 0.5 * 12.0
    ez_c, ep_c = (float(np.ravel(v)[0]) for v in cells.strains(0.5, 0.03))  # bilinear in the fixture grid
    ez_r, dth = (np.interp(0.03, ring.delta1_over_L, v) for v in (ring.eps_z, ring.dtheta))
    assert np.isclose(ez_c, fixture_cell_strains(0.5, 0.03)[0], rtol=0.05)
    assert np.isclose(dth, fixture_ring(0.03)[1], rtol=0.05)
    settings = BalloonSettings.from_config(cfg)
    e = balloon.build_balloon("fig1e", CASES["fig1e"], settings, cells, ring)
    f = balloon.build_balloon("fig1f", CASES["fig1f"], settings, cells, ring)
    g = balloon.build_balloon("fig1g", CASES["fig1g"], settings, cells, ring)
    # (e) straight, the cell's strains
    assert np.allclose(e.p[:, :2], 0) and np.isclose(e.measures()["length_mm"], 20 * H * (1 + ez_c), rtol=1e-3)
    assert np.isclose(e.measures()["lam_phi"], 1 + ep_c, rtol=1e-3)
    # (f) planar: turns by 20 dtheta(0.03) towards +x
    mf = f.measures()
    assert np.isclose(mf["bending_angle_rad"], 20 * dth, rtol=1e-2) and mf["out_of_plane_mm"] < 1e-9
    assert np.isclose(mf["length_mm"], 20 * H * (1 + ez_r), rtol=1e-2) and f.p[-1, 0] > 0
    # (g) the same turning, out of its plane, a smaller net bend
    mg = g.measures()
    assert np.isclose(mg["total_turning_rad"], mf["total_turning_rad"])
    assert mg["out_of_plane_mm"] > 1.0 and mg["bending_angle_rad"] < mf["bending_angle_rad"]
    # the sheet: one stiff cell per row, in the right column
    s = g.sheet(settings.geometry)
    stiff = np.isclose(s.delta1, 0.18 * 12.0)
    assert stiff.sum(axis=1).tolist() == [1] * 20 and (np.argmax(stiff, axis=1) == g.columns).all()


def test_run_balloon_writes_its_files(cfg, tables, tmp_path):
    cell_path, ring_path, cells, ring = tables
    out = tmp_path / "fig1g"
    smk = SimpleNamespace(wildcards=SimpleNamespace(name="fig1g"), params=SimpleNamespace(cfg=cfg),
                          input=SimpleNamespace(cell_table=cell_path, ring_table=ring_path),
                          output=SimpleNamespace(design=out / "design.csv", summary=out / "summary.json",
                                                 pattern=out / "cut_pattern.svg", shape=out / "shape.vtp"))
    stage.balloon(smk)
    b = balloon.build_balloon("fig1g", CASES["fig1g"], BalloonSettings.from_config(cfg), cells, ring)
    for f in ("design.csv", "summary.json", "cut_pattern.svg", "shape.vtp"):
        assert (out / f).is_file()
    summ = json.loads((out / "summary.json").read_text())
    assert summ["kind"] == "balloon" and summ["stiff_columns"] == b.columns.tolist()
    assert summ["tables"]["ring"]["sha256"] and summ["measures"]["out_of_plane_mm"] > 0
    mesh = pv.read(tmp_path / "fig1g" / "shape.vtp")
    assert mesh.n_points == 21 * 48 and np.isclose(mesh.bounds[5], b.p[:, 2].max(), rtol=0.2)


def test_outside_the_ring_table_is_refused(cfg, tables, tmp_path):
    _, _, cells, ring = tables
    cfg = BalloonSettings.from_config(cfg)
    short = load_ring_table(write_ring_table(tmp_path / "short.csv", failed=[0.02]), 0.5, 0.18)
    with pytest.raises(balloon.BalloonError, match="outside the ring table"):
        balloon.build_balloon("x", CASES["fig1f"], cfg, cells, short)
    gap = load_ring_table(write_ring_table(tmp_path / "gap.csv", failed=[0.04]), 0.5, 0.18)
    with pytest.raises(balloon.BalloonError, match="failed point"):
        balloon.build_balloon("x", CASES["fig1f"], cfg, cells, gap)
    with pytest.raises(balloon.BalloonError, match="no converged strains"):
        balloon.build_balloon("x", {**CASES["fig1f"], "delta1_over_L": 0.01}, cfg, cells, ring)
    with pytest.raises(balloon.BalloonError, match="ring table"):
        balloon.build_balloon("x", CASES["fig1f"], cfg, cells, None)
