"""Our plastic sheet's FE against FElupe on a coarse cell mesh (benchmarks/felupe_compare.py), not timed."""

import numpy as np
import pytest

pytest.importorskip("felupe")

from coarse import coarse  # noqa: E402

from benchmarks import felupe_compare  # noqa: E402
from kirigami.models import cell  # noqa: E402
from kirigami.models.sheet import Materials  # noqa: E402


def coarse_cell_mesh(cfg, H_over_L=1.0, d1_over_L=0.10):
    """The periodic mesh of the cell ``(H/L, delta1/L)`` at the config's (coarse) sizes."""
    return cell.build_mesh(cfg, H_over_L, d1_over_L)


def test_energy_densities_agree(cfg):
    """Our plane-stress neo-Hooke is FElupe's plane-strain NeoHookeCompressible(t mu, t lam*) (W, P, A)."""
    plastic = Materials.from_config(cfg).plastic
    assert felupe_compare.density_check(plastic) < 1e-12


@pytest.mark.parametrize("stretch", [(1.05, 0.0, 1.0), (1.0, 0.05, 0.97)])
def test_felupe_agrees(cfg, stretch):
    cfg = coarse(cfg)
    sm = coarse_cell_mesh(cfg)
    out = felupe_compare.compare(sm, cfg, stretch)
    ours, theirs = out["felupe_energy"]
    plastic = Materials.from_config(cfg).plastic
    # a nonzero stretch stores a nonzero energy (a few % strain on the plastic: far above rounding)
    assert ours > 1e-5 * plastic.t * plastic.mu * sm.width * sm.height
    assert out["felupe_energy_rel_diff"] < 1e-6
    assert out["felupe_stress_rel_diff"] < 1e-6
    assert np.linalg.norm(out["felupe_stress"][0]) > 0
    assert out["felupe_our_newton_iterations"] >= 1 and out["felupe_newton_iterations"] >= 1
