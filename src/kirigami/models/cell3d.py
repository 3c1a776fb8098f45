"""A 3D periodic unit cell of the coated sheet: the plastic bonded to its elastomer, no interface spring.

The cell's slit geometry (the 2D mesh of :func:`kirigami.models.cell.build_mesh`)
extruded into layers (:mod:`kirigami.geometry.solid_mesh`): plastic ``t_p``, an
elastomer film ``t_f = (t_e - t_p)/2`` on each face, elastomer through the whole
thickness in the slits, one displacement field (perfect bond).  By mid-plane
symmetry only the upper half is modelled, ``u_3 = 0`` on ``X3 = 0``, the top free;
that keeps the sheet flat (no out-of-plane buckling).  Kinematics

    u = (Fbar - I) X + w,  Fbar = [[lam_phi, gamma, 0], [0, lam_z, 0], [0, 0, 1]],

``w`` periodic in ``X1`` (period ``L``) and ``X2`` (``H``), ``w_3`` free above the
mid-plane.  Energies per unit reference volume over the half cell

    Pi = int_plastic W_nh(F) dV + int_elastomer W_gent,iso(F) dV + sum_e V_e U(theta_e) + Pi_ext / 2,

``Pi_ext = -(Pbar L H / 2) lam_phi^2 lam_z`` the 2D model's pressure potential per
cell (:func:`kirigami.models.cell.cylinder_pressure`), halved with the half cell.
Quadratic tetrahedra, the elastomer's volume by the element mean dilatation
(:class:`kirigami.fem.solid.MeanDilatationTerm`, bulk modulus ``K = bulk_ratio mu``).
"""

from __future__ import annotations

import logging
import resource
import time
from dataclasses import dataclass, replace

import numpy as np

from kirigami.fem import assembly as fem
from kirigami.fem import solid
from kirigami.fem.solid_materials import BulkEnergy, GentIsochoric, NeoHooke3D, det3
from kirigami.geometry.mesh import MeshSizes
from kirigami.geometry.solid_mesh import LayerSpec, SolidMesh, extrude_sheet
from kirigami.fem.continuation import ContinuationSettings, continuation
from kirigami.fem.newton import NewtonSettings
from kirigami.models.cell import Solved, build_mesh, cylinder_pressure, inflate_state, strains
from kirigami.models.sheet import SheetProblem

log = logging.getLogger("kirigami")

# the bulk-modulus ramp in t = ln(K/K0) / ln(K1/K0): first step 1/16, aiming at 5 Newton iterations a step
BULK_RAMP = ContinuationSettings(first_step=1.0 / 16.0, max_step=0.25, grow=1.5, target_iterations=5, max_failures=8,
                                 descent_iterations=40, max_descents=2)


@dataclass(frozen=True)
class SolidVariant:
    """One 3D run's resolution: layers in the plastic half and in the film, in-plane mesh factor, ``K / mu``."""

    n_plastic: int = 1
    n_film: int = 2
    size_factor: float = 2.0
    bulk_ratio: float = 1000.0

    def __post_init__(self) -> None:
        if not (self.size_factor > 0 and np.isfinite(self.size_factor)):
            raise ValueError(f"cell_3d size_factor = {self.size_factor}: a positive factor of the mesh sizes is allowed")
        if not self.bulk_ratio >= 10:
            raise ValueError(f"cell_3d bulk_ratio = {self.bulk_ratio}: K / mu >= 10 is allowed (nearly incompressible)")


@dataclass(frozen=True)
class SolidMaterials:
    """The plastic (3D neo-Hooke), the elastomer (isochoric Gent) and its bulk energy ``K = bulk_ratio mu``."""

    plastic: NeoHooke3D
    elastomer: GentIsochoric
    bulk: BulkEnergy

    @classmethod
    def from_config(cls, cfg: dict, bulk_ratio: float) -> "SolidMaterials":
        p, e = cfg["plastic"], cfg["elastomer"]
        return cls(NeoHooke3D(E=p["E_MPa"], nu=p["nu"]), GentIsochoric(mu=e["mu_MPa"], Jm=e["Jm"]),
                   BulkEnergy(K=bulk_ratio * e["mu_MPa"]))


def layer_spec(cfg: dict, variant: SolidVariant) -> LayerSpec:
    """The half thicknesses ``t_p / 2`` and ``t_f = (t_e - t_p) / 2`` of the config, in the variant's layers."""
    t_p, t_e = cfg["plastic"]["thickness_mm"], cfg["elastomer"]["thickness_mm"]
    return LayerSpec(half_plastic=0.5 * t_p, film=0.5 * (t_e - t_p), n_plastic=variant.n_plastic,
                     n_film=variant.n_film)


def macro_basis(X: np.ndarray) -> np.ndarray:
    """``E_k`` (3, 3, 3, n_el, n_qp) of ``Fbar = sum_k m_k E_k + e3 (x) e3``, ``m = (lam_phi, gamma, lam_z)``."""
    E = np.zeros((3, 3, 3, *X.shape[1:]))
    E[0, 0, 0] = E[1, 0, 1] = E[2, 1, 1] = 1.0
    return E


class Cell3DProblem(SheetProblem):
    """The total potential of the half cell over its unknowns (periodic ``w`` masters, then ``m``).

    The potential, gradient and tangent methods are :class:`SheetProblem`'s (one
    :class:`kirigami.fem.assembly.Assembler` of terms plus the pressure on ``m``).
    ``prescribed`` (the three macro values) makes it strain-driven, ``external``
    any ``Pi_ext(m, load)``, as there.
    """

    def __init__(self, solid_mesh: SolidMesh, materials: SolidMaterials, external, prescribed=None):
        self.sm, self.mats, self.prescribed = solid_mesh, materials, prescribed
        self.external = external if prescribed is None else (lambda m, load: (0.0, np.zeros(3), np.zeros((3, 3))))
        mesh = solid_mesh.mesh
        self.bases = {name: solid.solid_basis(mesh, np.asarray(mesh.subdomains[name])) for name in ("plastic", "elastomer")}
        doflocs = self.bases["plastic"].doflocs
        H = solid_mesh.height if solid_mesh.periodic_y else None
        self.index, n_w = solid.periodic_masters_3d(doflocs, np.arange(doflocs.shape[1]), solid_mesh.width, H)
        self.n_m = 3 if prescribed is None else 0
        n_raw = 3 * n_w + self.n_m
        macro_raw = np.arange(3 * n_w, n_raw)
        mid = np.abs(doflocs[2]) < 1e-9
        masters_mid = np.unique(self.index[mid])
        centre = np.array([solid_mesh.width / 2, solid_mesh.height / 2])
        cand = np.flatnonzero(mid & np.isin(np.arange(doflocs.shape[1]), np.unique(self.bases["plastic"].element_dofs)))
        pin = self.index[cand[np.argmin(np.linalg.norm(doflocs[:2, cand].T - centre, axis=1))]]
        fixed = np.r_[3 * masters_mid + 2, 3 * pin, 3 * pin + 1]  # u_3 = 0 on the mid-plane; rigid translation
        self.perm, self.n = fem.compact_numbering(n_raw, fixed)
        self.macro = self.perm[macro_raw]
        eps0 = np.zeros(9)
        eps0[8] = 1.0
        self.terms = []
        for name, basis in self.bases.items():
            idx = solid.vector_index_3d(self.index, basis.element_dofs, 0)
            E = macro_basis(np.asarray(basis.global_coordinates()))
            if prescribed is None:
                idx = np.vstack([idx, np.broadcast_to(macro_raw[:, None], (3, idx.shape[1]))])
                G = solid.gradient_operator_3d(basis, E)
                offset = eps0[:, None, None]
            else:
                G = solid.gradient_operator_3d(basis, E[:0])
                offset = (np.einsum("k,kab...->ab...", np.asarray(prescribed, float), E).reshape(9, *basis.dx.shape)
                          + eps0[:, None, None])
            if name == "plastic":
                term = fem.OffsetTerm(self.perm[idx], G, basis.dx, offset, solid.solid_density(materials.plastic), name)
            else:
                term = solid.MeanDilatationTerm(self.perm[idx], G, basis.dx, offset,
                                                solid.solid_density(materials.elastomer), materials.bulk, name)
            self.terms.append(term)
        self.assembler = fem.Assembler(self.terms, self.n)
        self.z0 = np.zeros(self.n)
        if prescribed is None:
            self.z0[self.macro] = (1.0, 0.0, 1.0)
            g = external(np.array([1.0, 0.0, 1.0]), 1.0)[1]
        else:
            g = self.assembler.gradient(self.z0)[1]
        self.force_scale = float(np.linalg.norm(g)) or 1.0
        self._macro_pos = None

    def lock_fraction(self, z: np.ndarray) -> float:
        """The elastomer's largest ``(I1b - 3) / Jm``, ``I1b = J^-2/3 tr C`` (1 at the Gent lock)."""
        F = self.terms[1].strain(np.append(z, 0.0))
        F = F.reshape(3, 3, *F.shape[1:])
        I1b = np.einsum("ad...,ad...->...", F, F) * np.abs(det3(F)) ** (-2.0 / 3.0)
        return float(np.max(I1b - 3.0) / self.mats.elastomer.Jm)

    def dilatation(self, z: np.ndarray) -> np.ndarray:
        """The elastomer's element dilatations ``theta_e``."""
        return self.terms[1].dilatation(np.append(z, 0.0))

    def nodal_fields(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """The displacement ``u`` at the mesh vertices, (n_nodes, 3)."""
        X = self.sm.mesh.p
        m = self.m(z)
        Fbar = np.array([[m[0], m[1], 0.0], [0.0, m[2], 0.0], [0.0, 0.0, 1.0]])
        s = self.index[: X.shape[1]]
        w = np.append(z, 0.0)[self.perm[3 * s[:, None] + np.arange(3)]]
        return {"u": (Fbar @ X - X).T + w}


class BulkRamp:
    """The full pressure on ``problem`` with the elastomer's bulk modulus raised as the load goes 0 to 1.

    ``K(load) = K0 (K1 / K0)^load``: a continuation in the penalty (the inflated state at a
    soft ``K0``, then stiffer bulk moduli at that pressure up to the stated ``K1``), for
    :func:`kirigami.fem.continuation.continuation`, whose parameter ``t`` it takes as the "load".
    """

    def __init__(self, problem: Cell3DProblem, K0: float, K1: float):
        self.problem, self.K0, self.K1 = problem, K0, K1
        self.force_scale = problem.force_scale
        self._gradient_K = None

    def _bulk(self, load: float) -> float:
        K = self.K0 * (self.K1 / self.K0) ** load
        self.problem.terms[1].bulk = BulkEnergy(K=K)
        return K

    def energy(self, z: np.ndarray, load: float) -> float:
        self._bulk(load)
        return self.problem.energy(z, 1.0)

    def gradient(self, z: np.ndarray, load: float):
        self._gradient_K = self._bulk(load)
        return self.problem.gradient(z, 1.0)

    def tangent(self, z: np.ndarray, load: float):
        if self._bulk(load) != self._gradient_K:  # the assembler's materials are those of its last gradient
            self.gradient(z, load)
        return self.problem.tangent(z, 1.0)


def solid_cell_mesh(cfg: dict, H_over_L: float, d1_over_L: float, variant: SolidVariant) -> SolidMesh:
    """The layered mesh of the cell: the 2D mesh with the config's sizes times ``size_factor``, extruded."""
    sizes = MeshSizes.from_config(cfg["mesh"], factor=variant.size_factor)
    sm = build_mesh(cfg, H_over_L, d1_over_L, sizes)
    rank = fem.periodic_masters(sm.mesh.p, np.arange(sm.mesh.p.shape[1]), sm.width, sm.height if sm.periodic_y else None)[0]
    return extrude_sheet(sm, layer_spec(cfg, variant), rank)


def cell_3d_problem(cfg: dict, solid_mesh: SolidMesh, variant: SolidVariant) -> Cell3DProblem:
    """The half cell under the config's pressure (the 2D cell's potential, halved)."""
    ext = cylinder_pressure(0.5 * cfg["load"]["Pbar_N_per_mm"], solid_mesh.width, solid_mesh.height)
    return Cell3DProblem(solid_mesh, SolidMaterials.from_config(cfg, variant.bulk_ratio), ext)


def describe_3d(problem: Cell3DProblem, z: np.ndarray) -> dict[str, float]:
    """Strains of ``z``, the elastomer's volume change (largest ``|theta_e - 1|``) and how near its Gent
    lock it is (largest ``(I1b - 3) / Jm`` over the quadrature points; 1 is the lock)."""
    return {**strains(problem, z), "max_abs_dilatation": float(np.max(np.abs(problem.dilatation(z) - 1.0))),
            "max_lock_fraction": problem.lock_fraction(z)}


def solve_cell_3d(cfg: dict, H_over_L: float, d1_over_L: float, variant: SolidVariant,
                  solver: dict | None = None, start_ratio: float = 10.0) -> Solved:
    """Inflate the 3D cell to ``Pbar``: the record (strains, path, cost: unknowns, time, peak memory) and state.

    Two continuations: the pressure ramped to ``Pbar`` with a soft bulk modulus
    ``K0 = start_ratio mu`` (:func:`kirigami.fem.newton.solve_path`, the record's ``path``),
    then at ``Pbar`` the bulk modulus raised to ``K = bulk_ratio mu`` in ``ln K``
    (:class:`BulkRamp` followed by :func:`kirigami.fem.continuation.continuation` with the
    secant predictor, the shifted Newton of :mod:`kirigami.fem.shifted_newton` and ``BULK_RAMP``'s
    step control, the record's ``bulk_path``); the strains are those at ``K``, ``shifted_iterations``
    the ramp's Newton iterations that needed a shift, ``stable`` whether the tangent at the last
    ``K`` converged is positive definite, ``descents`` the long solves past a lost equilibrium that
    converged (up to two of 40 iterations, where the ramp's steps of 12 would have ended it).  With the stated ``K`` from
    the start, Newton crawls: the slit's bonded elastomer is pulled into a large
    hydrostatic tension whose geometric stiffness makes the tangent nearly singular.
    ``solver``: keys of the config's ``solver`` section replaced for this solve.
    """
    t0 = time.perf_counter()
    mesh = solid_cell_mesh(cfg, H_over_L, d1_over_L, variant)
    start = replace(variant, bulk_ratio=min(start_ratio, variant.bulk_ratio))
    problem = cell_3d_problem(cfg, mesh, start)
    log.info("3D cell H/L=%.3f delta1/L=%.3f %s: %d unknowns, %d tetrahedra", H_over_L, d1_over_L, variant,
             problem.n, mesh.mesh.t.shape[1])
    header = {"H_over_L": H_over_L, "delta1_over_L": d1_over_L, **variant.__dict__}
    cfg = {**cfg, "solver": {**cfg["solver"], **(solver or {})}}
    describe = lambda z: describe_3d(problem, z)  # noqa: E731
    solved = inflate_state(cfg, problem, describe, header, time.perf_counter() - t0)
    record = solved.record
    record.pop("triangles", None)
    record["tetrahedra"] = int(mesh.mesh.t.shape[1])
    z = solved.z
    if record["converged"] and variant.bulk_ratio > start.bulk_ratio:
        t1 = time.perf_counter()
        mu = cfg["elastomer"]["mu_MPa"]
        ramp = continuation(BulkRamp(problem, start.bulk_ratio * mu, variant.bulk_ratio * mu), z,
                            replace(NewtonSettings.from_config(cfg["solver"]), max_iter=12), BULK_RAMP,
                            describe=describe)
        keys = list(describe(z))
        record.update({
            "converged": ramp.converged, "reason": ramp.reason, "bulk_ramp_reached": ramp.load,
            "newton_iterations": record["newton_iterations"] + ramp.iterations,
            "cutbacks": record["cutbacks"] + ramp.cutbacks, "solve_s": record["solve_s"] + time.perf_counter() - t1,
            "shifted_iterations": ramp.shifted_iterations, "stable": ramp.stable, "descents": ramp.descents,
            "bulk_path": [{"bulk_ratio": start.bulk_ratio * (variant.bulk_ratio / start.bulk_ratio) ** st["load"],
                           "iterations": st["iterations"], "shifted": st["shifted"],
                           **({"descent": True} if st.get("descent") else {}), **{k: st[k] for k in keys}}
                          for st in ramp.steps],
        })
        reached = ramp.steps[-1] if ramp.steps else {"load": 0.0, **record["path"][-1]}
        record["bulk_ratio_reached"] = start.bulk_ratio * (variant.bulk_ratio / start.bulk_ratio) ** reached["load"]
        record["reached"] = {k: reached[k] for k in keys}  # the strains at the stiffest K converged
        record.update(describe(ramp.z) if ramp.converged else dict.fromkeys(keys))
        z = ramp.z
    record["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return Solved(record, problem, z)


def variant_of(section: dict, **changes) -> SolidVariant:
    """The base variant of the ``cell_3d`` config section, with ``changes``."""
    base = SolidVariant(n_plastic=section["layers_plastic"], n_film=section["layers_film"],
                        size_factor=section["size_factor"], bulk_ratio=section["bulk_ratio"])
    return replace(base, **changes)
