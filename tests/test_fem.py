"""Materials, assembly and the cell solver on an uncut cell, where the answer is known."""

import types

import numpy as np
import scipy.sparse as sp
import pytest
import skfem
from scipy.optimize import fsolve

from kirigami.models import cell
from kirigami.fem import assembly as fem
from kirigami.fem import linsolve
from kirigami.fem.materials import GentMembrane, InterfaceLaw, NeoHookePlaneStress

RNG = np.random.default_rng(1)


def random_F(n=5, scale=0.2):
    return np.eye(2)[:, :, None] + scale * RNG.standard_normal((2, 2, n))


@pytest.mark.parametrize("mat", [NeoHookePlaneStress(E=4330.0, nu=0.4, t=0.0762), GentMembrane(mu=0.0405, Jm=20.5, t=0.5)])
def test_material_derivatives_match_finite_differences(mat):
    F = random_F()
    P, A = mat.gradient(F), mat.hessian(F)
    h = 1e-6
    for b in range(2):
        for f in range(2):
            dF = np.zeros_like(F)
            dF[b, f] = h
            dW = (mat.function(F + dF) - mat.function(F - dF)) / (2 * h)
            np.testing.assert_allclose(dW, P[b, f], rtol=1e-6, atol=1e-9 * np.abs(P).max())
            dP = (mat.gradient(F + dF) - mat.gradient(F - dF)) / (2 * h)
            np.testing.assert_allclose(dP, A[:, :, b, f], rtol=1e-5, atol=1e-7 * np.abs(A).max())


def test_neo_hooke_plane_stress_small_strain_is_hooke():
    """Uniaxial-stress limit: a small stretch eps in x with free y gives P11 = E t eps."""
    mat = NeoHookePlaneStress(E=1000.0, nu=0.3, t=1.0)
    eps = 1e-6
    c = fsolve(lambda c: mat.gradient(np.diag([1 + eps, c[0]])[:, :, None])[1, 1], [1.0], xtol=1e-12)[0]
    assert mat.gradient(np.diag([1 + eps, c])[:, :, None])[0, 0, 0] == pytest.approx(1000.0 * eps, rel=1e-4)
    assert (c - 1) / eps == pytest.approx(-0.3, rel=1e-4)


def test_gent_lock_and_admissibility():
    mat = GentMembrane(mu=0.04, Jm=2.0, t=1.0)
    F = np.diag([2.0, 1.0])[:, :, None]  # I1 - 3 = 4 + 1 + 1/4 - 3 > Jm
    assert np.isinf(mat.function(F)).all() and not mat.admissible(F).any()
    assert np.isinf(NeoHookePlaneStress(1.0, 0.3, 1.0).function(np.diag([1.0, -1.0])[:, :, None])).all()


@pytest.mark.parametrize("law", ["linear", "gent"])
def test_interface_law_derivatives(law):
    iface = InterfaceLaw(k=0.7, law=law, slip_limit=0.5)
    s = np.array([0.01, 0.05, 0.2])
    psi, d1, d2 = iface.psi(s)
    h = 1e-7
    np.testing.assert_allclose((iface.psi(s + h)[0] - iface.psi(s - h)[0]) / (2 * h), d1, rtol=1e-6)
    np.testing.assert_allclose((iface.psi(s + h)[1] - iface.psi(s - h)[1]) / (2 * h), d2, rtol=1e-5, atol=1e-9)


def uncut_mesh(L=12.0, H=6.0, nx=5, ny=4):
    m = skfem.MeshTri.init_tensor(np.linspace(0, L, nx + 1), np.linspace(0, H, ny + 1))
    m = m.with_subdomains({"plastic": np.arange(m.t.shape[1]), "void": np.array([], dtype=int)})
    return types.SimpleNamespace(mesh=m, width=L, height=H, periodic_y=True)


def test_residual_and_tangent_match_finite_differences(cfg):
    prob = cell.cell_problem(cfg, uncut_mesh())
    z = prob.z0 + 1e-3 * RNG.standard_normal(prob.n)
    z[prob.macro] = [1.05, 0.01, 1.02]
    Pi, r, K = prob.assemble(z, 0.7)
    h = 1e-6
    for _ in range(3):
        v = RNG.standard_normal(prob.n)
        fd = (prob.energy(z + h * v, 0.7) - prob.energy(z - h * v, 0.7)) / (2 * h)
        assert fd == pytest.approx(r @ v, rel=1e-6)
        dr = (prob.assemble(z + h * v, 0.7)[1] - prob.assemble(z - h * v, 0.7)[1]) / (2 * h)
        assert np.linalg.norm(dr - K @ v) <= 1e-6 * np.linalg.norm(K @ v)


def homogeneous_answer(cfg):
    """Closed form of an uncut cell: P11 = Pbar lam_phi lam_z, P22 = Pbar lam_phi^2 / 2 on F = diag(a, c)."""
    p, e = cfg["plastic"], cfg["elastomer"]
    mu = p["E_MPa"] / (2 * (1 + p["nu"]))
    lam_star = p["E_MPa"] * p["nu"] / (1 - p["nu"] ** 2)
    Pbar = cfg["load"]["Pbar_N_per_mm"]

    def stresses(a, c):
        lnJ = np.log(a * c)
        P11 = p["thickness_mm"] * (mu * (a - 1 / a) + lam_star * lnJ / a)
        P22 = p["thickness_mm"] * (mu * (c - 1 / c) + lam_star * lnJ / c)
        I1 = a**2 + c**2 + 1 / (a * c) ** 2
        G = e["mu_MPa"] / (1 - (I1 - 3) / e["Jm"])
        P11 += e["thickness_mm"] * G * (a - 1 / (a**3 * c**2))
        P22 += e["thickness_mm"] * G * (c - 1 / (a**2 * c**3))
        return [P11 - Pbar * a * c, P22 - Pbar * a**2 / 2]

    return fsolve(lambda x: stresses(*x), [1.001, 1.0001], xtol=1e-12)


@pytest.mark.parametrize("model", ["two_field", "smeared"])
def test_uncut_cell_inflates_homogeneously_to_the_closed_form(cfg, model):
    cfg = {**cfg, "elastomer": {**cfg["elastomer"], "model": model}}
    rec = cell.solve_cell(cfg, 0.5, 0.02, sheet_mesh=uncut_mesh())
    a, c = homogeneous_answer(cfg)
    assert rec["converged"]
    assert rec["eps_phi"] == pytest.approx(a - 1, rel=1e-7)
    assert rec["eps_z"] == pytest.approx(c - 1, rel=1e-6)
    assert abs(rec["gamma"]) < 1e-12
    # the load path is kept and ends at Pbar
    assert rec["path"][-1]["Pbar_N_per_mm"] == pytest.approx(cfg["load"]["Pbar_N_per_mm"])


def test_sparsity_pattern_scatters_like_a_dense_sum():
    """Upper-triangle positions from the counting sort against a dense loop over elements (fixed slot = n)."""
    rng = np.random.default_rng(0)
    n = 50
    idx = []
    for n_el, n_p in ((40, 6), (30, 4)):  # distinct unknowns per element, some of them the fixed slot n
        rows = [rng.choice(n + 1, size=n_p, replace=False) for _ in range(n_el)]
        idx.append(np.array(rows))
    indptr, indices, positions, weights = fem.sparsity_pattern(idx, n)
    assert weights == [None, None]
    data, dense = np.zeros(indices.size + 1), np.zeros((n, n))
    for I, pos in zip(idx, positions):
        A = rng.standard_normal((I.shape[0], I.shape[1], I.shape[1]))
        K_e = A + A.transpose(0, 2, 1)
        lp, ls = fem.upper_pairs(I.shape[1])
        data += np.bincount(pos, weights=K_e[:, lp, ls].ravel(), minlength=indices.size + 1)
        for e in range(I.shape[0]):
            free = I[e] < n
            dense[np.ix_(I[e][free], I[e][free])] += K_e[e][np.ix_(free, free)]
    K = fem.SymmetricMatrix(sp.csr_matrix((data[:-1], indices, indptr), shape=(n, n)))
    assert K.upper.has_sorted_indices
    assert np.abs(K.full().toarray() - dense).max() <= 1e-12 * np.abs(dense).max()
    v = rng.standard_normal(n)
    assert np.allclose(K @ v, dense @ v)
    assert (np.triu(dense) != 0).sum() == indices.size  # no stored zero: the pattern is the union, nothing more


def test_direct_solver_uses_cholesky_until_a_tangent_is_indefinite():
    """PARDISO: a positive definite matrix is factored by Cholesky; an indefinite one of the same pattern
    falls back to Bunch-Kaufman (and stays there), and both solves are exact."""
    if not linsolve.HAVE_PARDISO:
        pytest.skip("pypardiso is not installed")
    rng = np.random.default_rng(0)
    n = 60
    A = sp.random(n, n, density=0.1, random_state=rng) + sp.eye(n)
    spd = (A @ A.T + n * sp.eye(n)).tocsr()  # positive definite
    indefinite = (spd - 2.0 * n * sp.diags(np.r_[np.ones(5), np.zeros(n - 5)])).tocsr()  # same pattern, 5 negative
    solver = linsolve.DirectSolver("pardiso")
    b = rng.standard_normal(n)
    for K in (spd, indefinite, spd):
        x = solver(K, b)
        assert np.linalg.norm(K @ x - b) <= 1e-12 * np.linalg.norm(b)
    assert solver.timing["factorisations"] == 3
    assert solver.timing["cholesky"] == 1  # the first; the indefinite one switched the sequence over
    assert np.linalg.eigvalsh(indefinite.toarray()).min() < 0.0
    U = sp.triu(indefinite, format="csr")
    U.sort_indices()
    cholesky = linsolve.Pardiso(U.indptr, U.indices, linsolve.Pardiso.POSITIVE_DEFINITE)
    cholesky.analyse(U.data)
    with pytest.raises(linsolve.NotPositiveDefinite):
        cholesky.factor(U.data)
