r"""Elastomer strip model (DESIGN.md section 5, the paper's Eqs. 7-8).

Eq. 7: a strip of bare elastomer as a thin incompressible Gent cylinder
=======================================================================
Initial radius ``r``, wall thickness ``t``, shear modulus ``mu``, locking
parameter ``Jm``.  The axial stretch ``lam_z = 1 + eps_z`` is set by the
kirigami around the strip (a given number, not a result of the pressure);
incompressibility gives ``lam_r = 1 / (lam_phi lam_z)``.  The Gent energy::

    I1 = lam_phi^2 + lam_z^2 + (lam_phi lam_z)^-2
    W  = -(mu Jm / 2) ln(1 - (I1 - 3)/Jm)

    dW/dlam_phi = mu (lam_phi - lam_phi^-3 lam_z^-2) / g,   g = 1 - (I1 - 3)/Jm

Derivation of the pressure.  In a membrane ``sigma_r = 0``; eliminating the
incompressibility pressure with it gives the hoop Cauchy stress
``sigma_phi = lam_phi dW/dlam_phi``.  Equilibrium of half the tube (thin wall)
in the deformed state is ``P r_cur = sigma_phi t_cur`` with
``r_cur = lam_phi r`` and ``t_cur = lam_r t = t / (lam_phi lam_z)``, so::

    P = sigma_phi t_cur / r_cur
      = lam_phi W' t / (lam_phi lam_z lam_phi r)
      = (t / r) (lam_phi lam_z)^-1 dW/dlam_phi                      (Eq. 7)
      = (mu t / (r lam_z)) (1 - lam_phi^-4 lam_z^-2) / g

which is the paper's formula.  (Neo-Hookean limit ``Jm -> inf``: ``g = 1``.)

The curve is monotone at fixed ``lam_z``.  Write ``P = C N / g`` with
``C = mu t / (r lam_z)``, ``N = 1 - lam_phi^-4 lam_z^-2``.  On the physical
range ``lam_0 < lam_phi < lam_lock`` (``lam_0 = lam_z^-1/2`` where the hoop
stress vanishes, ``lam_lock`` where ``I1 - 3 = Jm``)::

    dP/dlam_phi = C [ 4 lam_phi^-5 lam_z^-2 / g
                      + 2 N (lam_phi - lam_phi^-3 lam_z^-2) / (Jm g^2) ]  > 0

both terms positive: ``N`` grows, ``g`` falls to 0, ``P`` rises from 0 to
infinity at the lock.  So, although DESIGN.md section 5 expects a limit
point, Eq. 7 with a *prescribed* axial stretch has none, for every ``Jm``
(the classical limit point of an inflated tube needs the axial stretch driven
by the pressure on the caps, or a sphere).  :func:`limit_points` still
searches for stationary points and :func:`hoop_stretch` still brackets every
root on monotone segments between them, so the code would select the right
branch of any non-monotonic curve; here it finds one segment and one root.

Branch choice.  Under a slowly increased pressure the strip follows the
*loading* branch: the first root ``lam`` such that ``P(l) < P`` for every
``l < lam``.  On a curve with a maximum and a minimum that is the rising
branch below the maximum, and, for a pressure above the maximum, the root on
the stiffening branch beyond the minimum (the strip snaps through to it).  Only
roots with ``dP/dlam_phi > 0`` are stable.  The worked example (10 kPa,
30.56 mm, 0.5 mm, ``eps_z = 0.054``) lands on the single, ``"monotone"``
branch, deep in the Gent stiffening: ``(I1 - 3)/Jm = 0.94``.

Calibration of ``Jm``.  At a prescribed stretch ``lam_e = 1 + eps_phi_e``,
Eq. 7 solves for ``Jm`` in closed form: ``g = C N / P`` so
``Jm = (I1 - 3) / (1 - C N / P)`` (needs ``P > C N``, the neo-Hookean
pressure at ``lam_e``).  The result is checked against the selected branch.

The removed strip of Eq. 8 is :mod:`kirigami.models.strip_removal`; the calibration of ``Jm`` from the
paper's worked example, :mod:`kirigami.models.strip_calibration`.

Units: mm, N, MPa (10 kPa = 0.01 MPa).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from kirigami.units import KPA


_N_LIN = 2001  # linear grid points of the segmentation in lam_phi
_TAIL = np.logspace(-3.0, -13.0, 201)  # distances (fraction of the range) from the lock
_NH_SPAN = 1.0e4  # neo-Hookean (Jm = inf): search up to lam_0 * _NH_SPAN


class StripError(ValueError):
    """An invalid input of the strip model; the message names the argument and the allowed range."""


# --------------------------------------------------------------------------- checks


def check_positive(name: str, value, allow_inf: bool = False) -> None:
    """Refuse a ``value`` (scalar or array) that is not > 0 and finite (``inf`` allowed with ``allow_inf``)."""
    v = np.asarray(value, dtype=float)
    ok = (v > 0) & (np.isfinite(v) | (allow_inf & (v == np.inf)))
    if not np.all(ok):
        raise StripError(f"{name} = {value} must be > 0 and finite (allowed: (0, {'inf]' if allow_inf else 'inf)'})")


def _check_material(lam_z, mu, Jm, t, r) -> None:
    for name, v in (("mu", mu), ("t", t), ("r", r), ("lam_z", lam_z)):
        check_positive(name, v)
    check_positive("Jm", Jm, allow_inf=True)
    floor = lam_z**2 + 2.0 / lam_z - 3.0  # smallest I1 - 3 at this lam_z (at lam_0)
    if not Jm > floor:
        raise StripError(
            f"Jm = {Jm} must exceed {floor:.6g}: the axial stretch lam_z = {lam_z} alone "
            f"already reaches the Gent lock (allowed: Jm in ({floor:.6g}, inf])"
        )


# --------------------------------------------------------------------------- Eq. 7


def invariant_I1(lam_phi, lam_z):
    """``I1 = lam_phi^2 + lam_z^2 + (lam_phi lam_z)^-2`` (incompressible, ``lam_r = 1/(lam_phi lam_z)``)."""
    lam_phi = np.asarray(lam_phi, dtype=float)
    return lam_phi**2 + lam_z**2 + (lam_phi * lam_z) ** -2


def gent_energy(lam_phi, lam_z, mu, Jm):
    """``W = -(mu Jm / 2) ln(1 - (I1 - 3)/Jm)``; ``mu (I1 - 3)/2`` for ``Jm = inf``; nan past the lock."""
    I1m3 = invariant_I1(lam_phi, lam_z) - 3.0
    if np.isinf(Jm):
        return 0.5 * mu * I1m3
    with np.errstate(invalid="ignore", divide="ignore"):
        W = -0.5 * mu * Jm * np.log1p(-I1m3 / Jm)
    return np.where(I1m3 < Jm, W, np.nan)


def _g(lam_phi, lam_z, Jm):
    """``g = 1 - (I1 - 3)/Jm`` (nan at and past the lock)."""
    g = 1.0 - (invariant_I1(lam_phi, lam_z) - 3.0) / Jm
    return np.where(g > 0, g, np.nan)


def pressure(lam_phi, lam_z, mu, Jm, t, r):
    """Eq. 7: ``P = (t/r)(lam_phi lam_z)^-1 dW/dlam_phi = (mu t/(r lam_z))(1 - lam_phi^-4 lam_z^-2)/g``.

    Vectorised in ``lam_phi``; nan where ``I1 - 3 >= Jm`` (past the lock).
    ``Jm = inf`` gives the neo-Hookean tube.  Units follow the inputs (MPa with mm, MPa).
    """
    _check_material(lam_z, mu, Jm, t, r)
    lam_phi = np.asarray(lam_phi, dtype=float)
    N = 1.0 - lam_phi**-4 * lam_z**-2
    return mu * t / (r * lam_z) * N / _g(lam_phi, lam_z, Jm)


def dpressure(lam_phi, lam_z, mu, Jm, t, r):
    """``dP/dlam_phi = C [4 lam_phi^-5 lam_z^-2 / g + 2 N (lam_phi - lam_phi^-3 lam_z^-2)/(Jm g^2)]``.

    ``C = mu t/(r lam_z)``, ``N = 1 - lam_phi^-4 lam_z^-2``, ``g = 1 - (I1 - 3)/Jm``.
    """
    _check_material(lam_z, mu, Jm, t, r)
    lam_phi = np.asarray(lam_phi, dtype=float)
    g = _g(lam_phi, lam_z, Jm)
    N = 1.0 - lam_phi**-4 * lam_z**-2
    dI1_half = lam_phi - lam_phi**-3 * lam_z**-2
    return mu * t / (r * lam_z) * (4.0 * lam_phi**-5 * lam_z**-2 / g + 2.0 * N * dI1_half / (Jm * g**2))


def lam_zero(lam_z) -> float:
    """``lam_0 = lam_z^-1/2``: the hoop stretch at which the hoop stress (and ``P``) vanishes."""
    return float(lam_z) ** -0.5


def lam_lock(lam_z, Jm) -> float:
    """Hoop stretch at the Gent lock, ``I1 - 3 = Jm``: the larger root ``x = lam_phi^2`` of
    ``x^2 - c x + lam_z^-2 = 0``, ``c = Jm + 3 - lam_z^2``.  ``inf`` for ``Jm = inf``."""
    if np.isinf(Jm):
        return np.inf
    c = Jm + 3.0 - lam_z**2
    return float(np.sqrt(0.5 * (c + np.sqrt(c * c - 4.0 / lam_z**2))))


def lam_grid(lam_z, Jm) -> np.ndarray:
    """Fine grid on ``(lam_0, lam_lock)``: linear, refined geometrically towards the lock."""
    lo = lam_zero(lam_z)
    if np.isinf(Jm):
        return lo * np.geomspace(1.0, _NH_SPAN, 4 * _N_LIN)
    hi = lam_lock(lam_z, Jm)
    u = np.unique(np.concatenate([np.linspace(0.0, 1.0, _N_LIN)[:-1], 1.0 - _TAIL]))
    return lo + (hi - lo) * u


# --------------------------------------------------------------------------- limit points and branches


@dataclass(frozen=True)
class LimitPoints:
    """Stationary points of ``P(lam_phi)`` (``dP/dlam_phi = 0``) on ``(lam_0, lam_lock)``.

    ``kind[i]`` is ``"max"`` or ``"min"``.  Empty for the Gent tube at fixed
    ``lam_z`` (see the module docstring).
    """

    lam: np.ndarray
    P: np.ndarray
    kind: tuple[str, ...]

    def first(self, kind: str) -> tuple[float, float] | None:
        """``(lam, P)`` of the first stationary point of ``kind``, or None."""
        hits = [i for i, k in enumerate(self.kind) if k == kind]
        return (float(self.lam[hits[0]]), float(self.P[hits[0]])) if hits else None


def stationary_points(f, df, grid: np.ndarray) -> LimitPoints:
    """Zeros of ``df`` between sign changes on ``grid`` (brentq), classified max/min."""
    d = np.asarray(df(grid), dtype=float)
    s = np.sign(np.where(np.isfinite(d), d, 0.0))
    nz = np.flatnonzero(s)  # carry the last nonzero sign over exact zeros (a grid point on the extremum)
    s = s[nz[np.maximum(np.searchsorted(nz, np.arange(s.size), side="right") - 1, 0)]] if nz.size else s
    k = np.flatnonzero((s[:-1] * s[1:] < 0) & np.isfinite(d[:-1]) & np.isfinite(d[1:]))
    lam = np.array([brentq(df, grid[i], grid[i + 1], xtol=1e-14) for i in k])
    kind = tuple("max" if s[i] > 0 else "min" for i in k)
    return LimitPoints(lam=lam, P=np.asarray(f(lam)) if lam.size else np.empty(0), kind=kind)


def limit_points(lam_z, mu, Jm, t, r) -> LimitPoints:
    """Pressure maxima and minima of ``P(lam_phi)`` (Eq. 7) below the lock: ``dP/dlam_phi = 0``.

    Found as sign changes of :func:`dpressure` on a fine grid, refined by brentq.
    """
    _check_material(lam_z, mu, Jm, t, r)
    args = (lam_z, mu, Jm, t, r)
    return stationary_points(lambda x: pressure(x, *args), lambda x: dpressure(x, *args), lam_grid(lam_z, Jm))


def _segment_names(kinds: tuple[str, ...]) -> list[str]:
    """Names of the monotone segments between stationary points: rising / unstable / stiffening."""
    if not kinds:
        return ["monotone"]
    first = "rising" if kinds[0] == "max" else "unstable"
    names = [first]
    for i, k in enumerate(kinds):
        names.append("unstable" if k == "max" else ("stiffening" if i == len(kinds) - 1 else f"stable-{i + 1}"))
    return names


@dataclass(frozen=True)
class HoopSolution:
    """Every root of ``P(lam_phi) = P`` and the selected one.

    ``roots`` ascending, ``stable[i]`` is ``dP/dlam_phi > 0`` there, ``branches[i]``
    the name of the monotone segment holding it; ``lam_phi`` / ``branch`` the selection.
    """

    P: float
    lam_phi: float
    branch: str
    roots: np.ndarray
    stable: np.ndarray
    branches: tuple[str, ...]
    limits: LimitPoints = field(repr=False)

    @property
    def eps_phi(self) -> float:
        return self.lam_phi - 1.0


def _roots_on_segments(f, edges: np.ndarray, target: float) -> tuple[np.ndarray, np.ndarray]:
    """Roots of ``f = target`` on each monotone segment ``[edges[i], edges[i+1]]`` that brackets one."""
    fe = f(edges) - target
    seg = np.flatnonzero(fe[:-1] * fe[1:] <= 0)
    roots = np.array([brentq(lambda x: f(x) - target, edges[i], edges[i + 1], xtol=1e-14) for i in seg])
    keep = np.concatenate([[True], np.diff(roots) > 1e-12 * np.abs(roots[1:])])  # a root on a shared edge once
    return roots[keep], seg[keep]


def _select(roots, stable, segs, limits: LimitPoints, branch: str, target: float) -> int:
    """Index of the selected root.  loading: the first root with every earlier maximum below ``P``
    (snap-through past a maximum); unloading: the largest stable root; lowest/highest: by value."""
    if branch == "lowest":
        return 0
    if branch == "highest":
        return len(roots) - 1
    if branch == "unloading":
        return int(np.flatnonzero(stable)[-1])
    # loading: root i lies on segment segs[i], after the stationary points 0 .. segs[i]-1; it is
    # reached if no maximum before it exceeds P (a maximum above P would have stopped the strip)
    P_max = np.where(np.array(limits.kind) == "max", limits.P, -np.inf) if limits.kind else np.empty(0)
    peak_before = np.maximum.accumulate(np.concatenate([[-np.inf], P_max]))[segs]
    return int(np.flatnonzero(stable & (peak_before <= target))[0])


BRANCHES = ("loading", "unloading", "lowest", "highest")


def hoop_stretch(P, lam_z, mu, Jm, t, r, branch: str = "loading") -> HoopSolution:
    """Solve Eq. 7 for ``lam_phi`` at pressure ``P``: every root on ``(lam_0, lam_lock)`` and the selected one.

    The interval is ``(1, lam_lock)`` of the brief extended down to ``lam_0 =
    lam_z^-1/2`` (zero hoop stress), so every ``P > 0`` has a root when
    ``lam_z > 1``.  Roots are bracketed on the monotone segments between the
    :func:`limit_points` and found by brentq.  ``branch``:

    - ``"loading"`` (default, physical): the state reached by slowly raising the
      pressure from 0: the first root below which the curve never reaches ``P``;
      past a maximum the strip snaps through to the stiffening branch beyond the minimum.
    - ``"unloading"``: the largest stable root (coming down from a high pressure).
    - ``"lowest"`` / ``"highest"``: the smallest / largest root, stable or not.

    Raises :class:`StripError` for ``P <= 0`` or a pressure the curve never reaches below the lock.
    """
    if branch not in BRANCHES:
        raise StripError(f"branch = {branch!r} is not one of {BRANCHES}")
    _check_material(lam_z, mu, Jm, t, r)
    if not (np.isfinite(P) and P > 0):
        raise StripError(f"P = {P} MPa must be > 0 (allowed: (0, inf) MPa)")
    args = (lam_z, mu, Jm, t, r)
    where = "below the lock" if np.isfinite(Jm) else f"(neo-Hookean, sup mu t/(r lam_z) = {mu * t / (r * lam_z):.6g} MPa)"
    return solve_curve(lambda x: pressure(x, *args), lambda x: dpressure(x, *args), lam_grid(lam_z, Jm), P, branch, where)


def solve_curve(f, df, grid, P, branch: str = "loading", where: str = "on the grid") -> HoopSolution:
    """Every root of ``f(lam) = P`` on ``grid``'s range and the one ``branch`` selects (any curve).

    Stationary points of ``f`` split the range into monotone segments; each
    segment whose end values bracket ``P`` holds exactly one root (brentq).
    """
    limits = stationary_points(f, df, grid)
    edges = np.concatenate([grid[:1], limits.lam, grid[-1:]])
    P_sup = float(np.nanmax(f(grid)))
    if P > P_sup:
        raise StripError(
            f"P = {P:.6g} MPa ({P / KPA:.6g} kPa) is above every point of the pressure curve {where}: "
            f"its maximum there is {P_sup:.6g} MPa ({P_sup / KPA:.6g} kPa) (allowed: P in (0, {P_sup:.6g}] MPa)"
        )
    P_inf = float(np.nanmin(f(grid)))
    if P < P_inf:
        raise StripError(f"P = {P:.6g} MPa is below every point of the pressure curve (its minimum is {P_inf:.6g} MPa)")
    roots, segs = _roots_on_segments(f, edges, P)
    stable = np.asarray(df(roots)) > 0
    names = _segment_names(limits.kind)
    i = _select(roots, stable, segs, limits, branch, P)
    return HoopSolution(
        P=float(P), lam_phi=float(roots[i]), branch=names[segs[i]], roots=roots, stable=stable,
        branches=tuple(names[s] for s in segs), limits=limits,
    )


def calibrate_Jm(P, r, t, eps_z, eps_phi_e, mu) -> float:
    """``Jm`` such that the loading branch of Eq. 7 at pressure ``P`` has hoop strain ``eps_phi_e``.

    Closed form at ``lam_e = 1 + eps_phi_e``: ``Jm = (I1(lam_e) - 3) / (1 - C N(lam_e) / P)``,
    ``C = mu t/(r lam_z)``, ``N = 1 - lam_e^-4 lam_z^-2``; then checked by
    :func:`hoop_stretch` (on a non-monotonic curve the loading branch may skip ``lam_e``).
    """
    for name, v in (("P", P), ("r", r), ("t", t), ("mu", mu), ("eps_phi_e", eps_phi_e)):
        check_positive(name, v)
    if not eps_z > -1:
        raise StripError(f"eps_z = {eps_z} must be > -1 (allowed: (-1, inf))")
    lam_z, lam_e = 1.0 + eps_z, 1.0 + eps_phi_e
    P_nh = mu * t / (r * lam_z) * (1.0 - lam_e**-4 * lam_z**-2)
    if not P > P_nh:
        raise StripError(
            f"P = {P:.6g} MPa must exceed the neo-Hookean pressure {P_nh:.6g} MPa at eps_phi_e = {eps_phi_e}: "
            f"a Gent lock cannot soften the tube (allowed: P in ({P_nh:.6g}, inf) MPa)"
        )
    Jm = float((invariant_I1(lam_e, lam_z) - 3.0) / (1.0 - P_nh / P))
    sol = hoop_stretch(P, lam_z, mu, Jm, t, r)
    if not np.isclose(sol.lam_phi, lam_e, rtol=1e-8):
        raise StripError(
            f"eps_phi_e = {eps_phi_e} is not on the loading branch at Jm = {Jm:.6g} "
            f"(that branch gives {sol.eps_phi:.6g}); no Jm reproduces it"
        )
    return Jm
