"""Hyperelastic materials of the cell model, behind one small interface.

Every material maps a batch of 2x2 deformation gradients ``F`` (shape
``(2, 2, ...)``) to the strain-energy density per reference area and its first
two derivatives, ``function``/``gradient``/``hessian`` in FElupe's sense::

    W(F),   P = dW/dF (2, 2, ...),   A = d^2W/dF dF (2, 2, 2, 2, ...)

with ``A[a, d, b, f] = d P[a, d] / d F[b, f]``.  Outside the admissible set
(``det F <= 0``, or the Gent lock ``I1 - 3 >= Jm``) the energy is ``+inf`` so
the line search never steps there.  Thicknesses are folded in: ``W`` is the
energy per unit *area* of the sheet.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kirigami.fem.tensors import cross, identity4, outer


def det2(F: np.ndarray) -> np.ndarray:
    """``J = F11 F22 - F12 F21``."""
    return F[0, 0] * F[1, 1] - F[0, 1] * F[1, 0]


def inv_transpose2(F: np.ndarray, J: np.ndarray) -> np.ndarray:
    """``F^-T`` of a batch of 2x2 tensors with determinant ``J``."""
    return np.array([[F[1, 1], -F[1, 0]], [-F[0, 1], F[0, 0]]]) / J


@dataclass(frozen=True)
class NeoHookePlaneStress:
    """Compressible neo-Hookean sheet with plane-stress Lame constants, thickness ``t``.

    ``W = t [mu/2 (tr C - 2) - mu ln J + lam*/2 (ln J)^2]``, ``lam* = 2 mu lam/(lam + 2 mu)``,
    ``P = t [mu (F - F^-T) + lam* ln J F^-T]``,
    ``A = t [mu I + (mu - lam* ln J) F^-T_af F^-T_bd + lam* F^-T_ad F^-T_bf]``.
    """

    E: float
    nu: float
    t: float

    @property
    def mu(self) -> float:
        return self.E / (2.0 * (1.0 + self.nu))

    @property
    def lam_star(self) -> float:
        """Plane-stress Lame constant ``2 mu lam/(lam + 2 mu) = E nu / (1 - nu^2)``."""
        lam = self.E * self.nu / ((1.0 + self.nu) * (1.0 - 2.0 * self.nu))
        return 2.0 * self.mu * lam / (lam + 2.0 * self.mu)

    def admissible(self, F: np.ndarray) -> np.ndarray:
        return det2(F) > 0.0

    def function(self, F: np.ndarray) -> np.ndarray:
        J = det2(F)
        with np.errstate(invalid="ignore", divide="ignore"):
            lnJ = np.log(np.where(J > 0, J, np.nan))
        trC = np.einsum("ad...,ad...->...", F, F)
        W = self.t * (0.5 * self.mu * (trC - 2.0) - self.mu * lnJ + 0.5 * self.lam_star * lnJ**2)
        return np.where(J > 0, W, np.inf)

    def gradient(self, F: np.ndarray) -> np.ndarray:
        J = det2(F)
        iFT = inv_transpose2(F, J)
        return self.t * (self.mu * (F - iFT) + self.lam_star * np.log(J) * iFT)

    def hessian(self, F: np.ndarray) -> np.ndarray:
        J = det2(F)
        iFT = inv_transpose2(F, J)
        lnJ = np.log(J)
        A = self.mu * identity4(F.shape[2:], 2) + (self.mu - self.lam_star * lnJ) * cross(iFT, iFT) + self.lam_star * outer(iFT, iFT)
        return self.t * A


@dataclass(frozen=True)
class GentMembrane:
    """Incompressible plane-stress Gent membrane of thickness ``t``.

    ``I1 = tr C + 1/det C`` (``C = F^T F`` 2x2, the thickness stretch ``1/J``),
    ``W = -t (mu Jm / 2) ln(1 - (I1 - 3)/Jm)``,
    ``P = t G (F - J^-2 F^-T)`` with ``G = mu / (1 - (I1 - 3)/Jm)``,
    ``A = t [G (I + J^-2 (2 F^-T_ad F^-T_bf + F^-T_af F^-T_bd)) + (2 G^2/(mu Jm)) S_ad S_bf]``,
    ``S = F - J^-2 F^-T``.
    """

    mu: float
    Jm: float
    t: float

    def _invariants(self, F: np.ndarray):
        J = det2(F)
        trC = np.einsum("ad...,ad...->...", F, F)
        with np.errstate(divide="ignore"):
            I1 = trC + 1.0 / np.where(J != 0, J, np.nan) ** 2
        return J, I1

    def admissible(self, F: np.ndarray) -> np.ndarray:
        J, I1 = self._invariants(F)
        return (J > 0.0) & (I1 - 3.0 < self.Jm)

    def function(self, F: np.ndarray) -> np.ndarray:
        J, I1 = self._invariants(F)
        ok = (J > 0.0) & (I1 - 3.0 < self.Jm)
        with np.errstate(invalid="ignore", divide="ignore"):
            W = -0.5 * self.t * self.mu * self.Jm * np.log(np.where(ok, 1.0 - (I1 - 3.0) / self.Jm, np.nan))
        return np.where(ok, W, np.inf)

    def _G_S(self, F: np.ndarray):
        J, I1 = self._invariants(F)
        G = self.mu / (1.0 - (I1 - 3.0) / self.Jm)
        iFT = inv_transpose2(F, J)
        return J, G, iFT, F - iFT / J**2

    def gradient(self, F: np.ndarray) -> np.ndarray:
        _, G, _, S = self._G_S(F)
        return self.t * G * S

    def hessian(self, F: np.ndarray) -> np.ndarray:
        J, G, iFT, S = self._G_S(F)
        A = G * (identity4(F.shape[2:], 2) + (2.0 * outer(iFT, iFT) + cross(iFT, iFT)) / J**2)
        A = A + (2.0 * G**2 / (self.mu * self.Jm)) * outer(S, S)
        return self.t * A


@dataclass(frozen=True)
class InterfaceLaw:
    """Energy per area of the slip ``d = u_e - u_p`` between coating and sheet, as ``psi(s)``, ``s = |d|^2``.

    ``linear``: ``psi = k s / 2``;  ``gent``: ``psi = -(k s_lim^2 / 2) ln(1 - s / s_lim^2)``
    (the same small-slip stiffness ``k``, locking at ``|d| = s_lim``).
    Returns ``psi, dpsi/ds, d^2psi/ds^2``; ``psi = +inf`` past the lock.
    """

    k: float
    law: str = "linear"
    slip_limit: float = np.inf

    def __post_init__(self) -> None:
        if self.law not in ("linear", "gent"):
            raise ValueError(f"interface law {self.law!r}: allowed are 'linear' and 'gent'")

    def psi(self, s: np.ndarray):
        if self.law == "linear":
            return 0.5 * self.k * s, np.full_like(s, 0.5 * self.k), np.zeros_like(s)
        s2 = self.slip_limit**2
        ok = s < s2
        x = np.where(ok, 1.0 - s / s2, np.nan)
        with np.errstate(invalid="ignore", divide="ignore"):
            psi = np.where(ok, -0.5 * self.k * s2 * np.log(x), np.inf)
        return psi, 0.5 * self.k / x, 0.5 * self.k / (s2 * x**2)
