"""Newton's chord steps (``fem/newton.py``): close to convergence an iteration reuses the load step's last
factorised tangent. That changes what a solve costs, not what it converges to: the state agrees with plain
Newton's to the tolerance, on a toy potential and on a real (coarse) cell's load path."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse as sp
import yaml
from coarse import coarse
from conftest import ROOT

from kirigami.fem import linsolve
from kirigami.fem.newton import NewtonSettings, newton
from kirigami.models import cell

METHODS = ["superlu"] + (["pardiso"] if linsolve.HAVE_PARDISO else [])


class Quartic:
    """``Pi(z; load) = sum(a z^2 / 2 + b z^4 / 4) - load F . z``: convex, its tangent ``diag(a + 3 b z^2)``
    changes with ``z``, so a reused tangent converges linearly."""

    def __init__(self, n: int = 6):
        self.a = np.linspace(1.0, 2.0, n)
        self.b = np.linspace(0.5, 1.5, n)
        self.F = np.linspace(1.0, 3.0, n)
        self.force_scale = float(np.linalg.norm(self.F))

    def energy(self, z, load):
        return float(np.sum(self.a * z**2 / 2 + self.b * z**4 / 4) - load * self.F @ z)

    def gradient(self, z, load):
        return self.energy(z, load), self.a * z + self.b * z**3 - load * self.F

    def tangent(self, z, load):
        return sp.csr_matrix(sp.diags(self.a + 3 * self.b * z**2))


def _timing():
    return {"assemble_s": 0.0, "solve_s": 0.0, "line_search_s": 0.0}


@pytest.mark.parametrize("method", METHODS)
def test_chord_steps_reach_newtons_minimum_with_fewer_factorisations(method):
    plain = NewtonSettings(rtol=1e-12, max_iter=40, chord_rtol=0.0)
    chord = replace(plain, chord_rtol=0.1, chord_contraction=0.5)
    results = {}
    for name, s in (("plain", plain), ("chord", chord)):
        solver = linsolve.DirectSolver(method)
        ok, z, its, res, reason = newton(Quartic(), np.zeros(6), 1.0, s, _timing(), solver)
        assert ok, reason
        results[name] = (z, its, dict(solver.timing))
    (z_p, its_p, t_p), (z_c, its_c, t_c) = results["plain"], results["chord"]
    assert t_p["reuses"] == 0 and t_p["factorisations"] == its_p
    assert t_c["reuses"] > 0 and t_c["factorisations"] + t_c["reuses"] == its_c
    assert t_c["factorisations"] < t_p["factorisations"]
    assert np.allclose(z_c, z_p, rtol=0, atol=1e-11)
    g = Quartic().gradient(z_c, 1.0)[1]
    assert np.linalg.norm(g) <= 1e-12 * Quartic().force_scale


class Logged(linsolve.DirectSolver):
    """A direct solver that records which kind of solve each iteration asked for."""

    def __init__(self):
        super().__init__("superlu")
        self.kinds = []

    def __call__(self, K, b):
        self.kinds.append("tangent")
        return super().__call__(K, b)

    def resolve(self, b):
        self.kinds.append("chord")
        return super().resolve(b)


def test_a_chord_step_that_does_not_contract_enough_is_followed_by_a_new_tangent():
    """With a contraction no reuse can meet, no two chord steps follow each other."""
    s = NewtonSettings(rtol=1e-12, max_iter=60, chord_rtol=1.0, chord_contraction=1e-30)
    solver = Logged()
    ok, z, its, res, reason = newton(Quartic(), np.zeros(6), 1.0, s, _timing(), solver)
    assert ok, reason
    assert solver.kinds[0] == "tangent" and "chord" in solver.kinds and len(solver.kinds) == its
    assert all(not (a == b == "chord") for a, b in zip(solver.kinds, solver.kinds[1:]))


class Uphill(Logged):
    """A reused factorisation that points uphill, as a stale tangent far from the state can."""

    def resolve(self, b):
        return -super().resolve(b)


def test_a_chord_direction_that_does_not_descend_is_dropped_for_a_new_tangent():
    s = NewtonSettings(rtol=1e-12, max_iter=60, chord_rtol=1.0, chord_contraction=0.5)
    solver = Uphill()
    ok, z, its, res, reason = newton(Quartic(), np.zeros(6), 1.0, s, _timing(), solver)
    assert ok, reason
    assert "chord" in solver.kinds
    assert all(b == "tangent" for a, b in zip(solver.kinds, solver.kinds[1:]) if a == "chord")
    plain = newton(Quartic(), np.zeros(6), 1.0, replace(s, chord_rtol=0.0), _timing(), linsolve.DirectSolver("superlu"))
    assert np.allclose(z, plain[1], rtol=0, atol=1e-11)


@pytest.mark.parametrize("method", METHODS)
def test_resolve_reuses_the_last_factorisation_and_refuses_before_one(method):
    K = sp.csr_matrix(np.array([[4.0, 1.0, 0.0], [1.0, 3.0, 0.5], [0.0, 0.5, 2.0]]))
    solver = linsolve.DirectSolver(method)
    with pytest.raises(RuntimeError, match="before any factorisation"):
        solver.resolve(np.ones(3))
    x = solver(K, np.ones(3))
    b = np.array([1.0, -2.0, 0.5])
    assert np.allclose(K @ x, np.ones(3)) and np.allclose(K @ solver.resolve(b), b)
    assert solver.timing["factorisations"] == 1 and solver.timing["reuses"] == 1


def test_a_cells_load_path_is_the_same_with_and_without_chord_steps():
    """The coarse headline cell through the study's recorded pressures: every recorded strain agrees to
    1e-7 relative (the Newton tolerance is 1e-8 on the residual), with fewer factorised tangents."""
    cfg = coarse(yaml.safe_load(open(ROOT / "config.yaml")))
    stops = cfg["load"]["path_fractions"]
    sm = cell.build_mesh(cfg, 2.0, 0.04)
    recs = {}
    for name, rtol in (("plain", 0.0), ("chord", 1e-3)):
        c = {**cfg, "solver": {**cfg["solver"], "chord_rtol": rtol}}
        recs[name] = cell.solve_cell_state(c, 2.0, 0.04, sheet_mesh=sm, stops=stops).record
    plain, chord = recs["plain"], recs["chord"]
    assert plain["converged"] and chord["converged"]
    assert len(plain["path"]) == len(chord["path"]) == len(stops)
    for a, b in zip(chord["path"], plain["path"]):
        for k in ("eps_phi", "eps_z"):
            assert a[k] == pytest.approx(b[k], rel=1e-7), k
    lin_p, lin_c = plain["timing"]["linear"], chord["timing"]["linear"]
    assert lin_p["reuses"] == 0 and lin_c["reuses"] > 0
    assert lin_c["factorisations"] < lin_p["factorisations"]
