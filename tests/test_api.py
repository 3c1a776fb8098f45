"""The public API of ``kirigami`` (``__all__``): a notebook user designs a balloon and cuts it."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

import kirigami as kg
from design_tables import fast_config, fixture_cell_strains, write_cell_table


def test_every_public_name_resolves_and_nothing_else_does():
    for name in kg.__all__:
        assert getattr(kg, name) is not None, name
    assert set(kg.__all__) <= set(dir(kg))
    with pytest.raises(AttributeError, match="no attribute 'solve_everything'"):
        kg.solve_everything  # noqa: B018


def test_a_notebook_designs_a_profile_the_table_can_reach_and_cuts_it(tmp_path):
    """A target made from the fixture table's own strains at known rows is met by the design: its rows
    land on the target (the optimiser recovers a design whose answer is known) and the cut file holds
    the sheet of those rows."""
    cfg = fast_config()
    cells = kg.load_cell_table(write_cell_table(tmp_path / "cells.csv"))
    spec = kg.DesignSpec.from_config("api", "axisymmetric", 4, 25, cfg)
    H_over_L, d_over_L = np.array([1.0, 1.5, 1.5, 1.0]), np.array([0.06, 0.04, 0.04, 0.06])
    eps_z, eps_phi = fixture_cell_strains(H_over_L, d_over_L)
    h = H_over_L * spec.L * (1 + eps_z)
    z = np.r_[0.0, np.cumsum(h)]
    r = spec.R * (1 + eps_phi)
    zc = 0.5 * (z[:-1] + z[1:])
    profile = np.c_[np.r_[r[0], r, r[-1]], np.r_[0.0, zc, z[-1]]]
    path = tmp_path / "target.csv"
    path.write_text("r,z\n" + "\n".join(f"{a:.9f},{b:.9f}" for a, b in profile))
    target = kg.load_target(path, "axisymmetric")
    design = kg.build_design(spec, target, cells, None)
    assert isinstance(design, kg.Design)
    assert design.runs[design.best].objective < 0.05  # mm, summed over the rows and the height
    rows = design.rows()
    assert len(rows) == 4
    out = tmp_path / "cut.svg"
    slits = kg.write_svg(design.sheet(spec.geometry), out)
    assert slits > 0 and ET.parse(out).getroot().tag.endswith("svg")
