"""The column's FE problem (DESIGN.md section 8): numbering, terms, potential and the read-out of its rows.

The kinematics, the pressure through the volume and the rows' read-out are in the docstring of
:mod:`kirigami.models.column`; the volume term itself in :mod:`kirigami.models.column_volume`.
"""

from __future__ import annotations

import meshio
import numpy as np

from kirigami.fem import assembly as fem
from kirigami.geometry import sheet as geometry
from kirigami.models.column_volume import EdgeLine, LoadFactor, volume_terms, width_mean
from kirigami.models.sheet import Materials

TOPS = ("flat", "free")


class ColumnProblem:
    """Total potential of the column, its gradient and tangent over the reduced unknowns.

    Raw unknowns: ``w_p`` (2 per plastic master), ``w_e`` (2 per elastomer
    master), ``lam_k`` (one per edge DOF, bottom to top).  Fixed: ``u_y`` of
    both fields on ``Y = 0`` and ``u_x`` of the plastic master nearest
    ``(L/2, 0)`` (rotation about the axis).  ``top = "flat"``: the top edge's
    ``u_y`` (both fields) is one unknown, the cap's axial displacement (a cap
    glued on, free to move); ``"free"``: no condition at the top.
    ``lam_groups`` (one id per edge DOF) ties ``lam_k`` of equal id into one
    unknown (e.g. all equal: the cell's single hoop stretch, for the checks).
    """

    def __init__(self, sheet_mesh, sheet: geometry.Sheet, materials: Materials, Pbar: float, n_phi: int,
                 order: int = 2, top: str = "flat", lam_groups=None):
        if materials.elastomer_model != "two_field":
            raise ValueError("the column model reads the meridian's arc length off the elastomer field: "
                             "elastomer.model must be 'two_field'")
        if top not in TOPS:
            raise ValueError(f"top = {top!r}: allowed are 'flat' (the cap: one axial displacement for the "
                             "whole top edge) and 'free'")
        self.sm, self.sheet, self.mats, self.order, self.top = sheet_mesh, sheet, materials, order, top
        self.Pbar, self.n_phi = float(Pbar), int(n_phi)
        self.W, self.Ht = sheet_mesh.width, sheet_mesh.height  # W: L times the cells around the strip holds
        self.R = self.n_phi * sheet.L / (2.0 * np.pi)
        self.plastic_el = np.asarray(sheet_mesh.mesh.subdomains["plastic"])
        self.coat = fem.Region(sheet_mesh.mesh, order)
        self.plastic = fem.Region(sheet_mesh.mesh, order, elements=self.plastic_el)
        self.doflocs = self.coat.basis.doflocs
        self.tol = 1e-8 * max(self.W, self.Ht)
        self.index_p, self.n_p = fem.periodic_masters(self.doflocs, np.unique(self.plastic.dofs), self.W, None)
        self.index_e, self.n_e = fem.periodic_masters(self.doflocs, np.arange(self.doflocs.shape[1]), self.W, None)
        self._number_edge()
        self.off_e, self.off_l = 2 * self.n_p, 2 * self.n_p + 2 * self.n_e
        self.n_raw = self.off_l + self.n_lam
        self.perm, self.n = self._reduced_numbering(lam_groups)
        self._load = LoadFactor()
        self.terms = self._terms()
        self.assembler = fem.Assembler(self.terms, self.n)
        self.z0 = np.zeros(self.n)
        self.z0[self.perm[self.off_l: self.off_l + self.n_lam]] = 1.0
        self._load.value = 1.0
        g = self.assembler.gradient(self.z0, key=1.0)[1]
        self.force_scale = float(np.linalg.norm(g)) or 1.0

    # -- numbering ---------------------------------------------------------------------------
    def _number_edge(self) -> None:
        """The edge ``x = 0``, bottom to top (``edge``, ``n_lam``), and the ``lam_k`` of every DOF on ``x = L``."""
        doflocs, tol, order = self.doflocs, self.tol, self.order
        edge = np.flatnonzero(np.abs(doflocs[0]) < tol)
        edge = edge[np.argsort(doflocs[1, edge])]
        self.edge_dofs, self.Y_edge = edge, doflocs[1, edge]
        M = edge.size
        if (M - 1) % order:
            raise RuntimeError(f"{M} DOFs on the edge x = 0 do not make whole facets of order {order}")
        self.n_lam = M
        self.edge = EdgeLine(self.Y_edge, order)
        slave = np.flatnonzero(np.abs(doflocs[0] - self.W) < tol)
        k = np.searchsorted(self.Y_edge, doflocs[1, slave] - tol)
        if np.any(k >= M) or np.any(np.abs(self.Y_edge[np.minimum(k, M - 1)] - doflocs[1, slave]) > tol):
            raise RuntimeError("a DOF on x = L has no partner on x = 0: the mesh is not periodic around")
        self.lam_of_dof = np.full(doflocs.shape[1], -1, dtype=np.int64)
        self.lam_of_dof[slave] = k

    def _reduced_numbering(self, lam_groups):
        """``(perm, n)``: the raw unknowns less the fixed ones, with the tied ones merged."""
        doflocs, tol, off_e, off_l = self.doflocs, self.tol, self.off_e, self.off_l
        # fixed: u_y on the bottom edge (both fields), u_x of one plastic master (rotation about the axis)
        bottom = np.abs(doflocs[1]) < tol
        fix_p = np.unique(self.index_p[bottom & (self.index_p >= 0)])
        fix_e = np.unique(self.index_e[bottom])
        cand = np.flatnonzero((self.index_p >= 0) & bottom)
        if cand.size == 0:
            raise RuntimeError("no plastic on the bottom edge to hold the column")
        pin = self.index_p[cand[np.argmin(np.abs(doflocs[0, cand] - self.W / 2))]]
        fixed = np.concatenate([2 * fix_p + 1, off_e + 2 * fix_e + 1, [2 * pin]])
        tied = np.zeros(0, dtype=np.int64)
        if self.top == "flat":
            at_top = np.abs(doflocs[1] - self.Ht) < tol
            tied = np.concatenate([2 * np.unique(self.index_p[at_top & (self.index_p >= 0)]) + 1,
                                   off_e + 2 * np.unique(self.index_e[at_top]) + 1])
        ties = [tied] if tied.size else []
        if lam_groups is not None:  # lam_k sharing a group id are one unknown
            g = np.asarray(lam_groups)
            ties += [off_l + np.flatnonzero(g == v) for v in np.unique(g)]
        merged = np.concatenate([t[1:] for t in ties]) if ties else np.zeros(0, dtype=np.int64)
        perm, n = fem.compact_numbering(self.n_raw, np.concatenate([fixed, merged]))
        for t in ties:  # e.g. the top edge's u_y: one unknown, the cap's displacement
            perm[t[1:]] = perm[t[0]]
        return perm, n

    # -- terms -------------------------------------------------------------------------------
    def _terms(self) -> list:
        """Plastic and elastomer (apart where they touch the jump), interface, volume terms (the last)."""
        mesh, mats, order = self.sm.mesh, self.mats, self.order
        terms = []
        for name, region_el, index, offset, material in (
                ("plastic", self.plastic_el, self.index_p, 0, mats.plastic),
                ("elastomer", np.arange(mesh.t.shape[1]), self.index_e, self.off_e, mats.elastomer)):
            touch = self._touches_jump(region_el)
            for part, els in (("jump", region_el[touch]), ("inner", region_el[~touch])):
                if els.size:
                    terms.append(self._field_term(els, index, offset, material, f"{name}_{part}", part == "jump"))
        iface = fem.Region(mesh, order, elements=self.plastic_el, intorder=2 * order)
        idx = np.vstack([fem.vector_index(self.index_p, iface.dofs, 0),
                         fem.vector_index(self.index_e, iface.dofs, self.off_e)])
        terms.append(fem.Term(self.perm[idx], fem.slip_operator(iface), iface.dx,
                              fem.interface_density(mats.interface), "interface"))
        region = fem.Region(mesh, order, intorder=2 * order)
        vol, self._vol_q = volume_terms(region, self.edge, self.off_e + 2 * self.index_e[region.dofs] + 1, self.off_l,
                                        self.n_raw, self.perm, self.Pbar / 2.0, self.R, self._load)
        self.n_volume_terms = len(vol)
        return terms + vol

    def _touches_jump(self, elements: np.ndarray) -> np.ndarray:
        """Elements (of the full mesh) with a DOF on ``x = L``."""
        dofs = self.coat.basis.element_dofs[:, elements]
        return np.any(self.lam_of_dof[dofs] >= 0, axis=0)

    def _field_term(self, elements, index, offset, material, name, jump: bool) -> fem.OffsetTerm:
        """``F = I + grad u`` on ``elements``; with ``jump`` the ``lam_k`` rows of the DOFs on ``x = L``."""
        region = fem.Region(self.sm.mesh, self.order, elements=elements)
        dofs = region.dofs
        nb, ne = dofs.shape
        nq = region.dx.shape[1]
        G = fem.gradient_operator(region, np.zeros((0, 2, 2, ne, nq)))
        idx = fem.vector_index(index, dofs, offset)
        eps0 = np.zeros((4, ne, nq))
        eps0[0] = eps0[3] = 1.0
        if jump:
            k = self.lam_of_dof[dofs]  # (nb, ne)
            on = k >= 0
            idx_l = np.where(on, self.off_l + np.where(on, k, 0), self.n_raw)
            Gl = np.zeros((nb, 4, ne, nq))
            Gl[:, 0:2] = self.W * region.dphi * on[:, None, :, None]  # e_x (x) L grad N_i
            eps0 = eps0 - Gl.sum(axis=0)  # at lam = 1 the jump vanishes
            idx = np.vstack([idx, idx_l])
            G = np.concatenate([G, Gl], axis=0)
        return fem.OffsetTerm(self.perm[idx], G, region.dx, eps0, fem.hyperelastic_density(material), name)

    # -- potential ---------------------------------------------------------------------------
    def energy(self, z: np.ndarray, load: float) -> float:
        self._load.value = load
        return self.assembler.energy(z)

    def gradient(self, z: np.ndarray, load: float):
        self._load.value = load
        return self.assembler.gradient(z, key=load)

    def tangent(self, z: np.ndarray, load: float):
        self._load.value = load
        return self.assembler.tangent(z, key=load)

    def assemble(self, z: np.ndarray, load: float):
        self._load.value = load
        return self.assembler.assemble(z, key=load)

    def volume_potential(self, z: np.ndarray, load: float = 1.0):
        """``(Pi_ext, dPi_ext/dz, d2Pi_ext/dz2)`` of the volume term alone (for the checks)."""
        self._load.value = load
        return fem.Assembler(self.terms[-self.n_volume_terms:], self.n).assemble(z)

    def affine_state(self, lam_phi, lam_z: float = 1.0) -> np.ndarray:
        """Unknowns of ``u = (lam_phi(Y) - 1) x e_x + (lam_z - 1) Y e_y`` for both fields (``lam_phi`` a callable).

        (The bottom stays held: ``u_y = 0`` at ``Y = 0``.)  For checks and initial guesses.
        """
        X, Y = self.doflocs
        u = np.column_stack([(lam_phi(Y) - 1.0) * X, (lam_z - 1.0) * Y])
        return self.state_of(u, u, lam_phi(self.Y_edge))

    def state_of(self, u_plastic: np.ndarray, u_elastomer: np.ndarray, lam_edge: np.ndarray) -> np.ndarray:
        """Unknowns of the displacements ``u_plastic``, ``u_elastomer`` given at every scalar DOF ((n_dofs, 2),
        the whole displacement, jump included; only the plastic's DOFs of ``u_plastic`` are read) and ``lam_phi``
        at the edge DOFs (bottom to top).  A master takes the value at its own location (``x < W``, where the
        jump is zero); the fixed unknowns stay zero.
        """
        z = np.zeros(self.n_raw + 1)  # the last entry: the raw zero slot
        X = self.doflocs[0]
        for index, offset, u in ((self.index_p, 0, u_plastic), (self.index_e, self.off_e, u_elastomer)):
            ok = np.flatnonzero(index >= 0)
            ok = ok[X[ok] < self.W - 1e-8 * self.W]  # the master's own location, not its image on x = L
            s = index[ok]
            z[offset + 2 * s] = u[ok, 0]
            z[offset + 2 * s + 1] = u[ok, 1]
        z[self.off_l: self.off_l + self.n_lam] = lam_edge
        out = np.zeros(self.n + 1)
        out[self.perm] = z  # fixed unknowns land in the discarded slot n
        return out[: self.n]

    # -- results -----------------------------------------------------------------------------
    def _raw(self, z: np.ndarray, raw: np.ndarray) -> np.ndarray:
        return np.append(z, 0.0)[self.perm[raw]]

    def edge_state(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """``lam_phi`` and ``r = R lam_phi`` at the edge DOFs (bottom to top)."""
        lam = self._raw(z, self.off_l + np.arange(self.n_lam))
        return {"Y": self.Y_edge.copy(), "lam_phi": lam, "r": self.R * lam}

    def lam_at(self, z: np.ndarray, Y) -> np.ndarray:
        """``lam_phi(Y)``, the edge's 1D interpolation."""
        return self.edge.interpolate(self.edge_state(z)["lam_phi"], Y)

    def integrals(self, z: np.ndarray, Y) -> dict[str, np.ndarray]:
        """At the heights ``Y``: ``int_0^Y lam_phi``, the mean arc length ``s(Y) = int_0^Y <F_e22> dY`` and
        the height ``z(Y) = int_0^Y <sqrt(F_e22^2 - r'^2)> dY`` (``<.>`` the mean over the width).

        ``int lam_phi`` is exact (the edge facets, split at ``Y``); the area
        integrals count the volume term's quadrature points below ``Y`` (exact
        up to the quadrature points of the elements ``Y`` cuts).
        """
        Y = np.asarray(Y, dtype=float)
        ze = np.append(z, 0.0)
        yq, c_dx, zp_dx = [], [], []
        for term, y in zip(self.terms[-self.n_volume_terms:], self._vol_q):
            a, b, c = term.strain(ze)
            yq.append(y.ravel())
            c_dx.append((c * term.dx).ravel())
            zp_dx.append((np.sqrt(np.maximum(c**2 - (self.R * b) ** 2, 0.0)) * term.dx).ravel())
        yq = np.concatenate(yq)
        order = np.argsort(yq, kind="stable")
        cum_s = np.r_[0.0, np.cumsum(np.concatenate(c_dx)[order])] / self.W
        cum_z = np.r_[0.0, np.cumsum(np.concatenate(zp_dx)[order])] / self.W
        below = np.searchsorted(yq[order], Y, side="right")
        # s(Y) itself from the coating's u_y sampled across the width (exact up to the sampling); the
        # binned area integrals give only z - s, the small part due to r'
        s = Y + self.width_mean_uy(z, Y)
        int_lam = self.edge.integral(self.edge_state(z)["lam_phi"], Y)
        return {"int_lam": int_lam, "s": s, "z": s + (cum_z - cum_s)[below]}

    def width_mean_uy(self, z: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """Mean of the coating's ``u_y`` over ``x`` at the heights ``Y`` (exact line integrals, P2 only)."""
        if self.order != 2:
            raise NotImplementedError("the width mean is written for P2")
        u = self._raw(z, self.off_e + 2 * self.index_e + 1)  # every scalar DOF's u_{e,y} (no jump in y)
        return width_mean(self.sm.mesh, self.coat.basis.element_dofs, u, Y, self.Ht, self.W)

    def volume(self, z: np.ndarray) -> float:
        """Enclosed volume ``pi int r^2 z' dY`` of the whole balloon (``n_phi`` columns), mm^3."""
        return float(-self.volume_potential(z, 1.0)[0] * 2.0 * np.pi * self.R / (self.Pbar * self.W) * self.R)

    def rows(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """Per row: ``r`` (R times the mean ``lam_phi``), ``z`` (middle of the row's extent), strains, mm."""
        Yb = self.sheet.row_bottoms
        I = self.integrals(z, Yb)
        H = np.diff(Yb)
        lam = np.diff(I["int_lam"]) / H
        return {"Y_bottom_mm": Yb[:-1], "H_mm": H, "eps_phi": lam - 1.0, "eps_z": np.diff(I["s"]) / H - 1.0,
                "r_mm": self.R * lam, "z_mm": 0.5 * (I["z"][:-1] + I["z"][1:]), "z_top_mm": float(I["z"][-1]),
                "z_bottom_mm": I["z"][:-1]}

    def summary(self, z: np.ndarray) -> dict[str, float]:
        """The scalars logged at every load step."""
        r = self.rows(z)
        return {"eps_phi_min": float(r["eps_phi"].min()), "eps_phi_max": float(r["eps_phi"].max()),
                "z_top_mm": r["z_top_mm"]}

    def nodal_fields(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """Displacements ``u_p`` (NaN off the plastic) and ``u_e`` at the mesh vertices, (n_nodes, 2)."""
        nv = self.sm.mesh.p.shape[1]
        jump = np.zeros((nv, 2))
        k = self.lam_of_dof[:nv]
        on = k >= 0
        jump[on, 0] = self.W * (self._raw(z, self.off_l + k[on]) - 1.0)

        def field(index, offset):
            s = index[:nv]
            ok = s >= 0
            raw = offset + 2 * np.where(ok, s, 0)[:, None] + np.arange(2)
            return self._raw(z, raw) + jump, ok

        u_p, on_p = field(self.index_p, 0)
        u_e, _ = field(self.index_e, self.off_e)
        return {"u_plastic": np.where(on_p[:, None], u_p, np.nan), "u_elastomer": u_e}

    def vtu_fields(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """The vertex fields of ``column.vtu``: both displacement fields and ``lam_phi(Y)`` of each vertex's height
        (for :func:`kirigami.fem.vtu.write_sheet_vtu`, which adds the plastic mask)."""
        return {**self.nodal_fields(z), "lam_phi_of_Y": self.lam_at(z, self.sm.mesh.p[1])}

    def profile_mesh(self, z: np.ndarray) -> meshio.Mesh:
        """The FE meridian ``(r(Y), 0, z(Y))`` at the edge DOFs as a polyline, with ``Y``, ``lam_phi``, ``s``."""
        e = self.edge_state(z)
        I = self.integrals(z, e["Y"])
        zz = I["z"]
        pts = np.c_[e["r"], np.zeros_like(zz), zz]
        lines = np.c_[np.arange(len(zz) - 1), np.arange(1, len(zz))]
        return meshio.Mesh(pts, [("line", lines)], point_data={"Y_mm": e["Y"], "lam_phi": e["lam_phi"], "s_mm": I["s"]})
