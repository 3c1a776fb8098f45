"""Slit layout and the refusal of impossible cells."""

import numpy as np
import pytest

from kirigami.geometry.sheet import GeometryError, Sheet, check_cell, sheet_slits, unit_cell

L, H, D1, D2, B = 12.0, 6.0, 0.36, 0.36, 0.3


def test_slit_lengths_leave_the_hinges_delta1_and_delta2():
    slits = sheet_slits(unit_cell(L, H, D1, D2, B))
    h = [s for s in slits if s.kind == "h"]
    v = [s for s in slits if s.kind == "v"]
    assert all(s.length == pytest.approx(L - B - 2 * D1) for s in h)
    assert all(s.length == pytest.approx(H - B - 2 * D2) for s in v)
    # the ligament between the middle horizontal slit's right tip and the vertical slit on x = L
    mid = [s for s in h if np.isclose(s.y0, H / 2) and 0 < s.centre[0] < L][0]
    assert (L - B / 2) - (max(mid.x0, mid.x1) + B / 2) == pytest.approx(D1)
    # and between the vertical slit centred on (L/2, 0) and the horizontal slit centred on (L/2, H/2)
    low = [s for s in v if np.isclose(s.x0, L / 2) and np.isclose(s.centre[1], 0.0)][0]
    assert (H / 2 - B / 2) - (max(low.y0, low.y1) + B / 2) == pytest.approx(D2)


def test_periodic_images_are_present():
    slits = sheet_slits(unit_cell(L, H, D1, D2, B))
    centres = {(round(s.centre[0], 9), round(s.centre[1], 9), s.kind) for s in slits}
    # horizontal slits on the corners, vertical ones on the mid-edges, each with its image
    for c in [(0, 0, "h"), (L, 0, "h"), (0, H, "h"), (L, H, "h"), (0, H / 2, "v"), (L, H / 2, "v"), (L / 2, 0, "v"), (L / 2, H, "v")]:
        assert c in centres


def test_ring_cells_keep_their_own_delta1():
    sheet = Sheet(L=L, b=B, delta2=D2, H=np.array([H]), delta1=np.array([[2.16, 0.48, 0.48, 0.48]]))
    slits = sheet_slits(sheet)
    mid0 = [s for s in slits if s.kind == "h" and np.isclose(s.y0, H / 2) and 0 < s.centre[0] < L][0]
    mid1 = [s for s in slits if s.kind == "h" and np.isclose(s.y0, H / 2) and L < s.centre[0] < 2 * L][0]
    assert mid0.length == pytest.approx(L - B - 2 * 2.16)
    assert mid1.length == pytest.approx(L - B - 2 * 0.48)


@pytest.mark.parametrize(
    "kw, name",
    [
        (dict(delta1=5.9), "delta1"),  # slit no longer than its width
        (dict(delta2=2.9), "delta2"),
        (dict(H=0.9), "delta2"),  # too short a cell for its vertical slit
        (dict(b=-0.1), "b"),
        (dict(delta1=0.0), "delta1"),
        (dict(L=float("nan")), "L"),
    ],
)
def test_impossible_cells_are_refused_with_the_parameter_named(kw, name):
    args = dict(L=L, H=H, delta1=D1, delta2=D2, b=B) | kw
    with pytest.raises(GeometryError, match=rf"^{name}"):
        check_cell(**args)
