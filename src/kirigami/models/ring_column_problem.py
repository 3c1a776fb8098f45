r"""The ring column's FE problem (:mod:`kirigami.models.ring_column`): numbering, terms, potential, read-out.

The sheet ``[0, W] x [0, H_t]``, ``W = n_phi L``, holds rows of ``n_phi`` cells; it is periodic around
with the hoop jump of the column model and carries the ring model's cosine tilt as a field along the
height.  Unknowns: the fluctuations ``w_p``, ``w_e`` (two per periodic master), and two fields on 1D
Lagrange lines along ``Y`` (:class:`~kirigami.models.column_volume.EdgeLine`): ``lam_phi(Y)`` (P2, one
element per row) and the tilt amplitude ``a(Y)`` (P1, its nodes at the row boundaries).  Displacement
(both fields, ``c(x) = cos(2 pi (x - x_s)/W)``, ``x_s`` the centre of cell 0):

.. math::

    u = (\lambda_\varphi(Y) - 1)\,x\,e_x + a(Y)\,c(x)\,e_y + w,

the hoop part carried, as in the column, by a jump ``(lam_phi(Y_j) - 1) W`` on the DOFs of ``x = W``.
The strain is measured in the frame of the tilted cross-sections (docs/model.md, the ring column):
``F = I + grad w + (jump) + a'(Y) c(x) e_y (x) e_y``; the term ``a c'(x) e_y (x) e_x`` of the plane
gradient is the drilling rotation of the cross-section at ``+-90 deg`` and strains nothing (exact for
``F_11 = lam_phi``).  A single row with ``a`` linear over it is the ring model's ``a c(x) y/H``
without that shear.

Held: ``u_y`` of both fields on ``Y = 0`` and ``a(0) = 0`` (the base, flat and untilted), ``u_x`` of
one plastic master there (rotation about the axis).  The top cap: ``w_y`` of the top edge is one
unknown (both fields), so the cap stays a plane, moving by it and tilting by ``a(H_t)``.

Pressure: through the enclosed volume of the bent tube, the column's density
``-(Pbar/2) lam^2 sqrt(F_e22^2 - R^2 lam'^2)`` (:func:`~kirigami.models.column_volume.volume_density`)
with ``F_e22`` the whole meridian stretch (tilt included).  By Pappus a slice of a tube of circular
sections encloses ``pi r^2 ds_c``, ``ds_c`` its centre line's length, and the meridian at ``phi`` has
``sqrt(ds_phi^2 - dr^2) = (1 - kappa r cos phi) ds_c``, whose mean over ``phi`` is ``ds_c``: the
width mean of the density is the bent tube's volume exactly.
"""

from __future__ import annotations

import numpy as np

from kirigami.fem import assembly as fem
from kirigami.geometry import sheet as geometry
from kirigami.models.column_volume import EdgeLine, LoadFactor, volume_density, width_mean
from kirigami.models.sheet import Materials


def line_slots(line: EdgeLine, Y: np.ndarray):
    """The nodes of ``line`` each element's points ``Y (ne, m)`` see, and their weights there.

    Returns ``nodes (K, ne)`` (``-1`` past the line's end), ``N`` and ``dN/dY`` ``(K, ne, m)``: the
    field at point ``q`` of element ``e`` is ``sum_k N[k, e, q] f[nodes[k, e]]``.
    """
    p = line.order
    j, N, dN = line.weights(Y)
    jmin = j.min(axis=1)
    K = p * int((j.max(axis=1) - jmin).max()) + p + 1
    slot = p * (j - jmin[:, None])
    e, q = np.indices(j.shape)
    WN, WdN = np.zeros((K, *j.shape)), np.zeros((K, *j.shape))
    for a in range(p + 1):
        WN[slot + a, e, q] = N[a]
        WdN[slot + a, e, q] = dN[a]
    nodes = p * jmin[None, :] + np.arange(K)[:, None]
    return np.where(nodes < line.Y.size, nodes, -1), WN, WdN


def row_lines(row_bottoms: np.ndarray) -> tuple[EdgeLine, EdgeLine]:
    """``lam_phi``'s line (P2, one element per row) and ``a``'s (P1, the row boundaries)."""
    mid = 0.5 * (row_bottoms[:-1] + row_bottoms[1:])
    lam_Y = np.sort(np.r_[row_bottoms, mid])
    return EdgeLine(lam_Y, 2), EdgeLine(np.asarray(row_bottoms, dtype=float), 1)


class RingColumnProblem:
    """Total potential of the ring column, its gradient and tangent over the reduced unknowns.

    Raw unknowns: ``w_p`` (2 per plastic master), ``w_e`` (2 per elastomer master), ``lam_k`` (the
    ``lam`` line's nodes), ``a_k`` (the row boundaries, bottom to top).
    """

    def __init__(self, sheet_mesh, sheet: geometry.Sheet, materials: Materials, Pbar: float, order: int = 2):
        if materials.elastomer_model != "two_field":
            raise ValueError("the ring column reads the meridian's arc length off the elastomer field: "
                             "elastomer.model must be 'two_field'")
        self.sm, self.sheet, self.mats, self.order, self.Pbar = sheet_mesh, sheet, materials, order, float(Pbar)
        self.W, self.Ht = sheet_mesh.width, sheet_mesh.height
        self.R, self.k, self.x_s = self.W / (2.0 * np.pi), 2.0 * np.pi / self.W, 0.5 * sheet.L
        self.lam_line, self.a_line = row_lines(sheet.row_bottoms)
        mesh = sheet_mesh.mesh
        self.plastic_el = np.asarray(mesh.subdomains["plastic"])
        self.coat = fem.Region(mesh, order)
        self.doflocs = self.coat.basis.doflocs
        tol = 1e-8 * max(self.W, self.Ht)
        plastic_dofs = np.unique(fem.Region(mesh, order, elements=self.plastic_el).dofs)
        self.index_p, self.n_p = fem.periodic_masters(self.doflocs, plastic_dofs, self.W, None)
        self.index_e, self.n_e = fem.periodic_masters(self.doflocs, np.arange(self.doflocs.shape[1]), self.W, None)
        self.on_seam = np.abs(self.doflocs[0] - self.W) < tol  # the DOFs of x = W, which carry the hoop jump
        self.n_lam, self.n_a = self.lam_line.Y.size, self.a_line.Y.size
        self.off_e, self.off_l = 2 * self.n_p, 2 * self.n_p + 2 * self.n_e
        self.off_a = self.off_l + self.n_lam
        self.n_raw = self.off_a + self.n_a
        self.perm, self.n = self.numbering(tol)
        self.load = LoadFactor()
        self.terms = self.field_terms() + [self.interface_term(), self.volume_term()]
        self.assembler = fem.Assembler(self.terms, self.n)
        self.z0 = np.zeros(self.n)
        self.z0[self.perm[self.off_l: self.off_a]] = 1.0
        self.load.value = 1.0
        self.force_scale = float(np.linalg.norm(self.assembler.gradient(self.z0, key=1.0)[1])) or 1.0

    # -- numbering ---------------------------------------------------------------------------
    def numbering(self, tol: float):
        """``(perm, n)``: fixed the base (``u_y``, ``a_0``) and one ``u_x``; the top edge's ``w_y`` tied."""
        X, Y = self.doflocs
        bottom, top = np.abs(Y) < tol, np.abs(Y - self.Ht) < tol
        cand = np.flatnonzero((self.index_p >= 0) & bottom)
        if cand.size == 0:
            raise RuntimeError("no plastic on the bottom edge to hold the ring column")
        pin = self.index_p[cand[np.argmin(np.abs(X[cand] - self.W / 2))]]
        fixed = np.concatenate([2 * np.unique(self.index_p[bottom & (self.index_p >= 0)]) + 1,
                                self.off_e + 2 * np.unique(self.index_e[bottom]) + 1, [2 * pin, self.off_a]])
        tied = np.concatenate([2 * np.unique(self.index_p[top & (self.index_p >= 0)]) + 1,
                               self.off_e + 2 * np.unique(self.index_e[top]) + 1])
        perm, n = fem.compact_numbering(self.n_raw, np.concatenate([fixed, tied[1:]]))
        perm[tied[1:]] = perm[tied[0]]
        return perm, n

    def line_index(self, nodes: np.ndarray, offset: int) -> np.ndarray:
        """Raw unknowns of a line's ``nodes`` (``-1``: the raw zero slot)."""
        return np.where(nodes >= 0, offset + np.maximum(nodes, 0), self.n_raw)

    def cosine(self, x: np.ndarray) -> np.ndarray:
        return np.cos(self.k * (x - self.x_s))

    # -- terms -------------------------------------------------------------------------------
    def field_terms(self) -> list:
        """Plastic and elastomer, each split into the elements on the seam ``x = W`` (hoop jump) and the rest."""
        mesh, mats = self.sm.mesh, self.mats
        seam_el = np.any(self.on_seam[self.coat.basis.element_dofs], axis=0)
        terms = []
        for name, els, index, offset, material in (
                ("plastic", self.plastic_el, self.index_p, 0, mats.plastic),
                ("elastomer", np.arange(mesh.t.shape[1]), self.index_e, self.off_e, mats.elastomer)):
            for part, sel in (("seam", els[seam_el[els]]), ("inner", els[~seam_el[els]])):
                if sel.size:
                    terms.append(self.field_term(sel, index, offset, material, f"{name}_{part}", part == "seam"))
        return terms

    def field_term(self, elements, index, offset, material, name: str, seam: bool) -> fem.OffsetTerm:
        """``F = I + grad w + a'(Y) c(x) e_y (x) e_y`` (+ the hoop jump ``W (lam_phi(Y_j) - 1) e_x (x) grad N_j``
        of the seam DOFs ``j`` when ``seam``)."""
        region = fem.Region(self.sm.mesh, self.order, elements=elements)
        dofs, X = region.dofs, region.X
        nb, ne = dofs.shape
        nq = X.shape[2]
        eps0 = np.zeros((4, ne, nq))
        eps0[0] = eps0[3] = 1.0
        a_nodes, _, a_dN = line_slots(self.a_line, X[1])
        Ga = np.zeros((a_nodes.shape[0], 4, ne, nq))
        Ga[:, 3] = a_dN * self.cosine(X[0])[None]
        G = [fem.gradient_operator(region, np.zeros((0, 2, 2, ne, nq))), Ga]
        idx = [fem.vector_index(index, dofs, offset), self.line_index(a_nodes, self.off_a)]
        if seam:
            on = self.on_seam[dofs]  # (nb, ne)
            l_nodes, l_N, _ = line_slots(self.lam_line, self.doflocs[1, dofs].T)  # lam_phi at each DOF's height
            jump = self.W * region.dphi * on[:, None, :, None]  # (nb, 2, ne, nq)
            Gl = np.zeros((l_nodes.shape[0], 4, ne, nq))
            Gl[:, 0:2] = np.einsum("kej,jdeq->kdeq", l_N, jump)
            eps0[0:2] -= jump.sum(axis=0)  # at lam_phi = 1 the jump vanishes
            G.append(Gl)
            idx.append(self.line_index(l_nodes, self.off_l))
        return fem.OffsetTerm(self.perm[np.vstack(idx)], np.concatenate(G, axis=0), region.dx, eps0,
                              fem.hyperelastic_density(material), name)

    def interface_term(self) -> fem.Term:
        """The slip ``w_e - w_p`` on the plastic (both fields carry the hoop jump and the tilt)."""
        iface = fem.Region(self.sm.mesh, self.order, elements=self.plastic_el, intorder=2 * self.order)
        idx = np.vstack([fem.vector_index(self.index_p, iface.dofs, 0),
                         fem.vector_index(self.index_e, iface.dofs, self.off_e)])
        return fem.Term(self.perm[idx], fem.slip_operator(iface), iface.dx,
                        fem.interface_density(self.mats.interface), "interface")

    def volume_term(self) -> fem.OffsetTerm:
        """``-(Pbar/2) int lam^2 sqrt(F_e22^2 - R^2 lam'^2) dA``, ``eps = (lam, lam', F_e22)``,
        ``F_e22 = 1 + w_e,y' + a'(Y) c(x)``."""
        region = fem.Region(self.sm.mesh, self.order, intorder=2 * self.order)
        dofs, X = region.dofs, region.X
        nb, ne = dofs.shape
        nq = X.shape[2]
        l_nodes, l_N, l_dN = line_slots(self.lam_line, X[1])
        a_nodes, _, a_dN = line_slots(self.a_line, X[1])
        Gw, Gl, Ga = np.zeros((nb, 3, ne, nq)), np.zeros((l_nodes.shape[0], 3, ne, nq)), np.zeros((a_nodes.shape[0], 3, ne, nq))
        Gw[:, 2] = region.dphi[:, 1]
        Gl[:, 0], Gl[:, 1] = l_N, l_dN
        Ga[:, 2] = a_dN * self.cosine(X[0])[None]
        idx = np.vstack([self.off_e + 2 * self.index_e[dofs] + 1, self.line_index(l_nodes, self.off_l),
                         self.line_index(a_nodes, self.off_a)])
        eps0 = np.zeros((3, ne, nq))
        eps0[2] = 1.0
        density = volume_density(self.Pbar / 2.0, self.R, self.load)
        return fem.OffsetTerm(self.perm[idx], np.concatenate([Gw, Gl, Ga], axis=0), region.dx, eps0, density, "volume")

    # -- potential ---------------------------------------------------------------------------
    def at(self, load: float) -> fem.Assembler:
        """The assembler with the volume term's load factor set to ``load``."""
        self.load.value = load
        return self.assembler

    def energy(self, z: np.ndarray, load: float) -> float:
        return self.at(load).energy(z)

    def gradient(self, z: np.ndarray, load: float):
        return self.at(load).gradient(z, key=load)

    def tangent(self, z: np.ndarray, load: float):
        return self.at(load).tangent(z, key=load)

    # -- results -----------------------------------------------------------------------------
    def raw(self, z: np.ndarray, raw) -> np.ndarray:
        """Values of raw unknowns (fixed ones 0)."""
        return np.append(z, 0.0)[self.perm[raw]]

    def fields_1d(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """The nodal values of ``lam_phi`` and ``a`` (bottom to top)."""
        return {"lam_phi": self.raw(z, self.off_l + np.arange(self.n_lam)),
                "a_mm": self.raw(z, self.off_a + np.arange(self.n_a))}

    def rows(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """Per row: ``eps_phi`` (mean ``lam_phi`` - 1), ``eps_z`` (the width-mean meridian's stretch), the tilt
        ``a`` of its bounding lines (cosine mode of ``u_y``) and the turning ``dtheta = -(a(Y_{i+1}) - a(Y_i)) /
        (R lam_phi)`` (the ring model's sign)."""
        f = self.fields_1d(z)
        Yb = self.sheet.row_bottoms
        H = np.diff(Yb)
        lam = np.diff(self.lam_line.integral(f["lam_phi"], Yb)) / H
        u = self.raw(z, self.off_e + 2 * self.index_e + 1)  # w_e,y at every scalar DOF
        dofs = self.coat.basis.element_dofs
        s = Yb + width_mean(self.sm.mesh, dofs, u, Yb, self.Ht, self.W)
        # the tilt of the row boundary's material line: a plus the cosine mode of w_e,y along it (the latter
        # from the P2 interpolant of w_e,y c(x); zero on the caps); the split between the two is soft
        a = f["a_mm"] + 2.0 * width_mean(self.sm.mesh, dofs, u * self.cosine(self.doflocs[0]), Yb, self.Ht, self.W)
        return {"Y_bottom_mm": Yb[:-1], "H_mm": H, "eps_phi": lam - 1.0, "eps_z": np.diff(s) / H - 1.0,
                "a_bottom_mm": a[:-1], "a_top_mm": a[1:], "dtheta_rad": -np.diff(a) / (self.R * lam),
                "a_field_mm": f["a_mm"][1:]}

    def summary(self, z: np.ndarray) -> dict[str, float]:
        """The scalars logged at every load step."""
        r = self.rows(z)
        return {"eps_z_mean": float(np.mean(r["eps_z"])), "turn_rad": float(np.sum(r["dtheta_rad"]))}

    def nodal_fields(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """Displacements ``u_p`` (NaN off the plastic) and ``u_e`` at the mesh vertices, (n_nodes, 2): the
        fluctuation plus the hoop stretch and the tilt."""
        P = self.sm.mesh.p
        f = self.fields_1d(z)
        macro = np.zeros((P.shape[1], 2))
        macro[:, 0] = (self.lam_line.interpolate(f["lam_phi"], P[1]) - 1.0) * P[0]
        macro[:, 1] = self.a_line.interpolate(f["a_mm"], P[1]) * self.cosine(P[0])
        out = {}
        for key, index, offset in (("u_plastic", self.index_p, 0), ("u_elastomer", self.index_e, self.off_e)):
            s = index[: P.shape[1]]
            ok = s >= 0
            w = self.raw(z, offset + 2 * np.where(ok, s, 0)[:, None] + np.arange(2))
            out[key] = np.where(ok[:, None], w + macro, np.nan)
        return out
