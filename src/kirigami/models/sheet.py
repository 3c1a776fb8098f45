"""The periodic kirigami sheet under pressure: plastic and elastomer fields, macro kinematics.

Unknowns (DESIGN.md section 3): the plastic fluctuation ``w_p`` on the nodes of
the material region, the elastomer fluctuation ``w_e`` on the whole sheet (slits
included), both periodic, and the macro unknowns ``m`` of the kinematics,

    u_p = phi(X; m) - X + w_p,   u_e = phi(X; m) - X + w_e,   F = sum_k m_k E_k(X) + grad w,

``phi`` linear in ``m`` with ``grad phi = sum_k m_k E_k`` (for a unit cell
``phi = Fbar X``, ``Fbar = [[lam_phi, gamma], [0, lam_z]]``).  The total potential

    Pi = int_plastic W_p(F_p) dA + int_sheet W_gent(F_e) dA
         + int_plastic psi(|w_e - w_p|^2) dA + Pi_ext(m; load)

is minimised by :mod:`kirigami.fem.newton`.  One plastic node is pinned (rigid
translation).  With the ``smeared`` elastomer the coating has no field of its
own (``w_e = 0``: it sees the macro kinematics only) and there is no interface.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from kirigami.fem import assembly as fem
from kirigami.fem.materials import GentMembrane, InterfaceLaw, NeoHookePlaneStress


@dataclass(frozen=True)
class Materials:
    plastic: NeoHookePlaneStress
    elastomer: GentMembrane
    interface: InterfaceLaw
    elastomer_model: str = "two_field"

    @classmethod
    def from_config(cls, cfg: dict) -> "Materials":
        """Plastic, Gent coating and interface (``k = k_factor 4 mu / t_f``, ``t_f = (t_e - t_p)/2``)."""
        p, e, i = cfg["plastic"], cfg["elastomer"], cfg["interface"]
        t_f = 0.5 * (e["thickness_mm"] - p["thickness_mm"])
        k = i["k_factor"] * 4.0 * e["mu_MPa"] / t_f
        return cls(
            plastic=NeoHookePlaneStress(E=p["E_MPa"], nu=p["nu"], t=p["thickness_mm"]),
            elastomer=GentMembrane(mu=e["mu_MPa"], Jm=e["Jm"], t=e["thickness_mm"]),
            interface=InterfaceLaw(k=k, law=i["law"], slip_limit=i["slip_limit_mm"]),
            elastomer_model=e["model"],
        )


@dataclass(frozen=True)
class Kinematics:
    """Macro kinematics linear in ``m``: ``E(X)`` (n_m, 2, 2, ...) and ``phi(X) = sum_k m_k Phi_k(X)``."""

    names: tuple[str, ...]
    initial: np.ndarray
    E: Callable[[np.ndarray], np.ndarray]
    Phi: Callable[[np.ndarray], np.ndarray]  # (n_m, 2, ...) position functions


def affine_kinematics(extra: tuple[str, ...] = (), E_extra=None, Phi_extra=None) -> Kinematics:
    """``Fbar = [[lam_phi, gamma], [0, lam_z]]`` plus optional extra unknowns (e.g. the ring's bending)."""
    basis = np.zeros((3, 2, 2))
    basis[0, 0, 0] = basis[1, 0, 1] = basis[2, 1, 1] = 1.0

    def E(X):
        Ek = np.broadcast_to(basis.reshape(3, 2, 2, *([1] * (X.ndim - 1))), (3, 2, 2, *X.shape[1:]))
        return Ek if E_extra is None else np.concatenate([Ek, E_extra(X)], axis=0)

    def Phi(X):
        P = np.einsum("kad,d...->ka...", basis, X)
        return P if Phi_extra is None else np.concatenate([P, Phi_extra(X)], axis=0)

    names = ("lam_phi", "gamma", "lam_z") + tuple(extra)
    return Kinematics(names=names, initial=np.r_[1.0, 0.0, 1.0, np.zeros(len(extra))], E=E, Phi=Phi)


class SheetProblem:
    """Total potential of a periodic sheet, its gradient and tangent, over the reduced unknowns.

    ``external(m, load) -> (Pi_ext, dPi_ext/dm, d2Pi_ext/dm2)`` is the pressure's potential.
    With ``prescribed`` (values of the macro unknowns) the macro kinematics are
    given instead of solved for: ``F = Fbar(X) + grad w`` with ``Fbar`` fixed, the
    unknowns are the fluctuations only and ``external`` is not used (a
    strain-driven cell, the set-up of the FElupe comparison in ``benchmarks/``).
    """

    def __init__(self, sheet_mesh, materials: Materials, kinematics: Kinematics, external, order: int = 2,
                 prescribed: np.ndarray | None = None):
        if prescribed is not None:
            prescribed = np.asarray(prescribed, dtype=float)
            if prescribed.shape != (len(kinematics.names),):
                raise ValueError(f"prescribed: {len(kinematics.names)} macro values {kinematics.names} expected, "
                                 f"got shape {prescribed.shape}")
            external = _no_external
        self.prescribed = prescribed
        self.sm, self.mats, self.kin, self.external = sheet_mesh, materials, kinematics, external
        mesh = sheet_mesh.mesh
        plastic_el = np.asarray(mesh.subdomains["plastic"])
        self.plastic = fem.Region(mesh, order, elements=plastic_el)
        self.coat = fem.Region(mesh, order)
        two_field = materials.elastomer_model == "two_field"
        doflocs = self.coat.basis.doflocs
        H = sheet_mesh.height if sheet_mesh.periodic_y else None
        self.index_p, n_p = fem.periodic_masters(doflocs, np.unique(self.plastic.dofs), sheet_mesh.width, H)
        self.index_e, n_e = fem.periodic_masters(doflocs, np.arange(doflocs.shape[1]), sheet_mesh.width, H)
        n_e = n_e if two_field else 0
        n_m = len(kinematics.names) if prescribed is None else 0
        self.n_p, self.n_e, self.n_m = n_p, n_e, n_m
        n_raw = 2 * n_p + 2 * n_e + n_m
        macro_raw = np.arange(2 * n_p + 2 * n_e, n_raw)
        # pin the plastic master nearest the sheet's centre (rigid translation)
        centre = np.array([sheet_mesh.width / 2, sheet_mesh.height / 2])
        cand = np.flatnonzero(self.index_p >= 0)
        pin = self.index_p[cand[np.argmin(np.linalg.norm(doflocs[:, cand].T - centre, axis=1))]]
        self.perm, self.n = fem.compact_numbering(n_raw, np.array([2 * pin, 2 * pin + 1]))
        self.macro = self.perm[macro_raw]

        def with_macro(idx_w, n_el):
            return self.perm[np.vstack([idx_w, np.broadcast_to(macro_raw[:, None], (n_m, n_el))])]

        def field_term(region, idx_w, material, name):
            """``F = sum_k m_k E_k + grad w`` (macro unknowns) or ``Fbar + grad w`` (prescribed)."""
            E = kinematics.E(region.X)
            density = fem.hyperelastic_density(material)
            if prescribed is None:
                return fem.Term(with_macro(idx_w, idx_w.shape[1]), fem.gradient_operator(region, E), region.dx,
                                density, name)
            Fbar = np.einsum("k,kab...->ab...", prescribed, E).reshape(4, *region.dx.shape)
            return fem.OffsetTerm(self.perm[idx_w], fem.gradient_operator(region, E[:0]), region.dx, Fbar, density, name)

        terms = [field_term(self.plastic, fem.vector_index(self.index_p, self.plastic.dofs, 0), materials.plastic,
                            "plastic")]
        ne_c = self.coat.dofs.shape[1]
        if two_field:
            idx_e = fem.vector_index(self.index_e, self.coat.dofs, 2 * n_p)
        else:
            idx_e = np.full((2 * self.coat.dofs.shape[0], ne_c), n_raw)
        terms.append(field_term(self.coat, idx_e, materials.elastomer, "elastomer"))
        if two_field:
            iface = fem.Region(mesh, order, elements=plastic_el, intorder=2 * order)
            idx = np.vstack([fem.vector_index(self.index_p, iface.dofs, 0), fem.vector_index(self.index_e, iface.dofs, 2 * n_p)])
            terms.append(fem.Term(self.perm[idx], fem.slip_operator(iface), iface.dx,
                                  fem.interface_density(materials.interface), "interface"))
        self.terms = terms
        self.assembler = fem.Assembler(terms, self.n)
        self.z0 = np.zeros(self.n)
        if prescribed is None:
            self.z0[self.macro] = kinematics.initial
            _, g, _ = external(kinematics.initial, 1.0)
        else:  # the out-of-balance force of the affine state
            g = self.assembler.gradient(self.z0)[1]
        self.force_scale = float(np.linalg.norm(g)) or 1.0
        self._macro_pos = None

    # -- potential ---------------------------------------------------------------------------
    def m(self, z: np.ndarray) -> np.ndarray:
        return z[self.macro] if self.prescribed is None else self.prescribed

    def energy(self, z: np.ndarray, load: float) -> float:
        return self.assembler.energy(z) + self.external(self.m(z), load)[0]

    def gradient(self, z: np.ndarray, load: float):
        """``(Pi, r)``: the total potential and its gradient."""
        Pi, r = self.assembler.gradient(z)
        if self.prescribed is not None:
            return Pi, r
        e, g, _ = self.external(self.m(z), load)
        r[self.macro] += g
        return Pi + e, r

    def tangent(self, z: np.ndarray, load: float):
        """``K = d r / d z`` (:class:`fem.SymmetricMatrix` on the fixed pattern)."""
        K = self.assembler.tangent(z)
        if self.prescribed is None:
            if self._macro_pos is None:  # the macro-macro block, each pair once in the upper triangle
                a, b = np.triu_indices(self.n_m)
                self._macro_pairs = (a, b)
                self._macro_pos = K.position(self.macro[a], self.macro[b])
            a, b = self._macro_pairs
            K.data[self._macro_pos] += self.external(self.m(z), load)[2][a, b]
        return K

    def assemble(self, z: np.ndarray, load: float):
        return (*self.gradient(z, load), self.tangent(z, load))

    # -- fields ------------------------------------------------------------------------------
    def _nodal_w(self, z: np.ndarray, index: np.ndarray, offset: int):
        """Fluctuation at the mesh vertices of the field numbered by ``index`` (and where it lives)."""
        s = index[: self.sm.mesh.p.shape[1]]
        ok = s >= 0
        raw = offset + 2 * np.where(ok, s, 0)[:, None] + np.arange(2)
        return np.append(z, 0.0)[self.perm[raw]], ok

    def nodal_fields(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """Displacements ``u_p`` (NaN off the plastic) and ``u_e`` at the mesh vertices, (n_nodes, 2)."""
        X = self.sm.mesh.p
        affine = np.einsum("k,ka...->a...", self.m(z), self.kin.Phi(X)).T - X.T
        w_p, on_plastic = self._nodal_w(z, self.index_p, 0)
        u_p = np.where(on_plastic[:, None], affine + w_p, np.nan)
        u_e = affine + (self._nodal_w(z, self.index_e, 2 * self.n_p)[0] if self.n_e else 0.0)
        return {"u_plastic": u_p, "u_elastomer": u_e}


def _no_external(m: np.ndarray, load: float):
    """No load: a strain-driven problem's external potential."""
    return 0.0, np.zeros_like(m), np.zeros((m.size, m.size))
