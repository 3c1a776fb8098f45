"""Hyperelastic solids in 3D: compressible neo-Hooke and the isochoric Gent energy.

Each maps a batch of 3x3 deformation gradients ``F`` (3, 3, ...) to the energy per unit
reference *volume* and its derivatives, as :mod:`kirigami.fem.materials` does for the
sheet, ``A[a, d, b, f] = d P[a, d] / d F[b, f]``; ``+inf`` outside the admissible set.
The Gent solid carries no volumetric energy of its own: the bulk term ``U(theta)`` is
added per element by :class:`kirigami.fem.solid.MeanDilatationTerm`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kirigami.fem.tensors import cross, identity4, outer


def det3(F: np.ndarray) -> np.ndarray:
    """``J = det F`` of a batch (3, 3, ...)."""
    return (F[0, 0] * (F[1, 1] * F[2, 2] - F[1, 2] * F[2, 1]) - F[0, 1] * (F[1, 0] * F[2, 2] - F[1, 2] * F[2, 0])
            + F[0, 2] * (F[1, 0] * F[2, 1] - F[1, 1] * F[2, 0]))


def cofactor3(F: np.ndarray) -> np.ndarray:
    """``cof F = J F^-T`` (3, 3, ...): ``cof_ad = dJ / dF_ad``."""
    C = np.empty_like(F)
    for a in range(3):
        for d in range(3):
            a1, a2 = (a + 1) % 3, (a + 2) % 3
            d1, d2 = (d + 1) % 3, (d + 2) % 3
            C[a, d] = F[a1, d1] * F[a2, d2] - F[a1, d2] * F[a2, d1]
    return C


def jacobian_hessian(F: np.ndarray):
    """``J``, ``dJ/dF = J F^-T`` and ``d^2 J / dF dF = J (F^-T_ad F^-T_bf - F^-T_af F^-T_bd)``."""
    J = det3(F)
    cof = cofactor3(F)
    with np.errstate(invalid="ignore", divide="ignore"):
        iFT = cof / J
    return J, cof, J * (outer(iFT, iFT) - cross(iFT, iFT))


@dataclass(frozen=True)
class NeoHooke3D:
    """Compressible neo-Hookean solid: ``W = mu/2 (I1 - 3) - mu ln J + lam/2 (ln J)^2``.

    ``P = mu F + (lam ln J - mu) F^-T``,
    ``A = mu I + lam F^-T_ad F^-T_bf + (mu - lam ln J) F^-T_af F^-T_bd``.
    """

    E: float
    nu: float

    @property
    def mu(self) -> float:
        return self.E / (2.0 * (1.0 + self.nu))

    @property
    def lam(self) -> float:
        return self.E * self.nu / ((1.0 + self.nu) * (1.0 - 2.0 * self.nu))

    def function(self, F: np.ndarray) -> np.ndarray:
        J = det3(F)
        with np.errstate(invalid="ignore", divide="ignore"):
            lnJ = np.log(np.where(J > 0, J, np.nan))
        I1 = np.einsum("ad...,ad...->...", F, F)
        W = 0.5 * self.mu * (I1 - 3.0) - self.mu * lnJ + 0.5 * self.lam * lnJ**2
        return np.where(J > 0, W, np.inf)

    def gradient(self, F: np.ndarray) -> np.ndarray:
        J = det3(F)
        iFT = cofactor3(F) / J
        return self.mu * F + (self.lam * np.log(J) - self.mu) * iFT

    def hessian(self, F: np.ndarray) -> np.ndarray:
        J = det3(F)
        iFT = cofactor3(F) / J
        lnJ = np.log(J)
        return (self.mu * identity4(F.shape[2:], 3) + self.lam * outer(iFT, iFT)
                + (self.mu - self.lam * lnJ) * cross(iFT, iFT))


@dataclass(frozen=True)
class GentIsochoric:
    """Isochoric Gent energy ``W = -(mu Jm / 2) ln(1 - (I1b - 3)/Jm)``, ``I1b = J^-2/3 tr C``.

    With ``G = mu / (1 - (I1b - 3)/Jm)`` and ``S = dI1b/dF = J^-2/3 (2 F - (2/3) I1 F^-T)``:
    ``P = (G/2) S``,  ``A = (G^2 / (2 mu Jm)) S (x) S + (G/2) d^2 I1b / dF^2``,
    ``d^2 I1b/dF^2 = J^-2/3 [2 I - 4/3 (F^-T (x) F + F (x) F^-T) + 4/9 I1 F^-T (x) F^-T + 2/3 I1 F^-T_af F^-T_bd]``.
    """

    mu: float
    Jm: float

    def _parts(self, F: np.ndarray):
        J = det3(F)
        I1 = np.einsum("ad...,ad...->...", F, F)
        with np.errstate(invalid="ignore", divide="ignore"):
            c = np.where(J > 0, J, np.nan) ** (-2.0 / 3.0)
        return J, I1, c, c * I1

    def function(self, F: np.ndarray) -> np.ndarray:
        J, _, _, I1b = self._parts(F)
        x = 1.0 - (I1b - 3.0) / self.Jm
        ok = (J > 0) & (x > 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            W = -0.5 * self.mu * self.Jm * np.log(np.where(ok, x, np.nan))
        return np.where(ok, W, np.inf)

    def _G_S(self, F: np.ndarray):
        J, I1, c, I1b = self._parts(F)
        iFT = cofactor3(F) / J
        G = self.mu / (1.0 - (I1b - 3.0) / self.Jm)
        return I1, c, iFT, G, c * (2.0 * F - (2.0 / 3.0) * I1 * iFT)

    def gradient(self, F: np.ndarray) -> np.ndarray:
        _, _, _, G, S = self._G_S(F)
        return 0.5 * G * S

    def hessian(self, F: np.ndarray) -> np.ndarray:
        I1, c, iFT, G, S = self._G_S(F)
        d2 = c * (2.0 * identity4(F.shape[2:], 3) - (4.0 / 3.0) * (outer(iFT, F) + outer(F, iFT))
                  + (4.0 / 9.0) * I1 * outer(iFT, iFT) + (2.0 / 3.0) * I1 * cross(iFT, iFT))
        return (G**2 / (2.0 * self.mu * self.Jm)) * outer(S, S) + 0.5 * G * d2


@dataclass(frozen=True)
class BulkEnergy:
    """Volumetric energy ``U(theta) = (K/2)(theta - 1)^2`` of a dilatation ``theta``; ``U'``, ``U''``."""

    K: float

    def __call__(self, theta: np.ndarray):
        return 0.5 * self.K * (theta - 1.0) ** 2, self.K * (theta - 1.0), np.full_like(theta, self.K)
