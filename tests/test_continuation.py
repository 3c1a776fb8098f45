"""The shifted (modified) Newton of fem/shifted_newton.py and the continuation built on it (seconds, tiny problems)."""

import numpy as np
import pytest
import scipy.sparse as sp

from kirigami.fem import linsolve
from kirigami.fem.continuation import ContinuationSettings, continuation
from kirigami.fem.newton import NewtonSettings, newton
from kirigami.fem.shifted_newton import ShiftedSolver, ShiftSettings, positive_definite

METHODS = ["superlu"] + (["pardiso"] if linsolve.HAVE_PARDISO else [])
SETTINGS = NewtonSettings(rtol=1e-10, max_iter=40, chord_rtol=0.0)  # plain Newton: every iteration a tangent


class DoubleWell:
    """``Pi = (x^2 - 1)^2 / 4 + y^2 / 2 - a t x``: two wells at ``x = +-1`` (for ``t = 0``), a saddle at the
    origin; with ``a t > 2 / (3 sqrt 3)`` the left well is gone (a snap-through of a bistable spring)."""

    force_scale = 1.0

    def __init__(self, a=0.0):
        self.a, self.visited = a, []

    def energy(self, z, t):
        x, y = z
        return (x * x - 1) ** 2 / 4 + y * y / 2 - self.a * t * x

    def gradient(self, z, t):
        self.visited.append(z.copy())
        x, y = z
        return self.energy(z, t), np.array([x**3 - x - self.a * t, y])

    def tangent(self, z, t):
        return sp.csr_matrix(np.diag([3 * z[0] ** 2 - 1, 1.0]))


class Convex:
    """``Pi = sum(z^2 / 2 + z^4 / 4) + (c . z)^2 - f . z``: strictly convex, its Hessian positive definite."""

    force_scale = 1.0

    def __init__(self):
        self.f, self.c, self.visited = np.array([3.0, -2.0, 5.0]), np.array([1.0, -1.0, 0.5]), []

    def energy(self, z, t):
        return np.sum(z**2 / 2 + z**4 / 4) + (self.c @ z) ** 2 - self.f @ z

    def gradient(self, z, t):
        self.visited.append(z.copy())
        return self.energy(z, t), z + z**3 + 2 * (self.c @ z) * self.c - self.f

    def tangent(self, z, t):
        return sp.csr_matrix(np.diag(1 + 3 * z**2) + 2 * np.outer(self.c, self.c))


def _timing():
    return {"assemble_s": 0.0, "solve_s": 0.0, "line_search_s": 0.0}


@pytest.mark.parametrize("method", METHODS)
def test_positive_definite_tells_a_minimum_from_a_saddle(method):
    assert positive_definite(sp.csr_matrix(np.array([[2.0, 1.0], [1.0, 2.0]])), method)
    assert not positive_definite(sp.csr_matrix(np.array([[1.0, 2.0], [2.0, 1.0]])), method)
    assert not positive_definite(sp.csr_matrix(np.diag([1.0, -1e-3, 4.0])), method)


@pytest.mark.parametrize("method", METHODS)
def test_shifted_newton_descends_from_near_a_saddle_to_the_minimum_where_plain_newton_fails(method):
    """From ``(0.1, 0.3)``, where the Hessian is indefinite, plain Newton steps towards the saddle at the
    origin and then fails (its direction no longer descends), as the 3D bulk ramps did; the shifted one
    reaches the well at ``(1, 0)``."""
    z0 = np.array([0.1, 0.3])
    ok, z, its, res, reason = newton(DoubleWell(), z0, 0.0, SETTINGS, _timing(), linsolve.DirectSolver(method))
    assert not ok and "not positive definite" in reason and abs(z[0]) < 0.01  # stuck next to the saddle
    solver = ShiftedSolver(method)
    ok, z, its, res, reason = newton(DoubleWell(), z0, 0.0, SETTINGS, _timing(), solver)
    assert ok and np.allclose(z, [1.0, 0.0], atol=1e-8), reason
    assert solver.shifted >= 1 and solver.largest_shift > 1.0  # K_xx = -0.97 at the start needs tau > 1
    assert positive_definite(DoubleWell().tangent(z, 0.0), method)


@pytest.mark.parametrize("method", METHODS)
def test_on_a_convex_problem_the_shift_never_engages_and_the_iterates_are_newtons(method):
    plain, shifted_problem = Convex(), Convex()
    z0 = np.zeros(3)
    ok_n, z_n, its_n, *_ = newton(plain, z0, 0.0, SETTINGS, _timing(), linsolve.DirectSolver(method))
    solver = ShiftedSolver(method)
    ok, z, its, res, reason = newton(shifted_problem, z0, 0.0, SETTINGS, _timing(), solver)
    assert ok_n and ok and solver.shifted_total == 0 and its == its_n
    assert len(plain.visited) == len(shifted_problem.visited)
    assert np.allclose(np.array(plain.visited), np.array(shifted_problem.visited), rtol=1e-12, atol=1e-14)
    assert np.linalg.norm(shifted_problem.gradient(z, 0.0)[1]) < 1e-10


@pytest.mark.parametrize("method", METHODS)
def test_continuation_snaps_through_the_lost_well_to_the_stable_state(method):
    """The load ``a t`` past the fold at ``2 / (3 sqrt 3)`` from the left well: the continuation meets the
    indefinite tangent there, descends to the right well and ends at ``x^3 - x = 1`` (x = 1.3247), stable."""
    problem = DoubleWell(a=1.0)
    s = NewtonSettings(rtol=1e-10, max_iter=25, linear_solver=method)
    out = continuation(problem, np.array([-1.0, 0.0]), s, ContinuationSettings(first_step=1 / 16))
    x = out.z[0]
    assert out.converged and out.stable and x**3 - x == pytest.approx(1.0, abs=1e-8) and x > 1.3
    assert out.shifted_iterations >= 1 and sum(st["shifted"] for st in out.steps) == out.shifted_iterations
    fold = 2 / (3 * np.sqrt(3))
    assert all(st["load"] > fold for st in out.steps if st["shifted"])  # no shift while the left well exists


@pytest.mark.parametrize("method", METHODS)
def test_a_ramp_that_would_end_at_the_fold_snaps_through_with_one_long_solve(method):
    """Newton steps of 4 iterations cannot leave the fold at ``a t = 2 / (3 sqrt 3)``: the ramp ends there,
    unconverged.  With ``descent_iterations`` it tries one long solve from its last state, which reaches
    the right well (a descent step), and the ramp goes on to ``x^3 - x = 1``, stable, as with long steps."""
    s = NewtonSettings(rtol=1e-10, max_iter=4, linear_solver=method)
    short = continuation(DoubleWell(a=1.0), np.array([-1.0, 0.0]), s, ContinuationSettings(first_step=1 / 16))
    fold = 2 / (3 * np.sqrt(3))
    assert not short.converged and short.load == pytest.approx(fold, abs=1e-3) and short.descents == 0
    out = continuation(DoubleWell(a=1.0), np.array([-1.0, 0.0]), s,
                       ContinuationSettings(first_step=1 / 16, descent_iterations=40))
    x = out.z[0]
    assert out.converged and out.stable and out.descents == 1 and x**3 - x == pytest.approx(1.0, abs=1e-8)
    (jump,) = [st for st in out.steps if st.get("descent")]
    assert jump["load"] == pytest.approx(short.load + 1 / 16) and jump["iterations"] > 4
    assert [st["load"] for st in out.steps if st["load"] < fold] == [st["load"] for st in short.steps]  # same path before
    with pytest.raises(ValueError, match="descent_iterations"):
        ContinuationSettings(descent_iterations=-1)


def test_shift_settings_are_checked():
    with pytest.raises(ValueError, match="first_shift"):
        ShiftSettings(first_shift=0.0)
