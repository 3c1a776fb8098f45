"""Strip model (Eqs. 7-8): worked example, neo-Hookean limit, derivative, branches, bad inputs."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pytest

from kirigami.fem.materials import GentMembrane
from kirigami.inputs import config as kconfig
from kirigami.models import strip, strip_calibration, strip_removal
from kirigami.models.strip import StripError
from kirigami.pipeline import figures
from kirigami.pipeline import strip as strip_stage

MU, T, R, LZ = 0.0405, 0.5, 30.56, 1.054  # MPa, mm, mm, 1 + eps_z of the paper's example
P10 = 0.01  # 10 kPa in MPa


@pytest.fixture(scope="module")
def cfg():
    return kconfig.load(kconfig.ROOT / "config.yaml")


@pytest.fixture(scope="module")
def summary(cfg):
    return strip_calibration.calibration_summary(cfg)


# ----------------------------------------------------------------- worked example


def test_worked_example(summary):
    assert abs(summary["Jm"] - 20.5) < 0.5
    assert summary["eps_phi_e"] == pytest.approx(3.59, abs=0.01)
    assert summary["eps_phi_e_config_Jm"] == pytest.approx(3.59, abs=0.01)
    assert summary["w_e_mm"] == pytest.approx(2.53, abs=0.01)
    assert summary["w_e7_mm"] == pytest.approx(2.64, abs=0.01)
    assert summary["branch"] == "monotone" and summary["n_limit_points"] == 0


def test_calibrated_Jm_reproduces_the_strain():
    Jm = strip.calibrate_Jm(P10, R, T, LZ - 1, 3.59, MU)
    sol = strip.hoop_stretch(P10, LZ, MU, Jm, T, R)
    assert sol.eps_phi == pytest.approx(3.59, abs=1e-9)
    assert sol.roots.size == 1 and sol.stable.all()
    assert strip.pressure(sol.lam_phi, LZ, MU, Jm, T, R) == pytest.approx(P10, rel=1e-10)


def test_eq8_and_row_rule():
    w = strip_removal.removed_width(1.094, 0.428, 3.59, 12.0)
    assert w == pytest.approx(2.53, abs=0.01)
    assert strip_removal.eps_total(0.428, 3.59, w, 12.0) == pytest.approx(1.094, rel=1e-12)
    assert strip_removal.w_e_row(0.03 * 12.0, 12.0) == pytest.approx(2.64, abs=1e-12)
    # the ends: no strip gives the cell's strain, a whole cell gives the strip's
    np.testing.assert_allclose(strip_removal.eps_total(0.4, 3.0, np.array([0.0, 12.0]), 12.0), [0.4, 3.0])


# ----------------------------------------------------------------- Eq. 7 itself


def p_neo_hookean(lam, lz, mu, t, r):
    """Closed form, by hand: W = mu/2 (lam^2 + lz^2 + lam^-2 lz^-2 - 3), dW/dlam = mu (lam - lam^-3 lz^-2);
    thin wall P lam r = (lam dW/dlam) t / (lam lz)  =>  P = (mu t / (r lz)) (1 - 1 / (lam^4 lz^2))."""
    return mu * t / (r * lz) * (1.0 - 1.0 / (lam**4 * lz**2))


def test_neo_hookean_limit():
    lam = np.linspace(0.98, 3.0, 50)
    np.testing.assert_allclose(strip.pressure(lam, LZ, MU, 1e6, T, R), p_neo_hookean(lam, LZ, MU, T, R), rtol=1e-4)
    np.testing.assert_allclose(strip.pressure(lam, LZ, MU, np.inf, T, R), p_neo_hookean(lam, LZ, MU, T, R), rtol=1e-14)
    for P in (0.1e-3, 0.3e-3, 0.55e-3):  # below the neo-Hookean bound mu t/(r lz) = 0.629 kPa
        lam_exact = (LZ**-2 / (1.0 - P * R * LZ / (MU * T))) ** 0.25  # the closed form inverted
        assert strip.hoop_stretch(P, LZ, MU, 1e6, T, R).lam_phi == pytest.approx(lam_exact, rel=1e-4)
        assert strip.hoop_stretch(P, LZ, MU, np.inf, T, R).lam_phi == pytest.approx(lam_exact, rel=1e-10)


def test_thin_wall_equilibrium_against_the_membrane_material():
    """Eq. 7 from the cell model's Gent membrane: P = P11 / (r lam_phi lam_z) at F = diag(lam_phi, lam_z)."""
    lam = np.linspace(1.0, 4.6, 30)
    F = np.zeros((2, 2, lam.size))
    F[0, 0], F[1, 1] = lam, LZ
    P11 = GentMembrane(mu=MU, Jm=20.5, t=T).gradient(F)[0, 0]
    np.testing.assert_allclose(strip.pressure(lam, LZ, MU, 20.5, T, R), P11 / (R * lam * LZ), rtol=1e-12)


@pytest.mark.parametrize("Jm", [20.5, 5.0, np.inf])
def test_derivative_against_finite_difference(Jm):
    lam = np.linspace(1.0, min(strip.lam_lock(LZ, Jm), 6.0) - 1e-2, 200)
    h = 1e-6 * lam
    fd = (strip.pressure(lam + h, LZ, MU, Jm, T, R) - strip.pressure(lam - h, LZ, MU, Jm, T, R)) / (2 * h)
    np.testing.assert_allclose(strip.dpressure(lam, LZ, MU, Jm, T, R), fd, rtol=1e-6)


@pytest.mark.parametrize("lz", [0.8, 1.0, 1.054, 1.5])
@pytest.mark.parametrize("Jm", [2.0, 20.5, 200.0])
def test_curve_is_monotone_at_fixed_axial_stretch(lz, Jm):
    """dP/dlam_phi > 0 on (lam_0, lam_lock): no limit point (see the module docstring)."""
    assert strip.limit_points(lz, MU, Jm, T, R).lam.size == 0
    grid = strip.lam_grid(lz, Jm)[1:]
    assert np.all(strip.dpressure(grid, lz, MU, Jm, T, R) > 0)
    assert strip.pressure(strip.lam_zero(lz), lz, MU, Jm, T, R) == pytest.approx(0.0, abs=1e-15)
    lam_l = strip.lam_lock(lz, Jm)
    assert strip.invariant_I1(lam_l, lz) - 3 == pytest.approx(Jm, rel=1e-12)


# ----------------------------------------------------------------- limit points and branch choice


def _cubic():
    """A curve with a maximum (lam = 1, P = 5) and a minimum (lam = 3, P = 1)."""
    return (lambda x: x**3 - 6 * x**2 + 9 * x + 1), (lambda x: 3 * x**2 - 12 * x + 9)


@pytest.mark.parametrize("n", [1001, 997])  # the extrema on grid points, and between them
def test_limit_points_are_where_the_derivative_vanishes(n):
    f, df = _cubic()
    lp = strip.stationary_points(f, df, np.linspace(0.0, 5.0, n))
    np.testing.assert_allclose(lp.lam, [1.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(df(lp.lam), 0.0, atol=1e-10)
    assert lp.kind == ("max", "min") and lp.first("max") == pytest.approx((1.0, 5.0))


def test_branch_selection_on_a_non_monotone_curve():
    f, df = _cubic()
    grid = np.linspace(0.0, 5.0, 1001)
    below = strip.solve_curve(f, df, grid, 3.0)  # three roots: rising, unstable, stiffening
    np.testing.assert_allclose(below.roots, [2 - np.sqrt(3), 2.0, 2 + np.sqrt(3)], atol=1e-12)
    assert below.stable.tolist() == [True, False, True]
    assert below.branches == ("rising", "unstable", "stiffening")
    assert below.branch == "rising" and below.lam_phi == pytest.approx(2 - np.sqrt(3))
    assert strip.solve_curve(f, df, grid, 3.0, "unloading").branch == "stiffening"
    above = strip.solve_curve(f, df, grid, 6.0)  # past the maximum: snap through
    assert above.branch == "stiffening" and f(above.lam_phi) == pytest.approx(6.0)


def test_limit_points_of_the_strip_curve_through_the_same_path():
    """The Gent curve itself through limit_points (empty) and the loading branch of hoop_stretch."""
    sol = strip.hoop_stretch(P10, LZ, MU, 20.5, T, R)
    assert sol.limits.lam.size == 0 and sol.branch == "monotone"


# ----------------------------------------------------------------- bad inputs


BAD = [
    (lambda: strip.hoop_stretch(0.0, LZ, MU, 20.5, T, R), "P"),
    (lambda: strip.hoop_stretch(-1e-3, LZ, MU, 20.5, T, R), "P"),
    (lambda: strip.hoop_stretch(P10, LZ, MU, 0.0, T, R), "Jm"),
    (lambda: strip.hoop_stretch(P10, LZ, MU, -3.0, T, R), "Jm"),
    (lambda: strip.hoop_stretch(P10, LZ, 0.0, 20.5, T, R), "mu"),
    (lambda: strip.hoop_stretch(P10, LZ, MU, 20.5, 0.0, R), "t"),
    (lambda: strip.hoop_stretch(P10, LZ, MU, 20.5, T, -1.0), "r"),
    (lambda: strip.hoop_stretch(P10, LZ, MU, 20.5, T, R, branch="middle"), "branch"),
    (lambda: strip.hoop_stretch(1e-3, LZ, MU, np.inf, T, R), "maximum"),
    (lambda: strip.pressure(2.0, LZ, MU, 0.005, T, R), "Jm"),  # lam_z alone is past the lock
    (lambda: strip.calibrate_Jm(1e-4, R, T, 0.054, 3.59, MU), "P"),  # below the neo-Hookean pressure
    (lambda: strip.calibrate_Jm(P10, R, T, 0.054, -1.0, MU), "eps_phi_e"),
    (lambda: strip_removal.removed_width(1.094, 0.428, 0.3, 12.0), "eps_phi_e"),
    (lambda: strip_removal.removed_width(5.0, 0.428, 3.59, 12.0), "w_e"),
    (lambda: strip_removal.removed_width(0.1, 0.428, 3.59, 12.0), "w_e"),
    (lambda: strip_removal.eps_total(0.428, 3.59, 13.0, 12.0), "w_e"),
    (lambda: strip_removal.eps_total(0.428, 3.59, -0.1, 12.0), "w_e"),
    (lambda: strip_removal.w_e_row(4.0, 12.0), "delta1"),
    (lambda: strip_removal.w_e_row(1.0, 0.0), "L"),
]


@pytest.mark.parametrize("call,name", BAD)
def test_bad_inputs_name_the_argument(call, name):
    with pytest.raises(StripError, match=name):
        call()


def test_unreachable_pressure_reports_the_maximum():
    with pytest.raises(StripError, match=r"maximum there is 0.000628\d* MPa"):
        strip.hoop_stretch(1e-3, LZ, MU, np.inf, T, R)


# ----------------------------------------------------------------- the rule's function


def test_the_rules_write_the_calibration_then_its_figure_from_it(cfg, tmp_path):
    out = tmp_path / "t" / "strip_calibration.json"
    strip_stage.strip_calibration(SimpleNamespace(params=SimpleNamespace(cfg=cfg), output=SimpleNamespace(json=out)))
    data = json.loads(out.read_text())
    for key in ("Jm", "eps_phi_e", "w_e_mm", "w_e7_mm", "Jm_config", "limit_point_max_kPa", "branch"):
        assert key in data
    assert data["Jm_sensitivity"] == cfg["strip"]["Jm_sensitivity"]
    png, pdf = tmp_path / "f.png", tmp_path / "f.pdf"
    figures.strip_gent(SimpleNamespace(input=SimpleNamespace(json=out), output=SimpleNamespace(png=png, pdf=pdf)))
    assert png.stat().st_size > 0 and pdf.stat().st_size > 0


def test_pressure_is_the_energy_derivative():
    """Eq. 7 against the Gent energy differentiated numerically: P = (t/r)(lam_phi lam_z)^-1 dW/dlam_phi."""
    lam = np.linspace(1.0, 4.6, 40)
    h = 1e-6
    dW = (strip.gent_energy(lam + h, LZ, MU, 20.5) - strip.gent_energy(lam - h, LZ, MU, 20.5)) / (2 * h)
    np.testing.assert_allclose(strip.pressure(lam, LZ, MU, 20.5, T, R), T / R * dW / (lam * LZ), rtol=1e-6)
