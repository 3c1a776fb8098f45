"""The ring column (issue 19) on coarse 4-cell rings: it reproduces the ring, straight rows do not bend, the
turns flip with the stiff cells; and the path check's bookkeeping of the centre line."""

import numpy as np
import pandas as pd
import pytest
import yaml

from kirigami.checks.path import PathCheckError, end_point, segment_rows, whole_path
from kirigami.checks.path_correction import corrected_rows
from kirigami.design.forward import path_rows
from kirigami.models import ring
from kirigami.models.ring_column import RingColumnError, ring_column_sheet, solve_ring_column

from coarse import coarse
from conftest import ROOT

N_PHI = 4


@pytest.fixture(scope="module")
def cfg4():
    return coarse(yaml.safe_load(open(ROOT / "config.yaml")))


def rows_of(cfg, d, stiff):
    res = solve_ring_column(cfg, [0.5] * len(d), d, stiff, N_PHI)
    assert res.record["converged"], res.record["reason"]
    return res.record["rows"]


@pytest.fixture(scope="module")
def turns(cfg4):
    """Two rows of different d with their stiff cells in column 0, and the same in the opposite column."""
    return {s: rows_of(cfg4, [0.04, 0.08], [s, s]) for s in (0, N_PHI // 2)}


def test_identical_rows_reproduce_the_single_ring(cfg4):
    r = ring.solve_ring(cfg4, 0.04, n_cells=N_PHI)
    col = rows_of(cfg4, [0.04] * 3, [0] * 3)
    # every row within a few per cent on this coarse 4-cell mesh (measured: dtheta -3.5 to -4.6 %, eps_z -3.8 %;
    # lam_phi(Y) free along the height gives eps_phi +7 %, the ring holds it constant): docs/model.md
    assert np.allclose(col["dtheta_rad"], r["dtheta_rad"], rtol=0.06)
    assert np.allclose(col["eps_z"], r["eps_z"], rtol=0.05)
    assert np.allclose(col["eps_phi"], r["eps_phi"], rtol=0.10)
    assert np.ptp(col["dtheta_rad"]) < 0.02 * r["dtheta_rad"]  # identical rows turn alike


def test_straight_rows_at_the_stiff_delta1_do_not_bend(cfg4, turns):
    stiff = cfg4["ring"]["stiff_delta1_over_L"]
    col = rows_of(cfg4, [stiff, stiff], [0, 0])
    bend = np.abs(turns[0]["dtheta_rad"]).max()  # the d = 0.04 row's; zero up to the coarse mesh's asymmetry
    assert np.all(np.abs(col["dtheta_rad"]) < 0.01 * bend)
    assert np.all(np.array(col["eps_z"]) < np.array(turns[0]["eps_z"]))  # stiff rows extend least


def test_stiff_cells_in_the_opposite_column_flip_every_turn(turns):
    a, b = np.array(turns[0]["dtheta_rad"]), np.array(turns[N_PHI // 2]["dtheta_rad"])
    assert np.all(a > 1e-3)  # towards the stiff cell, the softer row more
    assert a[0] > a[1]
    assert b.sum() == pytest.approx(-a.sum(), rel=0.02)  # the whole column's turn flips to 1 %
    assert np.allclose(b, -a, rtol=0.12)  # each row's to the coarse meshes' asymmetry (measured 7-9 %)
    # the column's mean extension is the same (each row's to the meshes' asymmetry, measured 6 %)
    assert np.mean(turns[0]["eps_z"]) == pytest.approx(np.mean(turns[N_PHI // 2]["eps_z"]), rel=0.02)


def test_a_stiff_cell_off_the_bending_plane_is_refused(cfg4):
    with pytest.raises(RingColumnError, match="column 0 or n_phi/2"):
        ring_column_sheet(cfg4, [0.5, 0.5], [0.04, 0.04], [0, 1], N_PHI)
    with pytest.raises(RingColumnError, match="one value per row"):
        ring_column_sheet(cfg4, [0.5, 0.5], [0.04], [0, 0], N_PHI)


def design_rows(n=12):
    """A made-up path design: 3 straight rows, then rings turning 0.05 rad each (Eqs. 5-6 columns)."""
    beta = np.r_[np.zeros(3), np.full(n - 3, 0.05)]
    h = np.full(n, 7.0)
    x, z, theta = path_rows(h, beta)
    return pd.DataFrame({"index": np.arange(n), "H_mm": 6.0, "H_over_L": 0.5, "delta1_over_L": 0.03,
                         "row": ["uniform"] * 3 + ["ring"] * (n - 3), "stiff_column": [-1] * 3 + [0] * (n - 3),
                         "beta_rad": beta, "eps_z": h / 6.0 - 1.0, "h_mm": h, "theta_rad": theta,
                         "x_mm": x, "z_mm": z})


def checked(rows, first, stop, segment, dtheta_scale=1.0):
    seg = rows.iloc[first:stop]
    return pd.DataFrame({"segment": segment, "index": seg["index"], "row": seg["row"],
                         "dtheta_table_rad": seg.beta_rad, "dtheta_fe_mesh_rad": seg.beta_rad * dtheta_scale,
                         "eps_z_table": seg.eps_z, "eps_z_fe_mesh": seg.eps_z})


def test_the_centre_line_end_follows_eqs_5_6():
    rows = design_rows()
    p = end_point(rows.h_mm, rows.beta_rad, 0.0)
    assert p == pytest.approx([rows.x_mm.iloc[-1], rows.z_mm.iloc[-1]])
    # started after row 2 in the design's direction there, rows 3.. end where the whole line does
    q = end_point(rows.h_mm[3:], rows.beta_rad[3:], float(rows.theta_rad[3] - rows.beta_rad[3] / 2))
    assert q + [rows.x_mm[2], rows.z_mm[2]] == pytest.approx(p)


def test_whole_path_end_error_is_zero_when_the_fe_agrees_and_grows_with_the_bulk_ratio():
    rows = design_rows()
    same = pd.concat([checked(rows, 2, 5, "junction"), checked(rows, 6, 8, "curl")])
    assert whole_path(rows, same, "curl")["end_error_mm"] == pytest.approx(0.0, abs=1e-9)
    more = pd.concat([checked(rows, 2, 4, "junction"), checked(rows, 6, 8, "curl", 1.1)])
    w = whole_path(rows, more, "curl")
    assert w["bulk_dtheta_ratio"] == pytest.approx(1.1)  # taken by rows 4-5 and 8-11 too
    assert w["end_error_mm"] > 1.0


def test_a_segment_outside_the_path_rows_names_its_key():
    with pytest.raises(PathCheckError, match=r"path_check.segments.hook.curl = \[6, 20\)"):
        segment_rows(design_rows(), 6, 20, "path_check.segments.hook.curl")


class LinearRing:
    """A stand-in ring table: ``delta1/L = 0.1 - beta`` and ``eps_z = 0.2 - beta`` for a turn ``beta``."""

    def row(self, beta):
        beta = np.asarray(beta, dtype=float)
        return 0.1 - beta, 0.2 - beta


def test_the_junction_correction_takes_the_excess_turn_off_the_segments_ring_rows():
    rows = design_rows()
    seg = checked(rows, 2, 6, "junction", 1.1)  # the FE turns 10 % more than the table in rows 2-5
    seg["delta1_over_L"] = rows.delta1_over_L.iloc[2:6]
    excess = float((seg.dtheta_fe_mesh_rad - seg.dtheta_table_rad).sum())
    new, changes = corrected_rows(rows, seg, LinearRing())
    ring_rows = [3, 4, 5]
    assert [c["index"] for c in changes] == ring_rows
    assert new.beta_rad[ring_rows].sum() == pytest.approx(rows.beta_rad[ring_rows].sum() - excess)
    assert new.delta1_over_L[ring_rows].to_numpy() == pytest.approx(0.1 - new.beta_rad[ring_rows].to_numpy())
    others = [i for i in range(len(rows)) if i not in ring_rows]
    assert new.loc[others, ["delta1_over_L", "beta_rad", "eps_z"]].equals(rows.loc[others, ["delta1_over_L", "beta_rad", "eps_z"]])
    # the corrected design's rows lie on its own centre line (Eqs. 5-6)
    assert [new.x_mm.iloc[-1], new.z_mm.iloc[-1]] == pytest.approx(end_point(new.h_mm, new.beta_rad, 0.0))
