r"""The column model (DESIGN.md section 8): the FE check of an axisymmetric design.

A strip one cell wide, ``[0, L] x [0, sum H^i]``, holds a design's rows in
order (row ``i`` with its own ``H^i`` and ``delta1^i``, optionally removed
rectangles), with the plastic and elastomer fields and energies of the cell
model (:mod:`kirigami.periodic`).  It is periodic around with a jump that
varies with height,

.. math::

    u_x(L, Y) - u_x(0, Y) = (\lambda_\varphi(Y) - 1) L,

for both fields, ``lam_phi(Y)`` a field along the edge: one unknown
``lam_k`` per boundary DOF pair (P2: the vertices and mid-side nodes of the
edge), and ``lam_phi(Y)`` their 1D P2 interpolation along the edge.  Axially
nothing is periodic: ``u_y`` is the field itself, held at ``Y = 0`` (the
bottom cap) and, by default, one unknown along the top edge (the top cap,
free to move: a free top edge cuts the top row through its row-boundary
hinges, and its half panels rotate held only by the coating, ``eps_z = 0.24``
against the cell's 0.057).  With strips removed from every second cell the
strip is two cells wide (``L`` below stands for its width ``W``).

**Kinematics.** ``F = I + grad u`` with ``u`` the P2 field whose DOFs are the
periodic fluctuation ``w`` (one master per DOF pair across ``x = 0, L``) plus,
at the DOFs on ``x = L``, the jump ``(lam_k - 1) L`` in ``x``.  This is the
same discrete space as ``u = (lam_phi(Y) - 1) x e_x + w`` with the kinematic
field interpolated on the mesh (the two differ by a linear change of
unknowns, to which Newton with a line search is invariant), but only the
elements touching ``x = L`` couple to ``lam_k``, and each only to the
``lam_k`` of its own nodes: the tangent stays as sparse as the cell's.
The slip ``u_e - u_p`` does not see the jump (both fields carry it).

**Pressure through the volume.**  The unrolled axial coordinate is the
meridian's arc length ``s``; the balloon is the surface of revolution

.. math::

    r(Y) = R \lambda_\varphi(Y), \qquad z'(Y) = \sqrt{s'(Y)^2 - r'(Y)^2},

``R = n_phi L / 2 pi``.  Which material line is the meridian: every vertical
line ``x`` of the coating (it covers the whole strip, slits included; the
plastic does not) is one, ``s_x(Y) = Y + u_{e,y}(x, Y)``, ``s_x' = F_{e,22}``,
and the volume is the mean over ``x`` of the volumes they sweep (``u_y`` is
periodic around, so ``x = 0`` and ``x = L`` agree).  So ``s(Y)`` is the
width-mean axial position of the coating, the pressure's axial load is spread
over the sheet, and the cap's force over the top edge, instead of landing on
one line (reading ``s`` off the edge ``x = 0`` alone put the whole cap force
on one coating node in the half-slit at the top and tore the top row open:
``eps_z = 0.77`` against the cell's 0.057 in a first try).  The pressure
``P = Pbar / R`` acts through the enclosed volume, per cell

.. math::

    \Pi_\mathrm{ext} = -\frac{P \pi}{n_\varphi L}\int_0^L\!\!\int_0^{H_t} r^2 z_x'\,dY\,dx
                     = -\frac{\bar P}{2}\int_\Omega \lambda_\varphi(Y)^2
                       \sqrt{F_{e,22}^2 - R^2 \lambda_\varphi'(Y)^2}\,dA.

With ``a = lam_phi, b = lam_phi', c = F_e22``, ``g = sqrt(c^2 - R^2 b^2)`` and
``C = load Pbar / 2`` the density ``f = -C a^2 g`` has

    f_a = -2 C a g,   f_b = C a^2 R^2 b / g,   f_c = -C a^2 c / g,
    f_aa = -2 C g,    f_ab = 2 C a R^2 b / g,  f_ac = -2 C a c / g,
    f_bb = C a^2 R^2 c^2 / g^3,  f_bc = -C a^2 R^2 b c / g^3,  f_cc = C a^2 R^2 b^2 / g^3,

(``+inf`` where ``c <= 0`` or ``g^2 <= 0``, so the line search stays out: a
meridian cannot rise in radius faster than it is long).  Each element sees
``lam_phi`` at its quadrature points' heights, so it couples to the ``lam_k``
of the edge facets its height span covers and no others.  The cap: a uniform
axial shift ``delta`` of the coating's top edge (``u_{e,y} = delta Y/H_t``)
changes ``Pi_ext`` by ``-(Pbar L/2) lam_phi^2 delta`` for a cylinder: the
axial force ``P pi r^2 / n_phi`` on the cap, the cell model's; the hoop force
per height is ``Pbar L lam_phi z'`` (the cell's ``Pbar H lam_phi lam_z`` over a
row).  A column of identical rows with ``lam_phi, F_22`` constant gives the
cell's ``-(Pbar L H_t/2) lam_phi^2 lam_z``.

**Rows from the FE.**  Row ``i`` spans ``[Y_i, Y_{i+1}]``: its radius is
``R`` times the mean of ``lam_phi`` over the span, its height
``z^i = (z(Y_i) + z(Y_{i+1}))/2`` with ``z(Y) = int_0^Y z' dY`` (the
superposition's ``z^i`` is likewise the middle of the row's extent), its axial
strain ``(s(Y_{i+1}) - s(Y_i))/H^i - 1`` (``s(Y)``: the coating's ``u_y``
integrated exactly along the line ``Y``; ``z - s`` from the volume term's
quadrature points below ``Y``).  Requires the ``two_field`` elastomer (``s`` is
read off the elastomer field).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace
from pathlib import Path

import meshio
import numpy as np

from kirigami.fem import assembly as fem
from kirigami.geometry import sheet as geometry
from kirigami.fem import linsolve
from kirigami.files import atomic_path, write_csv, write_json
from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.fem.vtu import write_sheet_vtu
from kirigami.models.sheet import Materials

log = logging.getLogger("kirigami")

#: Gauss points per edge facet for the integral of ``lam_phi`` along the edge
EDGE_GAUSS = 5


def column_sheet(cfg: dict, H_over_L, delta1_over_L, n_cols: int = 1) -> geometry.Sheet:
    """The ``n_z x n_cols`` sheet of the rows ``(H/L, delta1/L)``, bottom row first (one cell wide unless
    strips in every second cell need two)."""
    g = cfg["geometry"]
    L = g["L_mm"]
    H = np.atleast_1d(np.asarray(H_over_L, dtype=float)) * L
    d1 = np.atleast_1d(np.asarray(delta1_over_L, dtype=float)) * L
    return geometry.Sheet(L=L, b=g["slit_width_mm"], delta2=g["delta2_over_L"] * L, H=H,
                          delta1=np.repeat(d1[:, None], n_cols, axis=1))


def strip_rectangles(cfg: dict, H_over_L, delta1_over_L, strip_width_mm) -> list[tuple]:
    """The strips a design removes (``strip_width_mm = 2 w_e`` per row, 0 for none), in a two-cell column:
    one in cell 0 of each strip row, as :func:`kirigami.removal.strip_rect` places them (every second cell)."""
    from kirigami.design.removal import strip_rect

    L, b = cfg["geometry"]["L_mm"], cfg["geometry"]["slit_width_mm"]
    H = np.atleast_1d(np.asarray(H_over_L, dtype=float)) * L
    Y = np.r_[0.0, np.cumsum(H)]
    return [strip_rect(0, float(Y[i]), float(H[i]), L, float(w), float(d) * L, b)
            for i, (w, d) in enumerate(zip(np.atleast_1d(strip_width_mm), np.atleast_1d(delta1_over_L))) if w > 0]


def mesh_sizes(cfg: dict, factor: float = 1.0) -> dict:
    """The cell's mesh sizes scaled by ``factor`` (column.mesh_factor)."""
    m = cfg["mesh"]
    return {"size_slit": factor * m["size_slit_mm"], "size_panel": factor * m["size_panel_mm"],
            "size_hinge": factor * m["size_hinge_mm"]}


def build_mesh(cfg: dict, sheet: geometry.Sheet, factor: float = 1.0, removed=()):
    """The mesh of the column: periodic around only (``periodic_y = False``)."""
    from kirigami.geometry.mesh import mesh_sheet

    return mesh_sheet(sheet, periodic_y=False, removed=list(removed), **mesh_sizes(cfg, factor))


def lagrange_1d(order: int, t: np.ndarray):
    """Lagrange shape functions on ``[0, 1]`` with equispaced nodes and their ``t``-derivatives, ``(order+1, ...)``."""
    t = np.asarray(t, dtype=float)
    if order == 1:
        return np.stack([1 - t, t]), np.stack([-np.ones_like(t), np.ones_like(t)])
    if order == 2:
        N = np.stack([2 * (t - 0.5) * (t - 1), 4 * t * (1 - t), 2 * t * (t - 0.5)])
        dN = np.stack([4 * t - 3, 4 - 8 * t, 4 * t - 1])
        return N, dN
    raise ValueError(f"order {order}: the column supports Lagrange order 1 or 2")


class _Load:
    """The load factor the volume term reads (set by the problem before each evaluation)."""

    value = 0.0


def volume_density(C0: float, R: float, load: _Load):
    """``f(a, b, c) = -C a^2 sqrt(c^2 - R^2 b^2)``, ``C = load C0``, with its derivatives (module docstring)."""
    R2 = R * R

    def density(eps: np.ndarray, order: int = 2):
        a, b, c = eps
        C = load.value * C0
        q = c * c - R2 * b * b
        ok = (q > 0) & (c > 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            g = np.sqrt(np.where(ok, q, np.nan))
        f = np.where(ok, -C * a * a * g, np.inf)
        if order == 0:
            return f
        ig, ig3 = 1.0 / g, 1.0 / g**3
        a2 = a * a
        df = np.stack([-2 * C * a * g, C * a2 * R2 * b * ig, -C * a2 * c * ig])
        ddf = np.empty((3, 3, *a.shape))
        ddf[0, 0] = -2 * C * g
        ddf[0, 1] = ddf[1, 0] = 2 * C * a * R2 * b * ig
        ddf[0, 2] = ddf[2, 0] = -2 * C * a * c * ig
        ddf[1, 1] = C * a2 * R2 * c * c * ig3
        ddf[1, 2] = ddf[2, 1] = -C * a2 * R2 * b * c * ig3
        ddf[2, 2] = C * a2 * R2 * b * b * ig3
        return f, df, ddf

    return density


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
        self.sm, self.sheet, self.mats, self.order = sheet_mesh, sheet, materials, order
        self.Pbar, self.n_phi = float(Pbar), int(n_phi)
        self.W, self.Ht = sheet_mesh.width, sheet_mesh.height  # W: L times the cells around the strip holds
        self.R = self.n_phi * sheet.L / (2.0 * np.pi)
        mesh = sheet_mesh.mesh
        plastic_el = np.asarray(mesh.subdomains["plastic"])
        self.coat = fem.Region(mesh, order)
        self.plastic = fem.Region(mesh, order, elements=plastic_el)
        doflocs = self.coat.basis.doflocs
        self.doflocs = doflocs
        tol = 1e-8 * max(self.W, self.Ht)
        self.index_p, n_p = fem.periodic_masters(doflocs, np.unique(self.plastic.dofs), self.W, None)
        self.index_e, n_e = fem.periodic_masters(doflocs, np.arange(doflocs.shape[1]), self.W, None)
        self.n_p, self.n_e = n_p, n_e

        # the edge x = 0, bottom to top, and the partner of every DOF on x = L
        edge = np.flatnonzero(np.abs(doflocs[0]) < tol)
        edge = edge[np.argsort(doflocs[1, edge])]
        self.edge_dofs, self.Y_edge = edge, doflocs[1, edge]
        M = edge.size
        if (M - 1) % order:
            raise RuntimeError(f"{M} DOFs on the edge x = 0 do not make whole facets of order {order}")
        self.n_lam = M
        slave = np.flatnonzero(np.abs(doflocs[0] - self.W) < tol)
        k = np.searchsorted(self.Y_edge, doflocs[1, slave] - tol)
        if np.any(k >= M) or np.any(np.abs(self.Y_edge[np.minimum(k, M - 1)] - doflocs[1, slave]) > tol):
            raise RuntimeError("a DOF on x = L has no partner on x = 0: the mesh is not periodic around")
        self.lam_of_dof = np.full(doflocs.shape[1], -1, dtype=np.int64)
        self.lam_of_dof[slave] = k

        off_e, off_l = 2 * n_p, 2 * n_p + 2 * n_e
        n_raw = off_l + M
        self.off_e, self.off_l, self.n_raw = off_e, off_l, n_raw
        # fixed: u_y on the bottom edge (both fields), u_x of one plastic master (rotation about the axis)
        bottom = np.abs(doflocs[1]) < tol
        fix_p = np.unique(self.index_p[bottom & (self.index_p >= 0)])
        fix_e = np.unique(self.index_e[bottom])
        cand = np.flatnonzero((self.index_p >= 0) & bottom)
        if cand.size == 0:
            raise RuntimeError("no plastic on the bottom edge to hold the column")
        pin = self.index_p[cand[np.argmin(np.abs(doflocs[0, cand] - self.W / 2))]]
        fixed = np.concatenate([2 * fix_p + 1, off_e + 2 * fix_e + 1, [2 * pin]])
        if top not in ("flat", "free"):
            raise ValueError(f"top = {top!r}: allowed are 'flat' (the cap: one axial displacement for the "
                             "whole top edge) and 'free'")
        self.top = top
        tied = np.zeros(0, dtype=np.int64)
        if top == "flat":
            at_top = np.abs(doflocs[1] - self.Ht) < tol
            tied = np.concatenate([2 * np.unique(self.index_p[at_top & (self.index_p >= 0)]) + 1,
                                   off_e + 2 * np.unique(self.index_e[at_top]) + 1])
        ties = [tied] if tied.size else []
        if lam_groups is not None:  # lam_k sharing a group id are one unknown
            g = np.asarray(lam_groups)
            ties += [off_l + np.flatnonzero(g == v) for v in np.unique(g)]
        merged = np.concatenate([t[1:] for t in ties]) if ties else np.zeros(0, dtype=np.int64)
        self.perm, self.n = fem.compact_numbering(n_raw, np.concatenate([fixed, merged]))
        for t in ties:  # e.g. the top edge's u_y: one unknown, the cap's displacement
            self.perm[t[1:]] = self.perm[t[0]]

        self._load = _Load()
        terms = []
        for name, region_el, index, offset, material in (
                ("plastic", plastic_el, self.index_p, 0, materials.plastic),
                ("elastomer", np.arange(mesh.t.shape[1]), self.index_e, off_e, materials.elastomer)):
            touch = self._touches_jump(region_el)
            for part, els in (("jump", region_el[touch]), ("inner", region_el[~touch])):
                if els.size:
                    terms.append(self._field_term(els, index, offset, material, f"{name}_{part}", part == "jump"))
        iface = fem.Region(mesh, order, elements=plastic_el, intorder=2 * order)
        idx = np.vstack([fem.vector_index(self.index_p, iface.dofs, 0), fem.vector_index(self.index_e, iface.dofs, off_e)])
        terms.append(fem.Term(self.perm[idx], fem.slip_operator(iface), iface.dx,
                              fem.interface_density(materials.interface), "interface"))
        terms += self._volume_terms()
        self.terms = terms
        self.assembler = fem.Assembler(terms, self.n)
        self.z0 = np.zeros(self.n)
        self.z0[self.perm[off_l: off_l + M]] = 1.0
        self._load.value = 1.0
        g = self.assembler.gradient(self.z0, key=1.0)[1]
        self.force_scale = float(np.linalg.norm(g)) or 1.0

    # -- terms -------------------------------------------------------------------------------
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

    def _edge_facets(self):
        """Facet ``j`` of the edge: positions ``order j .. order (j+1)`` in the edge list."""
        p = self.order
        nf = (self.n_lam - 1) // p
        fac = np.arange(nf)[:, None] * p + np.arange(p + 1)[None, :]  # (nf, p+1)
        return fac, self.Y_edge[fac[:, 0]], self.Y_edge[fac[:, -1]] - self.Y_edge[fac[:, 0]]

    def lam_weights(self, Y: np.ndarray):
        """``lam_phi(Y) = sum_a N_a lam_{k_a}``, ``lam_phi'(Y) = sum_a dN_a lam_{k_a}``: facet ``j``, ``N``, ``dN``
        (``(p+1, ...)``) of the edge's 1D interpolation at the heights ``Y``."""
        fac, Ya, h = self._edge_facets()
        j = np.clip(np.searchsorted(Ya, Y, side="right") - 1, 0, fac.shape[0] - 1)
        N, dN = lagrange_1d(self.order, (Y - Ya[j]) / h[j])
        return j, N, dN / h[j]

    def _volume_terms(self) -> list[fem.OffsetTerm]:
        """``-(Pbar/2) int lam^2 sqrt(F_e22^2 - R^2 lam'^2) dA`` over the sheet, ``eps = (lam, lam', F_e22)``.

        Each element couples to its ``u_{e,y}`` and to the ``lam_k`` of the edge
        facets its quadrature points' heights fall in (a contiguous range);
        elements are grouped by the size of that range so few are padded.
        """
        p = self.order
        region = fem.Region(self.sm.mesh, p, intorder=2 * p)
        Yq = region.X[1]  # (ne, nq)
        j, N, dN = self.lam_weights(Yq)
        jmin = j.min(axis=1)
        K = p * (j.max(axis=1) - jmin) + p + 1
        dofs = region.dofs
        nb = dofs.shape[0]
        w_idx = self.off_e + 2 * self.index_e[dofs] + 1  # (nb, ne): u_{e,y}
        dphi_y = region.dphi[:, 1]  # (nb, ne, nq)
        self._vol_q = []
        terms = []
        bins = np.r_[p + 1, 2 * p + 1, 4 * p + 1, 8 * p + 1, 16 * p + 1, np.inf]
        lo = 0
        for hi in bins:
            sel = np.flatnonzero((K > lo) & (K <= hi))
            lo = hi
            if sel.size == 0:
                continue
            Kb = int(K[sel].max())
            ne, nq = sel.size, Yq.shape[1]
            G = np.zeros((nb + Kb, 3, ne, nq))
            G[:nb, 2] = dphi_y[:, sel]
            slot = p * (j[sel] - jmin[sel, None])  # (ne, nq): local slot of each point's first lam
            for a in range(p + 1):
                for kl in range(Kb):
                    hit = (slot + a) == kl
                    G[nb + kl, 0] += np.where(hit, N[a][sel], 0.0)
                    G[nb + kl, 1] += np.where(hit, dN[a][sel], 0.0)
            k = (p * jmin[sel])[None, :] + np.arange(Kb)[:, None]  # (Kb, ne)
            idx_l = np.where(k < self.n_lam, self.off_l + np.minimum(k, self.n_lam - 1), self.n_raw)
            idx = np.vstack([w_idx[:, sel], idx_l])
            eps0 = np.zeros((3, ne, nq))
            eps0[2] = 1.0
            density = volume_density(self.Pbar / 2.0, self.R, self._load)
            terms.append(fem.OffsetTerm(self.perm[idx], G, region.dx[sel], eps0, density, f"volume_K{Kb}"))
            self._vol_q.append(Yq[sel])
        self.n_volume_terms = len(terms)
        return terms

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
        z = np.zeros(self.n_raw + 1)  # the last entry: the raw zero slot
        X, Y = self.doflocs
        for index, offset in ((self.index_p, 0), (self.index_e, self.off_e)):
            ok = np.flatnonzero(index >= 0)
            ok = ok[X[ok] < self.W - 1e-8 * self.W]  # the master's own location, not its image on x = L
            s = index[ok]
            z[offset + 2 * s] = (lam_phi(Y[ok]) - 1.0) * X[ok]
            z[offset + 2 * s + 1] = (lam_z - 1.0) * Y[ok]
        z[self.off_l: self.off_l + self.n_lam] = lam_phi(self.Y_edge)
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
        fac = self._edge_facets()[0]
        j, N, _ = self.lam_weights(np.asarray(Y, dtype=float))
        return np.einsum("ya,ay->y", self.edge_state(z)["lam_phi"][fac[j]], N)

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
        s = Y + self._width_mean_uy(z, Y)
        # int_0^Y lam_phi along the edge: whole facets, then the cut one by Gauss points on [Y_a, Y]
        lam = self.edge_state(z)["lam_phi"]
        fac, Ya, h = self._edge_facets()
        t, wq = np.polynomial.legendre.leggauss(EDGE_GAUSS)
        t, wq = 0.5 * (t + 1), 0.5 * wq
        N = lagrange_1d(self.order, t)[0]  # (p+1, nq)
        cum_lam = np.r_[0.0, np.cumsum(np.einsum("fa,aq,q->f", lam[fac], N, wq) * h)]
        j = np.clip(np.searchsorted(Ya, Y, side="right") - 1, 0, fac.shape[0] - 1)
        tau = np.clip((Y - Ya[j]) / h[j], 0.0, 1.0)
        Np = lagrange_1d(self.order, tau[:, None] * t[None, :])[0]  # (p+1, ny, nq)
        part = np.einsum("ya,ayq,q->y", lam[fac[j]], Np, wq) * tau * h[j]
        return {"int_lam": cum_lam[j] + part, "s": s, "z": s + (cum_z - cum_s)[below]}

    def _width_mean_uy(self, z: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """Mean of the coating's ``u_y`` over ``x`` at the heights ``Y``: exact line integrals (3 Gauss points
        on the segment each triangle cuts from the line; ``u_y`` is quadratic along it)."""
        if self.order != 2:
            raise NotImplementedError("the width mean is written for P2")
        mesh = self.sm.mesh
        P = mesh.p[:, mesh.t]  # (2, 3, ne)
        ymin, ymax = P[1].min(axis=0), P[1].max(axis=0)
        dofs = self.coat.basis.element_dofs  # vertices 0, 1, 2, then mid-sides 01, 12, 02
        u = self._raw(z, self.off_e + 2 * self.index_e + 1)  # every scalar DOF's u_{e,y} (no jump in y)
        g, wg = np.polynomial.legendre.leggauss(3)
        g, wg = 0.5 * (g + 1), 0.5 * wg
        eps = 1e-9 * self.Ht  # off any vertex or horizontal edge, so no segment is counted twice
        out = np.empty(np.size(Y))
        for n, y in enumerate(np.clip(np.atleast_1d(Y) + 0.5 * eps, eps, self.Ht - eps)):
            sel = np.flatnonzero((ymin < y) & (ymax > y))
            Q = P[:, :, sel]
            xs = []
            for i, j in ((0, 1), (1, 2), (2, 0)):
                ya, yb = Q[1, i], Q[1, j]
                cut = (ya - y) * (yb - y) < 0
                with np.errstate(invalid="ignore", divide="ignore"):
                    x = Q[0, i] + (y - ya) / (yb - ya) * (Q[0, j] - Q[0, i])
                xs.append(np.where(cut, x, np.nan))
            xs = np.sort(np.stack(xs), axis=0)[:2]  # the two crossings (NaN sorts last)
            xa, xb = xs
            X = xa[None, :] + g[:, None] * (xb - xa)[None, :]  # (3, ns)
            # barycentric coordinates of (X, y) in each triangle
            x0, y0 = Q[0, 0], Q[1, 0]
            J = np.array([[Q[0, 1] - x0, Q[0, 2] - x0], [Q[1, 1] - y0, Q[1, 2] - y0]])
            det = J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0]
            dx, dy = X - x0, y - y0
            l1 = (J[1, 1] * dx - J[0, 1] * dy) / det
            l2 = (-J[1, 0] * dx + J[0, 0] * dy) / det
            l0 = 1 - l1 - l2
            N = np.stack([l0 * (2 * l0 - 1), l1 * (2 * l1 - 1), l2 * (2 * l2 - 1), 4 * l0 * l1, 4 * l1 * l2, 4 * l0 * l2])
            val = np.einsum("kgs,ks->gs", N, u[dofs[:, sel]])
            out[n] = float(np.sum(wg[:, None] * val * (xb - xa)[None, :])) / self.W
        return out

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

    def write_vtu(self, z: np.ndarray, path) -> None:
        """Reference mesh with both displacement fields, the plastic mask and ``lam_phi(Y)`` of each vertex's height."""
        fields = {**self.nodal_fields(z), "lam_phi_of_Y": self.lam_at(z, self.sm.mesh.p[1])}
        write_sheet_vtu(self.sm.mesh, fields, path)

    def write_profile_vtu(self, z: np.ndarray, path) -> None:
        """The FE meridian ``(r(Y), 0, z(Y))`` at the edge DOFs as a VTU polyline, with ``Y``, ``lam_phi``, ``s``."""
        e = self.edge_state(z)
        I = self.integrals(z, e["Y"])
        zz = I["z"]
        pts = np.c_[e["r"], np.zeros_like(zz), zz]
        lines = np.c_[np.arange(len(zz) - 1), np.arange(1, len(zz))]
        with atomic_path(path) as tmp:
            meshio.write(str(tmp), meshio.Mesh(pts, [("line", lines)],
                                               point_data={"Y_mm": e["Y"], "lam_phi": e["lam_phi"], "s_mm": I["s"]}),
                         file_format="vtu")


def column_problem(cfg: dict, sheet: geometry.Sheet, n_phi: int, sheet_mesh, top: str = "flat") -> ColumnProblem:
    return ColumnProblem(sheet_mesh, sheet, Materials.from_config(cfg), cfg["load"]["Pbar_N_per_mm"], n_phi,
                         order=cfg["mesh"]["order"], top=top)


@dataclass
class ColumnResult:
    """A column solve: its record (strains per row, path, cost), the problem and the final unknowns."""

    record: dict
    problem: ColumnProblem
    z: np.ndarray


def solve_column(cfg: dict, H_over_L, delta1_over_L, n_phi: int, mesh_factor: float = 1.0, removed=(),
                 sheet_mesh=None, top: str = "flat", load_steps: int | None = None) -> ColumnResult:
    """Inflate the column of rows ``(H/L, delta1/L)`` (bottom first) to ``Pbar``; rows, path and cost.

    ``removed``: rectangles cut out of the plastic (:func:`strip_rectangles`); with any, the column
    is two cells wide (a strip in every second cell).
    """
    t0 = time.perf_counter()
    sheet = column_sheet(cfg, H_over_L, delta1_over_L, n_cols=2 if len(removed) else 1)
    if sheet_mesh is None:
        sheet_mesh = build_mesh(cfg, sheet, mesh_factor, removed)
    problem = column_problem(cfg, sheet, n_phi, sheet_mesh, top)
    t1 = time.perf_counter()
    log.info("column of %d rows, n_phi = %d: %d unknowns (%d lam_phi), %d triangles", sheet.n_rows, n_phi, problem.n,
             problem.n_lam, sheet_mesh.mesh.t.shape[1])
    settings = NewtonSettings.from_config(cfg["solver"])
    if load_steps is not None:  # the column follows the load path (docs/model.md section 8)
        settings = replace(settings, load_steps=int(load_steps))
    path = solve_path(problem, problem.z0, settings, describe=problem.summary)
    record = {
        "n_rows": sheet.n_rows, "n_phi": int(n_phi), "R_mm": problem.R,
        "H_over_L": np.atleast_1d(H_over_L).astype(float).tolist(),
        "delta1_over_L": np.atleast_1d(delta1_over_L).astype(float).tolist(),
        "converged": path.converged, "reason": path.reason, "load_reached": path.load,
        "newton_iterations": path.iterations, "load_steps": len(path.steps), "cutbacks": path.cutbacks,
        "unknowns": problem.n, "lam_phi_unknowns": problem.n_lam, "cells_around": sheet.n_cols,
        "removed": [list(map(float, r)) for r in removed], "triangles": int(sheet_mesh.mesh.t.shape[1]),
        "mesh_factor": mesh_factor, "top": top, "linear_solver": linsolve.resolve(settings.linear_solver),
        "setup_s": t1 - t0, "solve_s": time.perf_counter() - t1, "timing": path.timing,
        "path": [{"Pbar_N_per_mm": s["load"] * cfg["load"]["Pbar_N_per_mm"],
                  **{k: s[k] for k in ("eps_phi_min", "eps_phi_max", "z_top_mm")}} for s in path.steps],
    }
    if path.converged:
        rows = problem.rows(path.z)
        record["rows"] = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in rows.items()}
        record["volume_mm3"] = problem.volume(path.z)
    else:
        log.info("column FAILED: %s", path.reason)
    return ColumnResult(record, problem, path.z)


# --------------------------------------------------------------------------- the check of a design


def reference_cells(cfg: dict, H_over_L, delta1_over_L, mesh_factor: float, strip_width_mm=None) -> list[dict]:
    """Each distinct row as a periodic cell on the column's mesh sizes (superposition without table
    interpolation); a strip row as a periodic pair of cells, the strip in the first."""
    from kirigami.models import cell
    from kirigami.geometry.mesh import mesh_sheet

    H_over_L, delta1_over_L = np.atleast_1d(H_over_L), np.atleast_1d(delta1_over_L)
    strips = np.zeros(H_over_L.size) if strip_width_mm is None else np.atleast_1d(strip_width_mm)
    out, seen = [], {}
    for H, d, w in zip(H_over_L, delta1_over_L, strips):
        key = (round(float(H), 9), round(float(d), 9), round(float(w), 9))
        if key not in seen:
            removed = strip_rectangles(cfg, [H], [d], [w])
            sheet = column_sheet(cfg, [H], [d], n_cols=2 if removed else 1)
            sm = mesh_sheet(sheet, periodic_y=True, removed=removed, **mesh_sizes(cfg, mesh_factor))
            rec = cell.solve_cell(cfg, float(H), float(d), sheet_mesh=sm)
            seen[key] = {"eps_z": rec["eps_z"], "eps_phi": rec["eps_phi"], "converged": rec["converged"]}
        out.append(seen[key])
    return out


def compare(sup, fe_rows: dict, R: float, ref: list[dict] | None = None):
    """Per-row table: superposition ``r, z`` (the design's rows ``sup``) against the column FE's, and their
    difference; with ``ref`` (cells solved on the column's mesh) also that superposition."""
    import pandas as pd

    from kirigami.design.inverse import axisymmetric_rows, polyline_distance

    d = sup
    frame = pd.DataFrame({
        "index": d["index"].to_numpy(), "H_over_L": d["H_over_L"].to_numpy(),
        "delta1_over_L": d["delta1_over_L"].to_numpy(),
        "eps_phi_sup": d["eps_phi"].to_numpy(), "eps_z_sup": d["eps_z"].to_numpy(),
        "eps_phi_fe": fe_rows["eps_phi"], "eps_z_fe": fe_rows["eps_z"],
        "r_sup_mm": d["r_mm"].to_numpy(), "z_sup_mm": d["z_mm"].to_numpy(),
        "r_fe_mm": fe_rows["r_mm"], "z_fe_mm": fe_rows["z_mm"],
    })
    frame["dr_mm"] = frame.r_fe_mm - frame.r_sup_mm
    frame["dz_mm"] = frame.z_fe_mm - frame.z_sup_mm
    frame["distance_mm"] = np.hypot(frame.dr_mm, frame.dz_mm)
    sup_line = np.column_stack([np.r_[frame.r_sup_mm.iloc[0], frame.r_sup_mm, frame.r_sup_mm.iloc[-1]],
                                np.r_[0.0, frame.z_sup_mm, _z_top(d)]])
    frame["distance_to_profile_mm"] = polyline_distance(frame[["r_fe_mm", "z_fe_mm"]].to_numpy(), sup_line)
    if ref is not None:
        ez = np.array([np.nan if c["eps_z"] is None else c["eps_z"] for c in ref])
        ep = np.array([np.nan if c["eps_phi"] is None else c["eps_phi"] for c in ref])
        r, z, _ = axisymmetric_rows(d["H_mm"].to_numpy(), ez, ep, R)
        frame["eps_phi_ref"], frame["eps_z_ref"] = ep, ez
        frame["r_ref_mm"], frame["z_ref_mm"] = r, z
        frame["distance_ref_mm"] = np.hypot(frame.r_fe_mm - r, frame.z_fe_mm - z)
    return frame


def _z_top(sup) -> float:
    h = sup["H_mm"].to_numpy() * (1 + sup["eps_z"].to_numpy())
    return float(h.sum())


def _rms(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x**2)))


def design_rows(design_csv, rows=None):
    """The design's rows (``design.csv``), optionally the slice ``rows = [first, stop)`` with its ``z``
    counted from the slice's base (recorded in ``attrs["rows"]``); a design with a ``part`` column
    (the squash) defaults to its ``bulb`` rows."""
    import pandas as pd

    d = pd.read_csv(design_csv).sort_values("index").reset_index(drop=True)
    for col in ("index", "H_mm", "H_over_L", "delta1_over_L", "eps_z", "eps_phi", "r_mm", "z_mm"):
        if col not in d:
            raise ValueError(f"{design_csv}: no column {col!r}; the column check needs an axisymmetric design table")
    if rows is None and "part" in d and (d["part"] == "bulb").any() and (d["part"] != "bulb").any():
        bulb = np.flatnonzero(d["part"] == "bulb")  # a squash: its axisymmetric bulb
        rows = (int(bulb[0]), int(bulb[-1]) + 1)
    if rows is not None:
        a, b = int(rows[0]), int(rows[1])
        if not 0 <= a < b <= len(d):
            raise ValueError(f"rows [{a}, {b}) are not inside the {len(d)} rows of {design_csv}")
        base = float((d["H_mm"] * (1 + d["eps_z"])).iloc[:a].sum())
        d = d.iloc[a:b].copy()
        d["z_mm"] -= base
        d.attrs["rows"] = [a, b]
    return d


def check_design(cfg: dict, name: str, design_csv, n_phi: int, out_dir, settings: dict, rows=None) -> dict:
    """The column FE of design ``name``: ``column_check.csv``, ``column_check.json``, ``column.vtu``,
    ``column_profile.vtu`` in ``out_dir``.

    ``settings`` is the config's ``column`` section (``mesh_factor``, ``mesh_factors[name]``, ``top``,
    ``reference_cells``, ``load_steps``); ``rows`` an optional slice ``[first, stop)`` of the design's rows.
    The headline numbers ``column_check_max_mm`` and ``column_check_rms_mm`` are
    the largest and the root-mean-square distance between each row's point
    ``(r^i, z^i)`` from the column FE and from superposition (the design's).
    """
    out_dir = Path(out_dir)
    d = design_rows(design_csv, rows)
    Hl, dl = d["H_over_L"].to_numpy(), d["delta1_over_L"].to_numpy()
    strips = (np.where(d["strip_removed"].astype(bool), d["strip_width_mm"], 0.0)
              if "strip_removed" in d and "strip_width_mm" in d else np.zeros(len(d)))
    removed = strip_rectangles(cfg, Hl, dl, strips)
    factor = float(settings.get("mesh_factors", {}).get(name, settings.get("mesh_factor", 1.0)))
    res = solve_column(cfg, Hl, dl, n_phi, mesh_factor=factor, removed=removed, top=settings.get("top", "flat"),
                       load_steps=settings.get("load_steps"))
    rec = res.record
    summary = {"name": name, "n_rows": int(len(d)), "n_phi": int(n_phi), "R_mm": res.problem.R,
               "converged": rec["converged"], "reason": rec["reason"], "unknowns": rec["unknowns"],
               "newton_iterations": rec["newton_iterations"], "mesh_factor": factor, "top": rec["top"],
               "rows": d.attrs.get("rows"),
               "strip_rows": int(np.count_nonzero(strips)),
               "design": str(design_csv),
               "solve_s": rec["solve_s"], "setup_s": rec["setup_s"], "path": rec["path"],
               "distance": "per row, |(r, z)_FE - (r, z)_superposition|; r = R mean(lam_phi) over the row, "
                           "z = middle of the row's extent"}
    if not rec["converged"]:
        summary.update({"column_check_max_mm": None, "column_check_rms_mm": None})
        write_json(out_dir / "column_check.json", summary)
        raise RuntimeError(f"column of design {name} did not converge: {rec['reason']}")
    ref = reference_cells(cfg, Hl, dl, factor, strips) if settings.get("reference_cells", False) else None
    fe = res.problem.rows(res.z)
    frame = compare(d, fe, res.problem.R, ref)
    write_csv(out_dir / "column_check.csv", frame)
    res.problem.write_vtu(res.z, out_dir / "column.vtu")
    res.problem.write_profile_vtu(res.z, out_dir / "column_profile.vtu")
    e = res.problem.edge_state(res.z)
    summary.update({
        "column_check_max_mm": float(frame.distance_mm.max()),
        "column_check_rms_mm": _rms(frame.distance_mm),
        "column_check_profile_max_mm": float(frame.distance_to_profile_mm.max()),
        "column_check_profile_rms_mm": _rms(frame.distance_to_profile_mm),
        "dr_max_mm": float(frame.dr_mm.abs().max()), "dz_max_mm": float(frame.dz_mm.abs().max()),
        "z_top_fe_mm": fe["z_top_mm"], "z_top_sup_mm": _z_top(d),
        "volume_fe_mm3": rec["volume_mm3"],
        "profile": {"Y_mm": e["Y"].tolist(), "r_mm": e["r"].tolist(),
                    "z_mm": res.problem.integrals(res.z, e["Y"])["z"].tolist()},
    })
    if ref is not None:
        summary["column_check_ref_max_mm"] = float(frame.distance_ref_mm.max())
        summary["column_check_ref_rms_mm"] = _rms(frame.distance_ref_mm)
    write_json(out_dir / "column_check.json", summary)
    log.info("column check %s: max %.3g mm, rms %.3g mm", name, summary["column_check_max_mm"],
             summary["column_check_rms_mm"])
    return summary


def summary_with_check(design_summary: dict, check: dict | None) -> dict:
    """A design's ``summary.json``: its own summary, plus the column check's distances when it has one.

    ``column_check_max_mm`` / ``column_check_rms_mm``: max and rms over the rows of
    ``|(r, z)_FE - (r, z)_superposition|``; ``column_check`` the rest of the
    check's scalars (``None`` for a design that is not column-checked).
    """
    out = dict(design_summary)
    if check is None:
        out["column_check"] = None
        return out
    out["column_check_max_mm"] = check["column_check_max_mm"]
    out["column_check_rms_mm"] = check["column_check_rms_mm"]
    out["column_check"] = {k: v for k, v in check.items() if not isinstance(v, (list, dict))}
    return out
