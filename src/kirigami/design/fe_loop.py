r"""The FE-true loop of an axisymmetric design: design from the tables, solve its column FE, correct, redesign.

Superposition (Eqs. 2-3) puts row ``i`` where an isolated periodic cell of its ``(H^i, delta1^i)`` would
inflate; the column FE of the whole design (:mod:`kirigami.models.column`) says where it lands when its
neighbours pull on it.  The loop is a fixed point on what the tables are asked for: after the FE of
iterate ``k``, each row's coupling is the difference between its FE strains and the table's at that
row's own parameters,

.. math::

    c^i_{k+1} = \varepsilon^i_\mathrm{FE}(u_k) - \varepsilon^i_\mathrm{table}(u_k),
    \qquad
    \varepsilon_\varphi^{i,\mathrm{FE}} = r^i_\mathrm{FE}/R - 1, \quad
    \varepsilon_z^{i,\mathrm{FE}} = (z^{i+1}_b - z^i_b)/H^i - 1,

(``z_b`` the FE heights of the row boundaries, so that the corrected superposition puts every row
exactly where the FE did), and the next design minimises Eq. 1 on the corrected rows
``eps_table(u) + c_{k+1}`` (:meth:`AxisymmetricProblem.with_correction`), refined by L-BFGS-B from
``u_k`` and smoothed as the table design is (:mod:`kirigami.design.smoothness`): Eq. 1 has a valley of
equal fits, and a point of it that jumps with the correction would change the coupling it corrects.  At a fixed point the FE rows are
the corrected superposition's, which lies on the target.  The loop stops when the FE rows meet the
goal, when its distance to the goal stops falling (by less than ``min_improvement``), or after
``max_iterations``; the iterate kept is the one closest to the goal, ``max(max / goal_max, rms / goal_rms)``
(:meth:`LoopSettings.score`: an iterate that gains in rms but misses the top by more is not closer).

The FE distance to the target (:func:`fe_target_distances`): each FE row's ``(r^i, z^i)`` to the target
polyline, and the height error ``|z_top_FE - H_A|`` of the top, their max and rms.
Nothing here writes a file; the FE solve is a callable the pipeline passes in.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from kirigami.design.forward import polyline_distance
from kirigami.design.optimisers import OptimiserSettings, refine
from kirigami.design.problems import AxisymmetricProblem, RowCorrection
from kirigami.design.smoothness import regularise
from kirigami.inputs.targets import Target

log = logging.getLogger("kirigami")


@dataclass(frozen=True)
class LoopSettings:
    """The config's ``fe_loop`` section: the goals, when to stop, and how much of each correction to take."""

    max_iterations: int = 3
    goal_max_mm: float = 1.0
    goal_rms_mm: float = 0.5
    min_improvement: float = 0.05
    relaxation: float = 1.0
    trial_max_cutbacks: int = 0  # cut-backs a redesign's column may take before it is given up

    @classmethod
    def from_config(cls, section: dict, name: str = "") -> "LoopSettings":
        """The section's settings; ``goals[name] = [max, rms]`` (mm) replaces the goals for design ``name``."""
        goal_max, goal_rms = section.get("goals", {}).get(name, (section["goal_max_mm"], section["goal_rms_mm"]))
        return cls(int(section["max_iterations"]), float(goal_max), float(goal_rms), float(section["min_improvement"]),
                   float(section["relaxation"]), int(section.get("trial_max_cutbacks", cls.trial_max_cutbacks)))

    def score(self, rec: dict) -> float:
        """How far an iterate is from the goals: ``max(max / goal_max, rms / goal_rms)`` (at most 1: met)."""
        return max(rec["fe_target_max_mm"] / self.goal_max_mm, rec["fe_target_rms_mm"] / self.goal_rms_mm)


@dataclass
class FeRows:
    """What the loop reads of one column FE: per row ``r``, ``z`` (middle), the boundaries' ``z_b`` (n + 1),
    and the solve's record (converged, Newton iterations, times)."""

    r_mm: np.ndarray
    z_mm: np.ndarray
    z_bounds_mm: np.ndarray
    record: dict

    @property
    def converged(self) -> bool:
        return bool(self.record.get("converged"))


#: the column FE of a design's rows: ``solve(prediction) -> FeRows``
ColumnSolve = Callable[[dict], FeRows]


@dataclass
class LoopResult:
    """The kept iterate (``u``, its corrected problem, its FE), and the history of every iteration."""

    u: np.ndarray
    problem: AxisymmetricProblem
    fe: FeRows
    history: list[dict]
    kept_iteration: int
    wall_s: float


def fe_target_distances(fe: FeRows, target: Target) -> dict[str, float]:
    """FE rows to the target: ``d^i = d[(r^i, z^i)_FE, A]`` and ``e = |z_top_FE - H_A|``; max and rms over
    ``{d^i} + {e}``, and each part's own."""
    d = polyline_distance(np.column_stack([fe.r_mm, fe.z_mm]), target.points)
    e = abs(float(fe.z_bounds_mm[-1]) - target.height)
    allx = np.r_[d, e]
    return {"fe_target_max_mm": float(allx.max()), "fe_target_rms_mm": float(np.sqrt(np.mean(allx**2))),
            "fe_row_distance_max_mm": float(d.max()), "fe_height_error_mm": e}


def fe_correction(problem: AxisymmetricProblem, u: np.ndarray, fe: FeRows, previous: RowCorrection | None,
                  relaxation: float = 1.0) -> RowCorrection:
    """``c = (1 - a) c_prev + a (eps_FE - eps_table(u))`` per row (module docstring), ``a = relaxation``."""
    p = problem.table_rows(u)
    eps_phi_fe = fe.r_mm / problem.R - 1.0
    eps_z_fe = np.diff(fe.z_bounds_mm) / p["H_mm"] - 1.0
    new = RowCorrection(eps_z=eps_z_fe - p["eps_z"], eps_phi=eps_phi_fe - p["eps_phi"])
    if previous is None or relaxation == 1.0:
        return new
    a = float(relaxation)
    return RowCorrection((1 - a) * previous.eps_z + a * new.eps_z, (1 - a) * previous.eps_phi + a * new.eps_phi)


def _iteration_record(k: int, problem: AxisymmetricProblem, u: np.ndarray, u_prev: np.ndarray | None, fe: FeRows,
                      target: Target, t0: float) -> dict:
    """One line of the loop's history: the FE distances, the design change, the solve's cost."""
    Hl, dl = problem.decode(u)
    rec = {"iteration": k, "superposition_objective_mm": float(problem.objective(u)),
           "H_over_L": Hl.tolist(), "delta1_over_L": dl.tolist(),
           "converged": fe.converged, "newton_iterations": fe.record.get("newton_iterations"),
           "column_solve_s": fe.record.get("solve_s"), "iteration_s": time.perf_counter() - t0}
    if u_prev is not None:
        Hp, dp = problem.decode(u_prev)
        rec["design_change"] = {"H_over_L_max": float(np.abs(Hl - Hp).max()),
                                "delta1_over_L_max": float(np.abs(dl - dp).max())}
    if problem.correction is not None:
        rec["correction_max"] = {"eps_z": float(np.abs(problem.correction.eps_z).max()),
                                 "eps_phi": float(np.abs(problem.correction.eps_phi).max())}
    if fe.converged:
        rec.update(fe_target_distances(fe, target))
    return rec


def redesign(problem: AxisymmetricProblem, u: np.ndarray, optimiser: OptimiserSettings, k: int) -> np.ndarray:
    """The corrected design: Eq. 1 refined from the last iterate, then its smoothest point within the
    tolerance (:func:`kirigami.design.smoothness.regularise`), so that of a valley of equal fits the loop
    takes one that moves continuously with the correction."""
    plain = refine(problem, u, optimiser, name=f"fe-loop-{k}")
    return regularise(problem, plain.u, optimiser, plain.objective)[0]


def _met(rec: dict, s: LoopSettings) -> bool:
    return rec["converged"] and s.score(rec) <= 1.0


def fe_true_loop(problem: AxisymmetricProblem, u0: np.ndarray, fe0: FeRows, solve: ColumnSolve, target: Target,
                 settings: LoopSettings, optimiser: OptimiserSettings, name: str = "") -> LoopResult:
    """Close design ``u0`` (its column FE ``fe0``, from the check) against its column FE (module docstring).

    ``solve(prediction)`` is the column FE of a design's rows; ``target`` the profile the FE rows are
    measured against.  Each iteration's distances go to the log.  A column that fails to converge ends
    the loop (the last converged iterate is kept).
    """
    t_start = time.perf_counter()
    rec = _iteration_record(0, problem, u0, None, fe0, target, t_start)
    log.info("FE loop %s, iteration 0 (the table design): FE to target max %.3f mm, rms %.3f mm", name,
             rec.get("fe_target_max_mm", np.nan), rec.get("fe_target_rms_mm", np.nan))
    best = LoopResult(u0, problem, fe0, [rec], 0, 0.0)
    u, fe, prob = u0, fe0, problem
    best_score = settings.score(rec) if fe0.converged else np.inf
    rec["goal_score"] = best_score
    for k in range(1, settings.max_iterations + 1):
        if _met(rec, settings) or not fe.converged:
            break
        t0 = time.perf_counter()
        prob = problem.with_correction(fe_correction(problem, u, fe, prob.correction, settings.relaxation))
        u_new = redesign(prob, u, optimiser, k)
        fe = solve(prob.predict(u_new))
        rec = _iteration_record(k, prob, u_new, u, fe, target, t0)
        best.history.append(rec)
        if not fe.converged:
            log.warning("FE loop %s, iteration %d: the column did not converge (%s); keeping iteration %d", name, k,
                        fe.record.get("reason"), best.kept_iteration)
            break
        log.info("FE loop %s, iteration %d: FE to target max %.3f mm, rms %.3f mm (height error %.3f mm); "
                 "superposition %.3g mm; design moved by %.3f in H/L, %.3f in delta1/L; %s Newton iterations, %.0f s",
                 name, k, rec["fe_target_max_mm"], rec["fe_target_rms_mm"], rec["fe_height_error_mm"],
                 rec["superposition_objective_mm"], rec["design_change"]["H_over_L_max"],
                 rec["design_change"]["delta1_over_L_max"], rec["newton_iterations"], rec["iteration_s"])
        score = settings.score(rec)
        rec["goal_score"] = score
        improved = score < best_score * (1.0 - settings.min_improvement)
        if score < best_score:
            best_score = score
            best.u, best.problem, best.fe, best.kept_iteration = u_new, prob, fe, k
        u = u_new
        if not improved:
            log.info("FE loop %s: the distance stopped falling at iteration %d; keeping iteration %d", name, k,
                     best.kept_iteration)
            break
    best.wall_s = time.perf_counter() - t_start
    return best
