r"""The column's pressure through the enclosed volume, and its hoop stretch ``lam_phi(Y)`` along the edge.

The column (:mod:`kirigami.models.column`) carries one unknown ``lam_k`` per
DOF of the edge ``x = 0`` (bottom to top); ``lam_phi(Y)`` is their 1D Lagrange
interpolation (:class:`EdgeLine`).  The balloon is the surface of revolution

.. math::

    r(Y) = R \lambda_\varphi(Y), \qquad z'(Y) = \sqrt{s'(Y)^2 - r'(Y)^2},

``R = n_phi L / 2 pi``, ``s`` the meridian's arc length: every vertical line
``x`` of the coating is one, ``s_x' = F_{e,22}``, and the volume is the mean
over ``x`` of the volumes they sweep.  The pressure ``P = Pbar / R`` acts
through the enclosed volume, per cell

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
of the edge facets its height span covers and no others (:func:`volume_terms`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kirigami.fem import assembly as fem

#: Gauss points per edge facet for the integral of ``lam_phi`` along the edge
EDGE_GAUSS = 5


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


class LoadFactor:
    """The load factor the volume term reads (set by the problem before each evaluation)."""

    value = 0.0


def volume_density(C0: float, R: float, load: LoadFactor):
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


@dataclass(frozen=True)
class EdgeLine:
    """The edge ``x = 0``: its DOF heights ``Y`` (bottom to top) and their 1D Lagrange interpolation of ``order``,
    ``lam_phi(Y) = sum_a N_a(Y) lam_{k_a}`` over the facets ``order j .. order (j+1)``."""

    Y: np.ndarray
    order: int

    def facets(self):
        """Facet ``j`` of the edge: positions ``order j .. order (j+1)`` in the edge list; its bottom and height."""
        p = self.order
        nf = (self.Y.size - 1) // p
        fac = np.arange(nf)[:, None] * p + np.arange(p + 1)[None, :]  # (nf, p+1)
        return fac, self.Y[fac[:, 0]], self.Y[fac[:, -1]] - self.Y[fac[:, 0]]

    def weights(self, Y: np.ndarray):
        """Facet ``j``, ``N`` and ``dN/dY`` (``(p+1, ...)``) of the interpolation at the heights ``Y``."""
        fac, Ya, h = self.facets()
        j = np.clip(np.searchsorted(Ya, Y, side="right") - 1, 0, fac.shape[0] - 1)
        N, dN = lagrange_1d(self.order, (Y - Ya[j]) / h[j])
        return j, N, dN / h[j]

    def interpolate(self, values: np.ndarray, Y) -> np.ndarray:
        """``lam_phi(Y)`` from its edge values."""
        fac = self.facets()[0]
        j, N, _ = self.weights(np.asarray(Y, dtype=float))
        return np.einsum("ya,ay->y", values[fac[j]], N)

    def integral(self, values: np.ndarray, Y: np.ndarray) -> np.ndarray:
        """``int_0^Y lam_phi`` exactly: whole facets, then the cut one by Gauss points on ``[Y_a, Y]``."""
        fac, Ya, h = self.facets()
        t, wq = np.polynomial.legendre.leggauss(EDGE_GAUSS)
        t, wq = 0.5 * (t + 1), 0.5 * wq
        N = lagrange_1d(self.order, t)[0]  # (p+1, nq)
        cum = np.r_[0.0, np.cumsum(np.einsum("fa,aq,q->f", values[fac], N, wq) * h)]
        j = np.clip(np.searchsorted(Ya, Y, side="right") - 1, 0, fac.shape[0] - 1)
        tau = np.clip((Y - Ya[j]) / h[j], 0.0, 1.0)
        Np = lagrange_1d(self.order, tau[:, None] * t[None, :])[0]  # (p+1, ny, nq)
        return cum[j] + np.einsum("ya,ayq,q->y", values[fac[j]], Np, wq) * tau * h[j]


def volume_terms(region: fem.Region, edge: EdgeLine, uy_index: np.ndarray, lam_offset: int, n_raw: int,
                 perm: np.ndarray, C0: float, R: float, load: LoadFactor):
    """``-(Pbar/2) int lam^2 sqrt(F_e22^2 - R^2 lam'^2) dA`` over ``region``, ``eps = (lam, lam', F_e22)``.

    ``uy_index`` (nb, ne): the raw unknown of the coating's ``u_y`` at each element DOF; ``lam_k`` is raw
    unknown ``lam_offset + k``, ``n_raw`` the raw zero slot, ``perm`` the raw-to-reduced numbering,
    ``C0 = Pbar / 2``.  Each element couples to its ``u_{e,y}`` and to the ``lam_k`` of the edge facets
    its quadrature points' heights fall in (a contiguous range); elements are grouped by the size of
    that range so few are padded.  Returns the terms and, per term, its quadrature points' heights.
    """
    p, n_lam = edge.order, edge.Y.size
    Yq = region.X[1]  # (ne, nq)
    j, N, dN = edge.weights(Yq)
    jmin = j.min(axis=1)
    K = p * (j.max(axis=1) - jmin) + p + 1
    nb = region.dofs.shape[0]
    dphi_y = region.dphi[:, 1]  # (nb, ne, nq)
    heights, terms = [], []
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
        idx_l = np.where(k < n_lam, lam_offset + np.minimum(k, n_lam - 1), n_raw)
        idx = np.vstack([uy_index[:, sel], idx_l])
        eps0 = np.zeros((3, ne, nq))
        eps0[2] = 1.0
        density = volume_density(C0, R, load)
        terms.append(fem.OffsetTerm(perm[idx], G, region.dx[sel], eps0, density, f"volume_K{Kb}"))
        heights.append(Yq[sel])
    return terms, heights


def width_mean(mesh, element_dofs: np.ndarray, u: np.ndarray, Y, height: float, width: float) -> np.ndarray:
    """Mean over ``x`` of the P2 field ``u`` (one value per scalar DOF) at the heights ``Y``: exact line
    integrals (3 Gauss points on the segment each triangle cuts from the line; ``u`` is quadratic along it)."""
    P = mesh.p[:, mesh.t]  # (2, 3, ne)
    ymin, ymax = P[1].min(axis=0), P[1].max(axis=0)
    g, wg = np.polynomial.legendre.leggauss(3)
    g, wg = 0.5 * (g + 1), 0.5 * wg
    eps = 1e-9 * height  # off any vertex or horizontal edge, so no segment is counted twice
    out = np.empty(np.size(Y))
    for n, y in enumerate(np.clip(np.atleast_1d(Y) + 0.5 * eps, eps, height - eps)):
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
        val = np.einsum("kgs,ks->gs", N, u[element_dofs[:, sel]])
        out[n] = float(np.sum(wg[:, None] * val * (xb - xa)[None, :])) / width
    return out
