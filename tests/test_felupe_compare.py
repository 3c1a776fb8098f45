"""Our plastic sheet's FE against FElupe on a coarse cell mesh (benchmarks/felupe_compare.py), not timed."""

import numpy as np
import pytest

pytest.importorskip("felupe")

from coarse import coarse  # noqa: E402

from benchmarks import felupe_compare  # noqa: E402
from kirigami.models import cell  # noqa: E402
from kirigami.geometry import sheet as geometry  # noqa: E402
from kirigami.inputs import config as kconfig  # noqa: E402
from kirigami.geometry.mesh import mesh_sheet  # noqa: E402


def coarse_cell_mesh(cfg, H_over_L=1.0, d1_over_L=0.10):
    p = kconfig.cell_params_mm(cfg, H_over_L, d1_over_L)
    sheet = geometry.unit_cell(p["L"], p["H"], p["delta1"], p["delta2"], p["b"])
    return mesh_sheet(sheet, periodic_y=True, **cell.mesh_sizes(cfg))


def test_energy_densities_agree(cfg):
    """Our plane-stress neo-Hooke is FElupe's plane-strain NeoHookeCompressible(t mu, t lam*) (W, P, A)."""
    plastic = felupe_compare._materials(cfg).plastic
    assert felupe_compare.density_check(plastic) < 1e-12


@pytest.mark.parametrize("stretch", [(1.05, 0.0, 1.0), (1.0, 0.05, 0.97)])
def test_felupe_agrees(cfg, stretch):
    cfg = coarse(cfg)
    sm = coarse_cell_mesh(cfg)
    out = felupe_compare.compare(sm, cfg, stretch)
    ours, theirs = out["felupe_energy"]
    plastic = felupe_compare._materials(cfg).plastic
    # a nonzero stretch stores a nonzero energy (a few % strain on the plastic: far above rounding)
    assert ours > 1e-5 * plastic.t * plastic.mu * sm.width * sm.height
    assert out["felupe_energy_rel_diff"] < 1e-6
    assert out["felupe_stress_rel_diff"] < 1e-6
    assert np.linalg.norm(out["felupe_stress"][0]) > 0
    assert out["felupe_our_newton_iterations"] >= 1 and out["felupe_newton_iterations"] >= 1
