"""An independent check of the plastic sheet's FE against FElupe, and a timing comparison.

The problem: the strain-driven periodic cell, ``Fbar = [[lam_phi, gamma], [0, lam_z]]``
prescribed, the ``smeared`` coating (no field of its own, so only the plastic
term is solved for).  Both sides use

* the same P2 mesh: FElupe's 6-node triangles are built from scikit-fem's P2
  DOF locations and element DOFs (both order the nodes vertices 0-2, then the
  mid-edge nodes of edges 01, 12, 20; checked on every element, no permutation
  needed).  FElupe 11.3's ``QuadraticTriangle.gradient`` is wrong (see
  :func:`_quadratic_triangle`), so its shape-function gradients are replaced,
  through FElupe's public ``Element``/``Region`` API, when they fail a
  finite-difference check; everything else (mapping, ``F``, material,
  assembly) is FElupe's;
* the same quadrature: scikit-fem's ``intorder=2`` and FElupe's
  ``TriangleQuadrature(order=2)`` are the same 3-point rule (checked);
* the same energy: our plane-stress ``W = t [mu/2 (tr C - 2) - mu ln J + lam*/2 (ln J)^2]``
  is FElupe's ``NeoHookeCompressible(mu = t mu, lmbda = t lam*)`` on a
  plane-strain field (``F33 = 1``), up to FElupe's constant ``3 t mu / 2``
  (it writes ``mu/2 tr C`` rather than ``mu/2 (tr C - 3)``), which is
  subtracted; :func:`density_check` compares ``W``, ``P`` and ``A`` at random ``F``;
* the same periodicity: ``u = T w + (Fbar - I) X`` with ``T`` a 0/1 matrix
  from our master numbering (:func:`kirigami.fem.assembly.periodic_masters`, the
  plastic master nearest the cell's centre pinned, as in ``SheetProblem``);
  FElupe's ``SolidBody`` assembles the full vector and matrix, Newton runs on
  ``T^T r`` and ``T^T K T``;
* the same linear solver (``kirigami.fem.linsolve.DirectSolver("auto")``: PARDISO
  when installed, else SuperLU) and the same stopping rule,
  ``|r_reduced| <= rtol |r_reduced(affine start)|``.

Differences: our Newton has an Armijo line search (a full step is taken when
it decreases the energy, so on a mild stretch the steps coincide); FElupe's
loop here takes full Newton steps.

Timing (wall clock, mesh generation excluded).  Ours: ``SheetProblem(...)``
(both scikit-fem regions, periodic numberings, the sparsity pattern, the
affine residual) plus ``solve_path`` to convergence, which also evaluates the
smeared coating's energy (constant here: it has no free unknown, so it is
neither differentiated nor assembled, but it is part of our model).  FElupe's: the
scikit-fem P2 numbering of the plastic, the periodic masters and the pin, ``T``,
FElupe's mesh, region, field and solid body, and the Newton loop to
convergence.  The setup checks and the post-processing are outside both.
"""

from __future__ import annotations

import dataclasses
import statistics
import time

import numpy as np
import scipy.sparse as sp

from kirigami.fem import assembly as kfem
from kirigami.fem import linsolve
from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.models import cell
from kirigami.models.sheet import Materials, SheetProblem, affine_kinematics

from .common import default_config, paired_ratios, record, summary

RTOL = 1e-8


def _fbar(stretch) -> np.ndarray:
    lam_phi, gamma, lam_z = stretch
    return np.array([[lam_phi, gamma], [0.0, lam_z]])


def _quadratic_triangle():
    """FElupe's 6-node triangle, its ``gradient`` corrected if it disagrees with ``function``.

    FElupe 11.3's ``QuadraticTriangle.gradient`` is wrong in ``dh5/ds`` (the
    mid-edge function of edge 20, ``h5 = 4 s (1 - r - s)``: it returns
    ``4 (1 - 2r - s)`` for ``4 (1 - r - 2s)``), and so in ``dh0/ds``, ``dh2/ds``
    which are built from it; central differences of its own ``function`` show
    it.  Then the subclass below, with the gradients of the same shape
    functions, is used.  Returns ``(element, description)``.
    """
    import felupe

    element = felupe.QuadraticTriangle()
    rs, h = np.array([0.6, 0.15]), 1e-6
    fd = np.stack([(element.function(rs + h * d) - element.function(rs - h * d)) / (2 * h) for d in np.eye(2)], 1)
    if np.allclose(element.gradient(rs), fd, atol=1e-6):
        return element, "QuadraticTriangle"

    class QuadraticTriangleFixed(felupe.QuadraticTriangle):
        def gradient(self, rs):
            r, s = rs
            l0 = 1.0 - r - s  # barycentric coordinates (l0, r, s); h = l(2l - 1) at vertices, 4 l l' at mid-edges
            return np.array([[1 - 4 * l0, 1 - 4 * l0], [4 * r - 1, 0 * s], [0 * r, 4 * s - 1],
                             [4 * (l0 - r), -4 * r], [4 * s, 4 * r], [-4 * s, 4 * (l0 - s)]])

    return QuadraticTriangleFixed(), "QuadraticTriangle, gradient corrected (FElupe's is wrong in dh/ds)"


def _felupe_umat(plastic):
    import felupe

    return felupe.NeoHookeCompressible(mu=plastic.t * plastic.mu, lmbda=plastic.t * plastic.lam_star)


def density_check(plastic, n: int = 20, seed: int = 0) -> float:
    """Max relative difference of ``W`` (less ``3 t mu/2``), ``P`` and ``A`` (in-plane) at ``n`` random ``F``."""
    rng = np.random.default_rng(seed)
    F = np.eye(2)[:, :, None, None] + 0.2 * rng.standard_normal((2, 2, 1, n))
    F = F[..., F[0, 0, 0] * F[1, 1, 0] - F[0, 1, 0] * F[1, 0, 0] > 0]  # J > 0 only
    F3 = np.zeros((3, 3, *F.shape[2:]))
    F3[:2, :2], F3[2, 2] = F, 1.0
    umat = _felupe_umat(plastic)
    ours = [plastic.function(F) + 1.5 * plastic.t * plastic.mu, plastic.gradient(F), plastic.hessian(F)]
    theirs = [umat.function([F3])[0], umat.gradient([F3, None])[0][:2, :2], umat.hessian([F3, None])[0][:2, :2, :2, :2]]
    return max(float(np.max(np.abs(a - b)) / np.max(np.abs(a))) for a, b in zip(ours, theirs))


def _stress(P: np.ndarray, dA: np.ndarray, area: float) -> np.ndarray:
    """``(1/A_cell) int P dA`` as ``(P11, P12, P21, P22)``; ``P`` (2, 2, m, n) with ``dA`` (m, n)."""
    return np.einsum("abmn,mn->ab", P, dA).ravel() / area


def ours_solve(sheet_mesh, mats: Materials, stretch, rtol: float = RTOL) -> dict:
    """Our side, timed from ``SheetProblem(...)`` to the converged ``solve_path`` (one load step)."""
    t0 = time.perf_counter()
    p = SheetProblem(sheet_mesh, mats, affine_kinematics(), None, order=2, prescribed=np.asarray(stretch, float))
    res = solve_path(p, p.z0, NewtonSettings(load_steps=1, rtol=rtol))
    seconds = time.perf_counter() - t0
    if not res.converged:
        raise RuntimeError(f"our solve did not converge: {res.reason}")
    term, ze = p.terms[0], np.append(res.z, 0.0)
    F = term.strain(ze)  # (4, n_el, n_qp)
    P = mats.plastic.gradient(F.reshape(2, 2, *F.shape[1:]))
    return {"energy": term.energy(ze), "stress": _stress(P, term.dx, sheet_mesh.width * sheet_mesh.height),
            "seconds": seconds, "iterations": res.iterations, "unknowns": p.n, "problem": p}


def felupe_solve(sheet_mesh, mats: Materials, stretch, rtol: float = RTOL) -> dict:
    """FElupe's side, timed from the P2 numbering of the plastic (scikit-fem, as ours builds it) to converged.

    Everything in the timer: scikit-fem P2 DOFs of the plastic triangles, the
    periodic master numbering and the pin, FElupe's mesh, region, plane-strain
    field and solid body, ``T``, and the Newton loop.
    """
    import felupe

    t0 = time.perf_counter()
    # the P2 DOFs and periodic numbering our SheetProblem uses
    plastic_el = np.asarray(sheet_mesh.mesh.subdomains["plastic"])
    basis = kfem.Region(sheet_mesh.mesh, 2, elements=plastic_el).basis
    doflocs, edofs = basis.doflocs, basis.element_dofs  # (2, n_dofs), (6, n_el)
    nodes, cells = np.unique(edofs, return_inverse=True)
    cells = cells.reshape(edofs.shape).T  # scikit-fem's P2 order = FElupe's triangle6 order (checked below)
    H = sheet_mesh.height if sheet_mesh.periodic_y else None
    index, n_masters = kfem.periodic_masters(doflocs, nodes, sheet_mesh.width, H)
    masters = index[nodes]
    centre = np.array([sheet_mesh.width, sheet_mesh.height]) / 2
    pin = masters[np.argmin(np.linalg.norm(doflocs[:, nodes].T - centre, axis=1))]
    perm, n = kfem.compact_numbering(2 * n_masters, np.array([2 * pin, 2 * pin + 1]))
    cols = perm[2 * masters[:, None] + np.arange(2)].ravel()  # FElupe's DOF 2 i + b -> reduced unknown
    rows = np.flatnonzero(cols < n)
    T = sp.csr_matrix((np.ones(rows.size), (rows, cols[rows])), shape=(2 * nodes.size, n))

    X = doflocs[:, nodes].T
    mesh = felupe.Mesh(X, cells, cell_type="triangle6")
    quadrature = felupe.TriangleQuadrature(order=2)
    element, element_name = _quadratic_triangle()
    region = felupe.Region(mesh, element, quadrature)
    field = felupe.FieldContainer([felupe.FieldPlaneStrain(region, dim=2)])
    umat = _felupe_umat(mats.plastic)
    solid = felupe.SolidBody(umat, field)
    u_affine = X @ (_fbar(stretch) - np.eye(2)).T
    solver = linsolve.DirectSolver("auto")

    w, its, scale = np.zeros(n), 0, None
    while True:
        field[0].values[:] = u_affine + (T @ w).reshape(-1, 2)
        r = T.T @ solid.assemble.vector(field).toarray().ravel()
        rnorm = float(np.linalg.norm(r))
        if scale is None:
            scale = rnorm or 1.0
        if rnorm <= rtol * scale:
            break
        if its == 25 or not np.isfinite(rnorm):
            raise RuntimeError(f"FElupe Newton did not converge (|r| = {rnorm:.3e})")
        K = (T.T @ solid.assemble.matrix(field) @ T).tocsr()
        K.sort_indices()
        w = w - solver(K, r)
        its += 1
    seconds = time.perf_counter() - t0

    # the checks of the set-up (outside the timer)
    mid = 0.5 * (doflocs[:, edofs[[0, 1, 2]]] + doflocs[:, edofs[[1, 2, 0]]])
    assert np.allclose(doflocs[:, edofs[3:]], mid, rtol=0, atol=1e-9 * sheet_mesh.width), "P2 node order"
    rule = [np.c_[pts, wts][np.lexsort(pts.T)] for pts, wts in
            ((basis.X.T, basis.W), (quadrature.points, quadrature.weights))]
    assert np.allclose(*rule), "quadrature rules differ"
    dV = region.dV  # (n_qp, n_el)
    W = umat.function(field.extract())[0] - 1.5 * mats.plastic.t * mats.plastic.mu
    P = solid.evaluate.gradient(field)[0][:2, :2]
    return {"energy": float(np.sum(W * dV)), "stress": _stress(P, dV, sheet_mesh.width * sheet_mesh.height),
            "seconds": seconds, "iterations": its, "unknowns": n, "nodes": nodes, "columns": cols,
            "element": element_name}


def compare(sheet_mesh, cfg: dict, stretch) -> dict:
    """One comparison on ``sheet_mesh`` at the prescribed ``stretch = (lam_phi, gamma, lam_z)``.

    Returns the relative differences of the plastic energy and of the
    cell-averaged first Piola-Kirchhoff stress ``(1/(W H)) int_plastic P dA``
    (max over its 4 components, over its norm), both sides' energies, stresses,
    times (see :func:`ours_solve`, :func:`felupe_solve`), unknowns and Newton
    iterations, and :func:`density_check`.
    """
    mats = dataclasses.replace(Materials.from_config(cfg), elastomer_model="smeared")  # the plastic term only
    a = ours_solve(sheet_mesh, mats, stretch)
    b = felupe_solve(sheet_mesh, mats, stretch)
    p = a["problem"]  # the same masters and pin as ours
    if not np.array_equal(b["columns"], p.perm[2 * p.index_p[b["nodes"]][:, None] + np.arange(2)].ravel()):
        raise AssertionError("FElupe's periodic numbering differs from SheetProblem's")
    return {
        "felupe_energy_rel_diff": abs(a["energy"] - b["energy"]) / abs(a["energy"]),
        "felupe_stress_rel_diff": float(np.max(np.abs(a["stress"] - b["stress"])) / np.linalg.norm(a["stress"])),
        "felupe_density_rel_diff": density_check(mats.plastic),
        "felupe_energy": [a["energy"], b["energy"]],
        "felupe_stress": [a["stress"].tolist(), b["stress"].tolist()],
        "felupe_our_s": a["seconds"],
        "felupe_s": b["seconds"],
        "felupe_time_ratio": a["seconds"] / b["seconds"],
        "felupe_unknowns": a["unknowns"],
        "felupe_our_newton_iterations": a["iterations"],
        "felupe_newton_iterations": b["iterations"],
        "felupe_linear_solver": linsolve.resolve("auto"),
        "felupe_element": b["element"],
    }


def main(H_over_L: float = 1.0, d1_over_L: float = 0.10, stretch=(1.05, 0.0, 1.0), sizes=None,
         repeats: int = 5, warmup: int = 1) -> dict:
    """``repeats`` paired comparisons on the cell's mesh (``sizes``: overrides of ``cfg["mesh"]``, e.g.
    ``{"size_hinge_mm": 0.1}``): ours and FElupe alternate, A B A B ..., in this one process, each side timed
    as its ``*_solve`` says (mesh generation excluded), after ``warmup`` untimed pairs (the first FElupe
    solve imports FElupe inside its timer).  The ratio is the median of the pairwise ratios, with its min
    and max (``felupe_time_ratio_stats``); each side's times as ``{median, min, max, n}``.  Records the
    figures in the benchmark target (:func:`benchmarks.common.record`)."""
    cfg = default_config()
    cfg["mesh"].update(sizes or {})
    sm = cell.build_mesh(cfg, H_over_L, d1_over_L)
    for _ in range(warmup):
        compare(sm, cfg, stretch)
    runs = [compare(sm, cfg, stretch) for _ in range(repeats)]  # each: ours, then FElupe
    ours, theirs = [r["felupe_our_s"] for r in runs], [r["felupe_s"] for r in runs]
    ratio = paired_ratios(ours, theirs)
    out = dict(runs[-1])
    out["felupe_our_s"] = statistics.median(ours)
    out["felupe_s"] = statistics.median(theirs)
    out["felupe_our_s_stats"] = summary(ours)
    out["felupe_s_stats"] = summary(theirs)
    out["felupe_time_ratio"] = ratio["median"]
    out["felupe_time_ratio_stats"] = ratio
    out["felupe_time_ratio_how"] = (f"median of {ratio['n']} pairwise ratios ours/FElupe, the two alternating "
                                    f"in one process after {warmup} untimed pair(s)")
    out["felupe_cell"] = [H_over_L, d1_over_L]
    out["felupe_stretch"] = list(stretch)
    print(f"FElupe check, cell H/L={H_over_L} delta1/L={d1_over_L}, Fbar={list(stretch)}, {out['felupe_unknowns']} unknowns")
    print(f"  energy rel. diff {out['felupe_energy_rel_diff']:.2e} ({out['felupe_energy'][0]:.8g} mJ)")
    print(f"  mean stress rel. diff {out['felupe_stress_rel_diff']:.2e}")
    print(f"  density rel. diff at random F {out['felupe_density_rel_diff']:.2e}")
    print(f"  ours {out['felupe_our_s']:.3f} s [{min(ours):.3f}, {max(ours):.3f}] "
          f"({out['felupe_our_newton_iterations']} Newton iterations), FElupe {out['felupe_s']:.3f} s "
          f"[{min(theirs):.3f}, {max(theirs):.3f}] ({out['felupe_newton_iterations']}), medians of {repeats}, "
          f"{out['felupe_linear_solver']}")
    print(f"  time ratio ours/FElupe, paired: median {ratio['median']:.2f} [{ratio['min']:.2f}, {ratio['max']:.2f}], "
          f"n = {ratio['n']}")
    record(out)
    return out


if __name__ == "__main__":
    main()
