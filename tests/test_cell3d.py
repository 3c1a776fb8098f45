"""The 3D solid cell (issue 18): materials, the layered mesh, the laminate, volume and no locking."""

import numpy as np
import pandas as pd
import pytest
import scipy.sparse as sp
import skfem
from scipy.optimize import fsolve

from kirigami.fem import assembly as fem
from kirigami.fem import solid
from kirigami.fem.continuation import ContinuationSettings, continuation
from kirigami.fem.linsolve import DirectSolver
from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.fem.solid_materials import BulkEnergy, GentIsochoric, NeoHooke3D
from kirigami.geometry.mesh import MeshSizes, SheetMesh
from kirigami.geometry.solid_mesh import LayerSpec, extrude_sheet
from kirigami.models import cell
from kirigami.models.cell3d import Cell3DProblem, SolidMaterials, SolidVariant, solve_cell_3d

MU, JM, E_P, NU_P = 0.0405, 20.5, 4330.0, 0.4


def block(L, H, nx, ny, plastic=True, periodic_y=True):
    """A rectangle sheet mesh, all plastic (or all void), periodic."""
    m = skfem.MeshTri.init_tensor(np.linspace(0, L, nx + 1), np.linspace(0, H, ny + 1))
    mask = np.full(m.nelements, plastic)
    m = m.with_subdomains({"plastic": np.flatnonzero(mask), "void": np.flatnonzero(~mask)})
    return SheetMesh(m, L, H, periodic_y)


def ranks(sm):
    return fem.periodic_masters(sm.mesh.p, np.arange(sm.mesh.p.shape[1]), sm.width,
                                sm.height if sm.periodic_y else None)[0]


@pytest.mark.parametrize("material", [NeoHooke3D(E=10.0, nu=0.4), GentIsochoric(mu=1.0, Jm=20.0)])
def test_solid_materials_derivatives_match_finite_differences(material):
    rng = np.random.default_rng(0)
    F = np.eye(3)[:, :, None] + 0.2 * rng.standard_normal((3, 3, 4))
    P, A, h = material.gradient(F), material.hessian(F), 1e-6
    for b in range(3):
        for f in range(3):
            dF = np.zeros_like(F)
            dF[b, f] = h
            dW = (material.function(F + dF) - material.function(F - dF)) / (2 * h)
            dP = (material.gradient(F + dF) - material.gradient(F - dF)) / (2 * h)
            assert np.allclose(P[b, f], dW, rtol=1e-6, atol=1e-8)
            assert np.allclose(A[:, :, b, f], dP, rtol=1e-6, atol=1e-7)


def test_extruded_faces_match_across_the_periodic_seams():
    """Prisms split by the periodic rank: the tet faces on x = 0 and x = L (y = 0, H) are the same triangles."""
    sm = block(3.0, 2.0, 3, 2)
    sm.mesh = skfem.MeshTri(sm.mesh.p, sm.mesh.t[:, np.random.default_rng(1).permutation(sm.mesh.nelements)])
    sm.mesh = sm.mesh.with_subdomains({"plastic": np.arange(sm.mesh.nelements), "void": np.array([], int)})
    tm = extrude_sheet(sm, LayerSpec(0.05, 0.2, 1, 2), ranks(sm)).mesh
    faces = tm.facets[:, tm.boundary_facets()]
    for axis, period in ((0, 3.0), (1, 2.0)):
        lo = {frozenset(map(tuple, np.round(np.delete(tm.p[:, f], axis, 0).T, 9))) for f in
              faces[:, np.all(np.isclose(tm.p[axis, faces], 0.0), axis=0)].T}
        hi = {frozenset(map(tuple, np.round(np.delete(tm.p[:, f], axis, 0).T, 9))) for f in
              faces[:, np.all(np.isclose(tm.p[axis, faces], period), axis=0)].T}
        assert lo and lo == hi


def laminate_closed_form(f_per_area, t_p, t_e, K):
    """Uniaxial force per cross-section ``sum_i t_i P11_i = f``, ``sum t_i P22_i = 0``, ``P33_i = 0`` per layer."""
    plastic, gent, bulk = NeoHooke3D(E=E_P, nu=NU_P), GentIsochoric(mu=MU, Jm=JM), BulkEnergy(K=K)

    def P(material, l1, l2, l3, volumetric):
        F = np.diag([l1, l2, l3]).astype(float)[:, :, None]
        out = material.gradient(F)[:, :, 0]
        if volumetric:
            J = l1 * l2 * l3
            out = out + bulk(np.array(J))[1] * J * np.linalg.inv(F[:, :, 0]).T
        return np.diag(out)

    def eqs(x):
        l1, l2, l3p, l3e = x
        Pp, Pe = P(plastic, l1, l2, l3p, False), P(gent, l1, l2, l3e, True)
        return [(t_p * Pp[0] + t_e * Pe[0]) - f_per_area, t_p * Pp[1] + t_e * Pe[1], Pp[2] / E_P, Pe[2] / MU]

    l1, l2, l3p, l3e = fsolve(eqs, [1.0, 1.0, 1.0, 1.0], xtol=1e-13)
    return l1, l2, l1 * l2 * l3e


def test_layered_block_under_uniaxial_force_matches_the_closed_form_laminate():
    """No slits: each layer homogeneous, in-plane stretches shared, its own thickness stretch; the elastomer's
    volume change is its pressure over K (the bulk-modulus tolerance)."""
    L, H, t_p, t_f, K = 2.0, 1.0, 0.0381, 0.2119, 1000 * MU
    sm = block(L, H, 2, 2)
    mesh = extrude_sheet(sm, LayerSpec(t_p, t_f, 1, 2), ranks(sm))
    f = 2.0  # N per half cell: a stretch of the plastic of order 1e-3
    ext = lambda m, load: (-load * f * m[0], np.r_[-load * f, 0.0, 0.0], np.zeros((3, 3)))  # noqa: E731
    prob = Cell3DProblem(mesh, SolidMaterials(NeoHooke3D(E_P, NU_P), GentIsochoric(MU, JM), BulkEnergy(K)), ext)
    path = solve_path(prob, prob.z0, NewtonSettings(rtol=1e-11, load_steps=2))
    assert path.converged
    l1, l2, J_e = laminate_closed_form(f / (L * H), t_p, t_f, K)  # Pi_ext = -f lam_1: dPi/dlam_1 = L H sum t_i P11_i - f
    m = prob.m(path.z)
    assert m[0] == pytest.approx(l1, rel=1e-8) and m[2] == pytest.approx(l2, rel=1e-8)
    assert abs(m[1]) < 1e-10
    theta = prob.dilatation(path.z)
    assert np.allclose(theta, J_e, rtol=1e-8)
    stress = 3 * MU * max(abs(l1 - 1), abs(l2 - 1)) * 3  # the elastomer's stress scale
    assert 0 < abs(J_e - 1) <= stress / K


def bending_deflection(K_ratio):
    """Linear deflection amplitude of an elastomer strip periodic in x under f_y = q sin(2 pi x / L)."""
    L, h, t = 10.0, 0.5, 0.25
    sm = block(L, h, 40, 4, plastic=False, periodic_y=False)
    mesh = extrude_sheet(sm, LayerSpec(0.5 * t, 0.5 * t, 1, 1), ranks(sm)).mesh
    basis = solid.solid_basis(mesh)
    index, n_w = solid.periodic_masters_3d(basis.doflocs, np.arange(basis.doflocs.shape[1]), L, None)
    idx = solid.vector_index_3d(index, basis.element_dofs, 0)
    G = solid.gradient_operator_3d(basis, np.zeros((0, 3, 3, *basis.dx.shape)))
    eye = np.eye(3).reshape(9, 1, 1)
    d = basis.doflocs
    fixed = 3 * np.unique(index[np.isclose(d[2], 0)]) + 2  # u_3 = 0 on the symmetry plane
    pin = index[np.flatnonzero(np.isclose(d[0], 0) & np.isclose(d[1], h / 2) & np.isclose(d[2], 0))[0]]
    perm, n = fem.compact_numbering(3 * n_w, np.r_[fixed, 3 * pin, 3 * pin + 1])
    term = solid.MeanDilatationTerm(perm[idx], G, basis.dx, eye, solid.solid_density(GentIsochoric(MU, JM)),
                                    BulkEnergy(K_ratio * MU))
    K = fem.Assembler([term], n).tangent(np.zeros(n))
    q, k = 1e-3, 2 * np.pi / L
    load = skfem.LinearForm(lambda v, w: q * np.sin(k * w.x[0]) * v[1])
    f_raw = load.assemble(skfem.Basis(mesh, skfem.ElementVector(skfem.ElementTetP2(), 3), intorder=4))
    # the vector basis numbers (node, component) interleaved like ours
    f = np.zeros(n + 1)
    np.add.at(f, perm[3 * index[np.arange(d.shape[1])][:, None] + np.arange(3)].ravel(), f_raw)
    u = DirectSolver("auto")(K, f[:n])
    uy = np.append(u, 0.0)[perm[3 * index + 1]]
    sel = np.isclose(d[1], h / 2) & np.isclose(d[0], L / 4)
    E, I, A = 3 * MU, t * h**3 / 12, t * h
    timoshenko = q * A / (E * I * k**4) * (1 + E / (5 / 6 * MU) * I * k**2 / A)
    return float(np.mean(uy[sel])), timoshenko


def test_nearly_incompressible_strip_bends_without_locking():
    """The mean-dilatation P2 element bends like the incompressible Timoshenko beam at K = 1000 mu and 1e5 mu."""
    v3, beam = bending_deflection(1e3)
    v5, _ = bending_deflection(1e5)
    assert v3 == pytest.approx(beam, rel=0.05)
    assert v5 == pytest.approx(v3, rel=0.01)


def test_slit_cell_gradient_and_tangent_match_finite_differences(cfg):
    """The 3D cut cell (coarse): the potential's gradient and tangent, pressure included; the lock measure."""
    from kirigami.models.cell3d import SolidVariant, cell_3d_problem, describe_3d, solid_cell_mesh

    variant = SolidVariant(n_plastic=1, n_film=1, size_factor=12.0, bulk_ratio=100.0)
    prob = cell_3d_problem(cfg, solid_cell_mesh(cfg, 0.5, 0.1, variant), variant)
    rng = np.random.default_rng(2)
    z = prob.z0 + 1e-4 * rng.standard_normal(prob.n)
    z[prob.macro] = [1.02, 0.001, 1.05]
    Pi, r = prob.gradient(z, 0.7)
    K = prob.tangent(z, 0.7)
    v, h = rng.standard_normal(prob.n), 1e-7
    assert (prob.energy(z + h * v, 0.7) - prob.energy(z - h * v, 0.7)) / (2 * h) == pytest.approx(r @ v, rel=1e-5)
    dr = (prob.gradient(z + h * v, 0.7)[1] - prob.gradient(z - h * v, 0.7)[1]) / (2 * h)
    assert np.linalg.norm(dr - K @ v) <= 1e-5 * np.linalg.norm(K @ v)
    d = describe_3d(prob, z)
    assert d["eps_phi"] == pytest.approx(0.02) and 0 < d["max_lock_fraction"] < 1


def test_check_rows_take_the_stiffest_bulk_modulus_reached_and_draw():
    """A run short of its K reports the strains at the K it reached; the convergence runs enter relatively,
    the finer mesh against the first refinement, and three meshes give their observed order."""
    from kirigami.checks import cell_3d as check
    from kirigami.plots.cell_3d import convergence_note, plot_cell_3d_check

    ramp = [{"bulk_ratio": K, "eps_phi": 0.08 + 0.6 * K**-0.5, "eps_z": 0.05, "max_abs_dilatation": 0.01,
             "max_lock_fraction": 0.5} for K in (100.0, 300.0, 600.0, 1000.0)]
    done = {"converged": True, "eps_phi": 0.10, "eps_z": 0.05, "gamma": 0.0, "bulk_ratio": 1000.0, "n_film": 2,
            "bulk_path": ramp, "stable": True, "shifted_iterations": 3}
    short = {"converged": False, "eps_phi": None, "eps_z": None, "bulk_ratio": 1000.0, "bulk_ratio_reached": 80.0,
             "reached": {"eps_phi": 0.12, "eps_z": 0.06, "gamma": 0.0}}
    film = {**done, "eps_phi": 0.101}
    mesh = {**short, "bulk_ratio_reached": 600.0, "reached": {"eps_phi": 1.02 * ramp[2]["eps_phi"], "eps_z": 0.05},
            "stable": False}
    bulk = {**done, "bulk_ratio": 2000.0, "eps_phi": 0.099}
    # three meshes refined by 2: eps = 0.10 + c h^2 has differences falling by 4, the observed order 2
    sized = {kind: {**done, "size_factor": h, "eps_phi": 0.09 + 0.01 * h**2, "eps_z": 0.05 - 0.004 * h}
             for kind, h in (("base", 1.0), ("mesh", 0.5), ("fine", 0.25))}
    ordered = check.point_row((1.0, 0.1), sized, {"eps_phi": 0.1, "eps_z": 0.05}, {"k_factor": 1.0, "side": ""}, None)
    assert ordered["order_eps_phi"] == pytest.approx(2.0) and ordered["order_eps_z"] == pytest.approx(1.0)
    assert ordered["eps_phi_3d_hlim"] == pytest.approx(0.09) and ordered["eps_z_3d_hlim"] == pytest.approx(0.05)
    assert ordered["rel_eps_phi_fine"] == pytest.approx((0.090625 - 0.0925) / 0.0925)
    assert check.mesh_limit({**sized, "fine": {**sized["fine"], "eps_phi": 0.095}}, "eps_phi", 2.0) == {}
    # a finest mesh short of K: the coarser ones at its K from their ramps, eps_phi = 0.08 + 0.01 h^2 + 0.6 K^-1/2
    def ramp_of(h):
        return [{"bulk_ratio": K, "eps_phi": 0.08 + 0.01 * h**2 + 0.6 * K**-0.5} for K in (100.0, 300.0, 600.0, 1000.0)]
    at_600 = 0.08 + 0.6 * 600**-0.5
    short_fine = {"base": {**done, "bulk_path": ramp_of(1.0)}, "mesh": {**done, "bulk_path": ramp_of(0.5)},
                  "fine": {**short, "bulk_ratio_reached": 600.0, "reached": {"eps_phi": at_600 + 0.01 / 16}}}
    limit = check.mesh_limit(short_fine, "eps_phi", 2.0)
    assert limit["bulk_ratio"] == 600.0 and limit["order"] == pytest.approx(2.0) and limit["limit"] == pytest.approx(at_600)
    rows = [check.point_row((2.0, 0.03), {"base": done, "film": film, "mesh": mesh, "bulk": bulk}, {"eps_phi": 0.446, "eps_z": 0.08},
                            {"k_factor": 4.2, "side": ""}, 0.428),
            check.point_row((0.5, 0.02), {"base": short}, {"eps_phi": 0.06, "eps_z": 0.37},
                            {"k_factor": None, "side": "above"}, None)]
    frame = check.comparison_table(rows)
    first, second = frame.iloc[1], frame.iloc[0]
    assert first.eps_phi_3d == 0.10 and first.rel_eps_phi_film == pytest.approx(0.01)
    assert first.rel_eps_phi_mesh == pytest.approx(0.02) and first.rel_eps_phi_bulk == pytest.approx(-0.01)
    assert first.eps_phi_3d_Kinf == pytest.approx(0.08) and first.eps_z_3d_Kinf == pytest.approx(0.05)
    assert pd.isna(second.eps_phi_3d_Kinf)  # no converged ramp: no limit
    assert second.eps_phi_3d == 0.12 and second.bulk_ratio_reached == 80.0 and not second.converged
    assert first.bulk_ratio_mesh == 600.0 and first.bulk_ratio_film == 1000.0 and first.stable_mesh is False
    assert first.stable and first.shifted_iterations == 3 and pd.isna(second.bulk_ratio_film)
    assert convergence_note(first.to_dict()) == "\nfilm +1.0/+0.0 %\nmesh +2.0/+0.0 %\n(at K = 600 mu)"
    assert convergence_note(second.to_dict()) == ""
    assert check.paper_value({"paper": [[2.0, 0.03, 0.428]]}, (2.0, 0.03)) == 0.428
    assert len(plot_cell_3d_check(frame).axes) == 2


def thin_plastic(cfg, ratio=20.0, load_fraction=0.02):
    """The config with the plastic ``ratio`` times thinner than the coating (its ``E t_p`` kept) and a small
    pressure (the linear regime: strains about 1e-3, no Gent stiffening, dilatations below 1 %)."""
    t_p, t_e = cfg["plastic"]["thickness_mm"], cfg["elastomer"]["thickness_mm"]
    plastic = {**cfg["plastic"], "thickness_mm": t_e / ratio, "E_MPa": cfg["plastic"]["E_MPa"] * t_p * ratio / t_e}
    load = {**cfg["load"], "Pbar_N_per_mm": load_fraction * cfg["load"]["Pbar_N_per_mm"]}
    return {**cfg, "plastic": plastic, "load": load}


def test_thin_plastic_cell_is_the_2d_perfect_bond_softened_by_the_film_shear(cfg):
    """Plastic 20 times thinner than the coating, bonded: the 3D cell against the 2D cell on the same in-plane mesh.

    The 2D model with a perfect bond (``k_factor = 1e4``) ties the coating to the plastic over
    the whole panel; in 3D the film between them shears, so near the slit edges the coating
    lags behind the plastic, which is what the 2D spring lumps.  So the bonded 3D cell is
    softer than the 2D perfect bond (measured: +15 % on ``eps_phi``), and as soft as the 2D
    model with a finite spring, ``k_factor`` about 15 (between 3 and 100; the study's cell on
    its production mesh matches about 8, docs/model.md section 12).  The difference is not a
    locking artefact: locking only stiffens (on this coarse mesh ``K`` 100 -> 1000 mu changes
    ``eps_phi`` by -4.6 %, a third of the gap, and in the opposite direction).
    """
    c, (H, d), factor = thin_plastic(cfg), (1.0, 0.10), 12.0
    variant = SolidVariant(n_plastic=1, n_film=1, size_factor=factor, bulk_ratio=1000.0)
    three = solve_cell_3d(c, H, d, variant, solver={"load_steps": 1}, start_ratio=1000.0).record
    # near-incompressible: the largest pointwise dilatation sits at a slit tip and grows with the tip's
    # resolution (1.005 % since session 12's mesh refines the tip's flanks, 0.855 % before), so 2 %
    assert three["converged"] and three["max_abs_dilatation"] < 0.02
    sheet_mesh = cell.build_mesh(c, H, d, MeshSizes.from_config(c["mesh"], factor=factor))
    two = {k: cell.solve_cell(cell.with_interface(c, k_factor=k), H, d, sheet_mesh=sheet_mesh) for k in (3.0, 100.0, 1e4)}
    assert two[3.0]["eps_phi"] > three["eps_phi"] > two[100.0]["eps_phi"] > two[1e4]["eps_phi"]
    assert 0.05 < three["eps_phi"] / two[1e4]["eps_phi"] - 1 < 0.3
    assert 0.05 < three["eps_z"] / two[1e4]["eps_z"] - 1 < 0.3


class PenaltyRamp:
    """``Pi = sum (z^2/2 + z^4/4) + (K(t)/2)(z_0 - z_1 - 1)^2 - f.z``, ``K = 10^(6 t)``: a stiffening penalty;
    ``+inf`` for ``t > wall`` (a ramp that cannot go on)."""

    force_scale = 1.0

    def __init__(self, wall=2.0):
        self.f, self.c, self.wall = np.array([0.3, -0.2, 0.5]), np.array([1.0, -1.0, 0.0]), wall

    def energy(self, z, t):
        g = self.c @ z - 1.0
        Pi = np.sum(z**2 / 2 + z**4 / 4) + 0.5 * 10 ** (6 * t) * g**2 - self.f @ z
        return Pi if t <= self.wall else np.inf

    def gradient(self, z, t):
        return self.energy(z, t), z + z**3 + 10 ** (6 * t) * (self.c @ z - 1.0) * self.c - self.f

    def tangent(self, z, t):
        return sp.csr_matrix(np.diag(1 + 3 * z**2) + 10 ** (6 * t) * np.outer(self.c, self.c))


def test_continuation_follows_a_stiffening_penalty_to_its_end_or_stops_where_it_cannot():
    """The secant-predicted, step-controlled ramp reaches t = 1 with the equilibrium there, in fewer steps
    than equal increments of the first step; a ramp past which no state is admissible stops just short."""
    s = NewtonSettings(rtol=1e-9, max_iter=12)
    out = continuation(PenaltyRamp(), np.zeros(3), s, ContinuationSettings(first_step=1 / 16))
    assert out.converged and out.load == 1.0 and len(out.steps) < 16
    r = PenaltyRamp().gradient(out.z, 1.0)[1]
    assert np.linalg.norm(r) < 1e-9 and out.z[0] - out.z[1] == pytest.approx(1.0, abs=1e-5)
    stuck = continuation(PenaltyRamp(wall=0.6), np.zeros(3), s, ContinuationSettings(first_step=1 / 16, max_failures=4))
    assert stuck.converged is False and 0.5 < stuck.load <= 0.6 and "consecutive failures" in stuck.reason
    assert type(stuck.load) is float  # plain types: the record is written as JSON
    with pytest.raises(ValueError, match="first_step"):
        ContinuationSettings(first_step=2.0)
