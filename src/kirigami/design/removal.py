r"""Removal strategies: strips cut out of bulb rows, whole cells cut out near a neck's tip (squash, calabash).

Where the plastic is cut away the bare elastomer inflates like the Gent
cylinder of the strip model (:mod:`kirigami.strip`, Eq. 7) with the axial
stretch the kirigami around it sets.

**Strips (Eq. 8).**  A row with strips has one vertical strip of width
``2 w_e`` (full row height) cut out of every second cell, centred at
``x = L/4`` of the cell, midway between the cell's two columns of ``delta1``
hinges; per cell on average ``w_e`` is removed, so the row's hoop strain is

.. math::

    \varepsilon_\mathrm{tot} = \frac{(L - w_e)\,\varepsilon_\varphi + w_e\,\varepsilon_\varphi^e(\varepsilon_z)}{L},
    \qquad 2 w_e = \tfrac L2 - 2\delta_1 \;(\text{rule } \texttt{paper})
    \quad\text{or}\quad \tfrac L2 - 2\delta_1 - b \;(\texttt{tip\_to\_tip}),

``eps_phi``, ``eps_z`` the cell table's for the row's ``(H/L, delta1/L)``,
``eps_phi_e`` Eq. 7 at ``P = Pbar/R``, ``r = R``, ``lam_z = 1 + eps_z``
(tabulated in ``eps_z``, :func:`strip_hoop`).  ``paper`` is the paper's rule:
the strip reaches from one hinge column to the next as if the slits had no
width, so with slits of width ``b`` its edges trim ``b/2`` off the four
``delta1`` ligaments beside it; ``tip_to_tip`` stops at the slit tips.  A strip
wider than ``L/2 - 2 delta1`` would cut through those hinges, one as wide as the
cell would cut the row apart: both are refused (:func:`check_strip`).

**Removed cells (the neck's bulge).**  A ring row of ``n_phi`` cells with ``2m``
whole cells removed, ``m`` on each side at ``+-90 deg`` from its stiff cell
(symmetric about the bending plane, so the row's turning is unchanged to first
order: the ring bends by the difference between its stiff side and the opposite
side, to which cells at ``+-90 deg`` do not contribute), has the hoop strain of
Eq. 8 applied to the ring, ``eps = ((n_phi - 2m) eps_phi + 2m eps_phi_e)/n_phi``:
its circumference is the kirigami's plus the bare patches', and the row is taken
as a circle of that circumference.  Approximations, stated: the bare patch is
one row (``H``) tall and ``m L`` wide, not the long strip of Eq. 7, so the
elastomer bridging the rows above and below restrains it and the estimate is an
upper bound of the bulge; the patch bulges on two sides, the row is not circular;
the row's ``eps_z`` and turning are the ring table's.  ``m`` per row is the one
whose radius is nearest the target's there (``m <= removal.max_removed_per_side``).

Also here: the squash target (bulb + neck in one file), its designs (first,
improved, joint), the silhouette mismatch, and the calabash.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
import shapely

from kirigami.design import inverse as kd
from kirigami.design.inverse import AxisymmetricProblem, Design, DesignError, PathProblem, _Problem, optimise, polyline_distance
from kirigami.geometry.sheet import Sheet
from kirigami.geometry.strips import TOL, RemovalError, check_strip, strip_cells, strip_rect, strip_width
from kirigami.files import write_csv, write_json
from kirigami.models.strip import KPA, hoop_stretch
from kirigami.inputs.tables import CellTable, file_digest, load_cell_table, load_ring_table
from kirigami.inputs.targets import SquashTarget, Target, TargetError, load_squash_target, load_target

log = logging.getLogger("kirigami")

@dataclass(frozen=True)
class StripHoop:
    """``eps_phi_e(eps_z)``: Eq. 7 (loading branch) on a grid of ``eps_z``, linear between; NaN outside."""

    eps_z: np.ndarray
    eps_phi_e: np.ndarray
    P_MPa: float
    r_mm: float

    def __call__(self, eps_z):
        e = np.asarray(eps_z, dtype=float)
        out = np.interp(e, self.eps_z, self.eps_phi_e)
        return np.where((e >= self.eps_z[0]) & (e <= self.eps_z[-1]), out, np.nan)


def strip_hoop(cfg: dict, R: float, eps_z_range=(-0.1, 1.0), n: int = 111) -> StripHoop:
    """Tabulate Eq. 7 at ``P = Pbar / R``, ``r = R``, the config's Gent elastomer (interpolation error < 1e-4)."""
    el = cfg["elastomer"]
    P = cfg["load"]["Pbar_N_per_mm"] / R  # N/mm^2 = MPa
    ez = np.linspace(*eps_z_range, n)
    e = np.array([hoop_stretch(P, 1 + x, el["mu_MPa"], el["Jm"], el["thickness_mm"], R).eps_phi for x in ez])
    return StripHoop(ez, e, P, R)


# --------------------------------------------------------------------------- Eq. 1 with strips


class StripAxisymmetricProblem(AxisymmetricProblem):
    """Eq. 1 where the rows flagged ``strips`` have strips removed: ``r^i = R (1 + eps_tot^i)`` (Eq. 8).

    ``w_e`` is the per-row rule (:func:`strip_width`) or, with ``w_e_const``, one width for every strip row
    (the paper's Fig. S16); a row whose ``delta1`` leaves no room for that strip is invalid (penalised).
    """

    def __init__(self, target: Target, cells: CellTable, n_rows: int, n_phi: int, L: float, strips, hoop: StripHoop,
                 b: float, rule: str = "paper", w_e_const: float | None = None):
        super().__init__(target, cells, n_rows, n_phi, L)
        self.strips = np.asarray(strips, dtype=bool)
        if self.strips.shape != (self.n_rows,):
            raise DesignError(f"strips must flag each of the {n_rows} rows, got shape {self.strips.shape}")
        if self.strips.any():
            strip_cells(n_phi)
        self.hoop, self.b, self.rule, self.w_e_const = hoop, float(b), rule, w_e_const
        strip_width(np.array(cells.bounds[1]) * L, L, b, rule)  # the rule is feasible over the table's delta1
        if w_e_const is not None and self.strips.any():
            # a strip of 2 w_e fits between the hinge columns only if delta1 <= (L/2 - 2 w_e)/2: bound those rows
            d_max = (L / 2 - 2 * float(w_e_const)) / 2 / L
            if d_max < cells.bounds[1][0]:
                raise RemovalError(f"constant w_e = {w_e_const:g} mm: a strip of 2 w_e fits no cell of the table "
                                   f"(needs delta1/L <= {d_max:.4f} < {cells.bounds[1][0]:g})")
            k = self.n_rows + np.flatnonzero(self.strips)
            self.hi = self.hi.copy()
            self.hi[k] = np.minimum(self.hi[k], d_max)

    def predict(self, u) -> dict[str, np.ndarray]:
        p = super().predict(u)
        L = self.L
        d1 = p["delta1_over_L"] * L
        if self.w_e_const is None:
            w_e = (L / 2 - 2 * d1 - (self.b if self.rule == "tip_to_tip" else 0.0)) / 2
            fits = np.ones_like(w_e, dtype=bool)
        else:
            w_e = np.full_like(d1, float(self.w_e_const))
            fits = 2 * w_e <= L / 2 - 2 * d1 + TOL
        w_e = np.where(self.strips, w_e, 0.0)
        eps_e = self.hoop(p["eps_z"])
        eps_k = p["eps_phi"]
        eps_tot = np.where(self.strips, ((L - w_e) * eps_k + w_e * eps_e) / L, eps_k)
        eps_tot = np.where(self.strips & ~fits, np.nan, eps_tot)
        p.update({"eps_phi_kirigami": eps_k, "eps_phi": eps_tot, "w_e_mm": w_e,
                  "strip": np.broadcast_to(self.strips, eps_k.shape), "eps_phi_e": np.where(self.strips, eps_e, np.nan),
                  "r_mm": self.R * (1 + eps_tot)})
        return p


def reach_eps(cells: CellTable, fraction: float) -> float:
    """The hoop strain the kirigami alone is trusted to reach: ``fraction`` x the table's largest ``eps_phi``."""
    return float(fraction * np.nanmax(np.where(cells.converged, cells.eps_phi, np.nan)))


def rows_needing_strips(target: Target, z_rows, R: float, eps_reach: float) -> np.ndarray:
    """Rows whose target radius at their height exceeds ``R (1 + eps_reach)``: those get strips."""
    r_t = np.interp(np.asarray(z_rows, float), target.points[:, 1], target.points[:, 0])
    return r_t > R * (1 + eps_reach)


def _design(name, problem, settings) -> Design:
    d = Design(name, problem, optimise(problem, settings))
    bad = problem.terms(d.u)["invalid_rows"]
    if bad:
        raise DesignError(f"design {name}: even the best optimiser ({d.best}) leaves {bad} invalid row(s)")
    return d


def strip_design(name: str, target: Target, cells: CellTable, n_rows: int, n_phi: int, cfg: dict, hoop: StripHoop,
                 settings: dict, first: Design | None = None, w_e_const=None, max_rounds: int = 4):
    """Eq. 1 without removal (``first``), then with strips where the radius requires it.

    The strip rows are those whose target radius at their height exceeds the kirigami's reach
    (:func:`rows_needing_strips`); heights move with the design, so flag, design, re-flag until the flags
    repeat (at most ``max_rounds``).  Returns ``(first, improved, flag history)``.
    """
    L, b = cfg["geometry"]["L_mm"], cfg["geometry"]["slit_width_mm"]
    rule = cfg["removal"]["strip_rule"]
    if first is None:
        first = _design(name + "-first", AxisymmetricProblem(target, cells, n_rows, n_phi, L), settings)
    eps_r = reach_eps(cells, cfg["removal"]["reach_fraction"])
    R = first.problem.R
    flags = rows_needing_strips(target, first.prediction["z_mm"], R, eps_r)
    history = [flags.tolist()]
    improved = None
    for k in range(max_rounds):
        prob = StripAxisymmetricProblem(target, cells, n_rows, n_phi, L, flags, hoop, b, rule, w_e_const)
        improved = _design(name, prob, settings)
        new = rows_needing_strips(target, improved.prediction["z_mm"], R, eps_r)
        log.info("design %s, round %d: strips in rows %s -> re-flagged %s", name, k + 1,
                 np.flatnonzero(flags).tolist(), np.flatnonzero(new).tolist())
        if np.array_equal(new, flags):
            break
        flags = new
        history.append(flags.tolist())
    return first, improved, history


# --------------------------------------------------------------------------- the neck: removed cells


def removed_columns(stiff_column: int, n_phi: int, m: int) -> list[int]:
    """The ``2m`` cells removed from a ring row: ``m`` centred at each of ``+-n_phi/4`` from the stiff cell."""
    if m == 0:
        return []
    q = n_phi // 4
    if n_phi % 4 or m > q - 1:
        raise RemovalError(f"{m} removed cells per side: needs n_phi divisible by 4 and m <= n_phi/4 - 1 = {q - 1} "
                           "(the stiff cell and its neighbours stay)")
    off = [q + j - (m - 1) // 2 for j in range(m)]
    return sorted({(stiff_column + s * o) % n_phi for o in off for s in (1, -1)})


def ring_hoop(eps_phi, eps_phi_e, n_phi: int, m):
    """Eq. 8 for a ring row with ``2m`` of its ``n_phi`` cells removed: ``((n - 2m) eps_phi + 2m eps_phi_e)/n``."""
    m = np.asarray(m)
    return ((n_phi - 2 * m) * np.asarray(eps_phi) + 2 * m * np.asarray(eps_phi_e)) / n_phi


def target_radius_at(points_xz: np.ndarray, centre_line: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Target tube radius at the centre-line vertex nearest each point (the target is sampled finely)."""
    d = np.hypot(points_xz[:, None, 0] - centre_line[None, :, 0], points_xz[:, None, 1] - centre_line[None, :, 1])
    return radius[np.argmin(d, axis=1)]


def neck_bulge(pred: dict, R: float, n_phi: int, hoop: StripHoop, target_r: np.ndarray, max_per_side: int):
    """Cells removed per side ``m^i`` and the rows' radii: the ``m`` whose radius is nearest the target's."""
    eps_e = hoop(pred["eps_z"])
    ms = np.arange(max_per_side + 1)
    radii = R * (1 + ring_hoop(pred["eps_phi"][:, None], eps_e[:, None], n_phi, ms[None, :]))
    m = np.argmin(np.abs(radii - target_r[:, None]), axis=1)
    return m, radii[np.arange(len(m)), m], eps_e


# --------------------------------------------------------------------------- joint squash objective


class JointSquashProblem(_Problem):
    """Bulb (Eq. 1) and neck (Eq. 4) in one objective, ``u = (u_bulb, u_neck)``.

    Coupled: the neck starts at the bulb's *predicted* top ``z_top`` and one size term ties the total,

    .. math::

        f = \\Big|z_\\mathrm{top} + \\sum_i h^i - (H_A + L_P)\\Big| + \\sum_{i \\in A} d[(r^i, z^i), A]
            + \\sum_{i \\in P} d[(x^i, z_\\mathrm{top} + z^i), P],

    ``P`` in the balloon's frame (from ``(0, H_A)``).  Decoupled (``coupled=False``): ``f_A + f_P`` of the
    two separate problems, the neck in its own frame (the paper's two steps).
    """

    kind = "squash"

    def __init__(self, bulb: AxisymmetricProblem, neck: PathProblem, coupled: bool = True):
        self.bulb, self.neck, self.coupled = bulb, neck, bool(coupled)
        self.n_var = bulb.n_var + neck.n_var
        self.n_rows = bulb.n_rows + neck.n_rows
        self.polyline = neck.polyline + [0.0, bulb.target_size]
        self.target_size = bulb.target_size + neck.target_size

    def split(self, u):
        u = np.asarray(u, dtype=float)
        return u[..., : self.bulb.n_var], u[..., self.bulb.n_var:]

    def objective(self, u, smoothing: float = 0.0):
        ua, up = self.split(np.clip(np.asarray(u, dtype=float), 0.0, 1.0))
        if not self.coupled:
            return self.bulb.objective(ua, smoothing) + self.neck.objective(up, smoothing)
        pa, za, bad_a = self.bulb._rows(ua)
        pp, lp, bad_p = self.neck._rows(up)
        pp = pp + np.stack([np.zeros_like(za), za], axis=-1)[..., None, :]
        with np.errstate(invalid="ignore"):
            d2 = np.concatenate([polyline_distance(np.nan_to_num(pa), self.bulb.polyline, squared=True),
                                 polyline_distance(np.nan_to_num(pp), self.polyline, squared=True)], axis=-1)
            size = za + lp - self.target_size
            if smoothing > 0:
                s2 = smoothing**2
                f = np.sqrt(size**2 + s2) + np.sqrt(d2 + s2).sum(axis=-1) - smoothing * (1 + d2.shape[-1])
            else:
                f = np.abs(size) + np.sqrt(d2).sum(axis=-1)
        n_bad = bad_a + bad_p
        f = np.where(n_bad > 0, kd.PENALTY * (1.0 + n_bad), f)
        return float(f) if np.ndim(f) == 0 else f

    def terms(self, u) -> dict:
        ua, up = self.split(u)
        ta, tp = self.bulb.terms(ua), self.neck.terms(up)
        return {"objective_mm": float(self.objective(u)), "bulb": ta, "neck": tp,
                "invalid_rows": ta["invalid_rows"] + tp["invalid_rows"]}

    def initial_guess(self) -> np.ndarray:
        return np.concatenate([self.bulb.initial_guess(), self.neck.initial_guess()])


# --------------------------------------------------------------------------- the squash's predicted shape


@dataclass
class SquashShape:
    """A predicted squash: bulb rows, neck rows attached at the bulb's predicted top, neck radii."""

    bulb: dict
    neck: dict
    neck_radius: np.ndarray
    removed_per_side: np.ndarray = field(default_factory=lambda: np.zeros(0, int))

    @property
    def z_top(self) -> float:
        return float(self.bulb["z_top_mm"])

    def neck_centre_line(self) -> np.ndarray:
        """``(0, z_top)`` then the rows' top centres in the balloon's frame."""
        return np.column_stack([np.r_[0.0, self.neck["x_mm"]], self.z_top + np.r_[0.0, self.neck["z_mm"]]])

    def bulb_profile(self) -> np.ndarray:
        b = self.bulb
        return np.column_stack([np.r_[b["r_mm"][0], b["r_mm"], b["r_mm"][-1]], np.r_[0.0, b["z_mm"], b["z_top_mm"]]])


def _tube_polygon(line: np.ndarray, radius: np.ndarray):
    """Planar silhouette of a tube: discs at the vertices and the trapezoids between them."""
    parts = [shapely.Point(p).buffer(r, quad_segs=16) for p, r in zip(line, radius)]
    for (a, b), (ra, rb) in zip(zip(line[:-1], line[1:]), zip(radius[:-1], radius[1:])):
        t = (b - a) / max(np.linalg.norm(b - a), 1e-12)
        n = np.array([-t[1], t[0]])
        parts.append(shapely.Polygon([a + ra * n, b + rb * n, b - rb * n, a - ra * n]))
    return shapely.union_all(parts)


def _profile_polygon(profile: np.ndarray):
    r, z = profile.T
    return shapely.Polygon(np.vstack([np.column_stack([r, z]), np.column_stack([-r, z])[::-1]]))


def silhouette(profile: np.ndarray, neck_line: np.ndarray, neck_radius: np.ndarray):
    """The squash's outline in the bending plane: the bulb's profile mirrored, union the neck's tube."""
    return shapely.union_all([_profile_polygon(profile), _tube_polygon(neck_line, neck_radius)])


def target_silhouette(t: SquashTarget):
    return silhouette(t.bulb.points, t.neck_in_frame, t.neck_radius)


def predicted_silhouette(s: SquashShape):
    line = s.neck_centre_line()
    return silhouette(s.bulb_profile(), line, np.r_[s.neck_radius[0], s.neck_radius])


def _outline(poly):
    g = poly if isinstance(poly, shapely.Polygon) else max(poly.geoms, key=lambda p: p.area)
    return shapely.LineString(g.exterior.coords)


def silhouette_mismatch(a, b, step: float = 0.5) -> float:
    """Mean of the mean distances, each outline sampled every ``step`` mm, to the other outline (mm)."""
    la, lb = _outline(a), _outline(b)

    def mean_dist(src, dst):
        s = np.arange(0.0, src.length, step)
        return float(shapely.distance(shapely.line_interpolate_point(src, s), dst).mean())

    return 0.5 * (mean_dist(la, lb) + mean_dist(lb, la))


def squash_shape(bulb_pred: dict, neck_pred: dict, R: float, n_phi: int, hoop: StripHoop, target: SquashTarget,
                 max_per_side: int = 0) -> SquashShape:
    """Assemble bulb and neck (at the bulb's predicted top); with ``max_per_side > 0`` remove cells at the tip."""
    s = SquashShape(bulb_pred, neck_pred, np.asarray(neck_pred.get("radius_mm", np.full(len(neck_pred["x_mm"]), R))),
                    np.zeros(len(neck_pred["x_mm"]), dtype=int))
    if max_per_side > 0:
        pts = s.neck_centre_line()[1:]
        # the target's radius where the row is, in the target's own frame at the same arc position
        r_t = target_radius_at(pts - [0.0, s.z_top - target.joint_z], target.neck_in_frame, target.neck_radius)
        m, radii, _ = neck_bulge(neck_pred, R, n_phi, hoop, r_t, max_per_side)
        s.removed_per_side, s.neck_radius = m, radii
    return s


def mismatch_record(s: SquashShape, target: SquashTarget, bulb_problem: AxisymmetricProblem) -> dict:
    """The mismatch measures of a squash: silhouette (the one compared), bulb profile, neck radius."""
    tgt = target_silhouette(target)
    pred = predicted_silhouette(s)
    pts = s.neck_centre_line()[1:]
    r_t = target_radius_at(pts - [0.0, s.z_top - target.joint_z], target.neck_in_frame, target.neck_radius)
    prof = s.bulb_profile()
    bulb_mm = 0.5 * float(polyline_distance(target.bulb.points, prof).mean() + polyline_distance(prof, target.bulb.points).mean())
    line = s.neck_centre_line()
    neck_line_mm = 0.5 * float(polyline_distance(target.neck_in_frame, line).mean()
                               + polyline_distance(line, target.neck_in_frame).mean())
    return {"silhouette_mm": silhouette_mismatch(pred, tgt), "bulb_profile_mm": bulb_mm,
            "neck_centre_line_mm": neck_line_mm, "neck_radius_mean_abs_mm": float(np.abs(s.neck_radius - r_t).mean()),
            "neck_radius_tip_error_mm": float(s.neck_radius[-1] - r_t[-1]),
            "height_error_mm": float(s.z_top - target.joint_z), "iou": float(pred.intersection(tgt).area / pred.union(tgt).area)}


# --------------------------------------------------------------------------- sheets, tables, files


def _strip_rects(H_mm, delta1_mm, w_e, strips, n_phi, L, b, y0=0.0):
    rects = []
    Y = y0 + np.r_[0.0, np.cumsum(H_mm)]
    for i in np.flatnonzero(strips):
        for c in strip_cells(n_phi):
            rects.append(strip_rect(c, float(Y[i]), float(H_mm[i]), L, 2 * float(w_e[i]), float(delta1_mm[i]), b))
    return rects


def bulb_frame(pred: dict, name: str = "bulb") -> pd.DataFrame:
    n = len(pred["H_mm"])
    strip = np.asarray(pred.get("strip", np.zeros(n, bool)), bool)
    w_e = np.asarray(pred.get("w_e_mm", np.zeros(n)))
    return pd.DataFrame({
        "index": np.arange(n), "part": name, "H_mm": pred["H_mm"], "H_over_L": pred["H_over_L"],
        "delta1_over_L": pred["delta1_over_L"], "eps_z": pred["eps_z"],
        "eps_phi_kirigami": pred.get("eps_phi_kirigami", pred["eps_phi"]), "strip_removed": strip,
        "w_e_mm": w_e, "strip_width_mm": 2 * w_e, "eps_phi_e": pred.get("eps_phi_e", np.full(n, np.nan)),
        "eps_phi": pred["eps_phi"], "h_mm": pred["h_mm"], "r_mm": pred["r_mm"], "z_mm": pred["z_mm"]})


def calabash_outputs(first: Design, improved: Design, cfg: dict, design_dir, n_phi: int):
    """design.csv (strips marked), cut_pattern.svg (strips cut out), shape.vtp; returns the summary parts."""
    from kirigami.geometry import cut_file as pattern
    from kirigami.design import shapes as shape

    L, b = cfg["geometry"]["L_mm"], cfg["geometry"]["slit_width_mm"]
    design_dir = Path(design_dir)
    p = improved.prediction
    frame = bulb_frame(p, "body")
    frame["strip_cells"] = [" ".join(map(str, strip_cells(n_phi))) if s else "" for s in frame["strip_removed"]]
    write_csv(design_dir / "design.csv", frame)
    write_csv(design_dir / "design_first.csv", bulb_frame(first.prediction, "body"))
    sheet = Sheet(L=L, b=b, delta2=cfg["geometry"]["delta2_over_L"] * L, H=p["H_mm"],
                  delta1=np.repeat(p["delta1_over_L"][:, None] * L, n_phi, axis=1))
    rects = _strip_rects(p["H_mm"], p["delta1_over_L"] * L, p["w_e_mm"], p["strip"], n_phi, L, b)
    n_slits = pattern.write_svg(sheet, design_dir / "cut_pattern.svg", removed=rects,
                                title=f"kirigami sheet of design {improved.name} (strips cut out)")
    shape.save(shape.axisymmetric_shape(p["r_mm"], p["z_mm"], float(p["z_top_mm"])), design_dir / "shape.vtp")
    return {"slits": n_slits, "removed_regions": len(rects), "removed_area_mm2": float(sum((x1 - x0) * (y1 - y0)
            for x0, y0, x1, y1 in rects)), "width_mm": sheet.width, "height_mm": sheet.height}


def _runs_record(d: Design) -> dict:
    return {"best": d.best, "objective_mm": d.runs[d.best].objective,
            "objectives": {k: r.objective for k, r in d.runs.items()},
            "evaluations": {k: r.evaluations for k, r in d.runs.items()},
            "wall_time_s": {k: r.wall_time_s for k, r in d.runs.items()}}


def _tables(cell_table, ring_table=None):
    out = {"cell": {"path": str(cell_table), "sha256": file_digest(cell_table)}}
    if ring_table is not None:
        out["ring"] = {"path": str(ring_table), "sha256": file_digest(ring_table)}
    return out


def _settings(cfg: dict) -> dict:
    return {**kd.DEFAULT_OPTIMISERS, **cfg.get("designs", {}).get("optimisers", {}),
            **cfg["removal"].get("optimisers", {})}


def run_calabash(cfg: dict, target_path, cell_table, design_dir, figure_stem, summary_name: str = "summary.json") -> dict:
    """The calabash: Eq. 1 (``removal.calabash.rows`` x ``n_phi``), then strips where the radius requires it."""
    from kirigami.plots import removal as fig

    spec = cfg["removal"]["calabash"]
    n_rows, n_phi = spec["rows"], spec["n_phi"]
    L = cfg["geometry"]["L_mm"]
    target = load_target(target_path, "axisymmetric")
    cells = load_cell_table(cell_table)
    R = n_phi * L / (2 * np.pi)
    hoop = strip_hoop(cfg, R)
    first, improved, history = strip_design("calabash", target, cells, n_rows, n_phi, cfg, hoop, _settings(cfg))
    cut = calabash_outputs(first, improved, cfg, design_dir, n_phi)
    p = improved.prediction
    summ = {"name": "calabash", "kind": "axisymmetric + strips", "n_rows": n_rows, "n_phi": n_phi, "R_mm": R,
            "P_kPa": cfg["load"]["Pbar_N_per_mm"] / R / KPA, "target": {"path": str(target_path),
            "sha256": file_digest(target_path), "height_mm": target.height, "r_max_over_R": float(target.points[:, 0].max() / R)},
            "strip_rule": cfg["removal"]["strip_rule"], "reach_eps_phi": reach_eps(cells, cfg["removal"]["reach_fraction"]),
            "strip_rows": np.flatnonzero(p["strip"]).tolist(), "strip_flag_rounds": history,
            "eps_phi_e_range": [float(np.nanmin(p["eps_phi_e"])), float(np.nanmax(p["eps_phi_e"]))] if p["strip"].any() else None,
            "first": {**_runs_record(first), "shape_mismatch_mm": first.problem.shape_mismatch(first.u),
                      "terms": first.problem.terms(first.u)},
            "improved": {**_runs_record(improved), "shape_mismatch_mm": improved.problem.shape_mismatch(improved.u),
                         "terms": improved.problem.terms(improved.u)},
            "cut_pattern": cut, "tables": _tables(cell_table)}
    write_json(Path(design_dir) / summary_name, summ)
    fig.plot_calabash(first, improved, target, figure_stem)
    log.info("calabash: shape mismatch %.3f mm without removal, %.3f mm with strips in rows %s",
             summ["first"]["shape_mismatch_mm"], summ["improved"]["shape_mismatch_mm"], summ["strip_rows"])
    return summ


def squash_sheet(bulb_pred: dict, neck_pred: dict, shape: SquashShape, cfg: dict, n_phi: int, stiff_d: float):
    """The squash's flat sheet (bulb rows, then neck rows) and its removed rectangles (strips, cells)."""
    L, b = cfg["geometry"]["L_mm"], cfg["geometry"]["slit_width_mm"]
    nb, nn = len(bulb_pred["H_mm"]), len(neck_pred["x_mm"])
    H_neck = cfg["ring"]["H_over_L"] * L
    H = np.r_[bulb_pred["H_mm"], np.full(nn, H_neck)]
    d1 = np.vstack([np.repeat(bulb_pred["delta1_over_L"][:, None] * L, n_phi, axis=1),
                    np.repeat(neck_pred["delta1_over_L"][:, None] * L, n_phi, axis=1)])
    stiff = np.where(neck_pred["phi_rad"] > 0, n_phi // 2, 0)
    d1[nb + np.arange(nn), stiff] = stiff_d * L
    sheet = Sheet(L=L, b=b, delta2=cfg["geometry"]["delta2_over_L"] * L, H=H, delta1=d1)
    strips = np.asarray(bulb_pred.get("strip", np.zeros(nb, bool)))
    rects = _strip_rects(bulb_pred["H_mm"], bulb_pred["delta1_over_L"] * L,
                         np.asarray(bulb_pred.get("w_e_mm", np.zeros(nb))), strips, n_phi, L, b)
    Y = sheet.row_bottoms
    cells_removed = []
    for i, m in enumerate(shape.removed_per_side):
        cols = removed_columns(int(stiff[i]), n_phi, int(m))
        cells_removed.append(cols)
        for c in cols:
            rects.append((c * L, float(Y[nb + i]), (c + 1) * L, float(Y[nb + i + 1])))
    return sheet, rects, stiff, cells_removed


def squash_frame(bulb_pred, neck_pred, shape: SquashShape, stiff, cells_removed, n_phi, R: float,
                 L: float) -> pd.DataFrame:
    """design.csv of a squash: bulb rows (strips marked) then neck rows (removed cells marked), base to tip."""
    b = bulb_frame(bulb_pred)
    b["strip_cells"] = [" ".join(map(str, strip_cells(n_phi))) if s else "" for s in b["strip_removed"]]
    b["x_mm"] = 0.0
    nn = len(neck_pred["x_mm"])
    line = shape.neck_centre_line()[1:]
    H = neck_pred["h_mm"] / (1 + neck_pred["eps_z"])
    n = pd.DataFrame({
        "index": len(b) + np.arange(nn), "part": "neck", "H_mm": H, "H_over_L": H / L, "delta1_over_L": neck_pred["delta1_over_L"], "phi_rad": neck_pred["phi_rad"],
        "stiff_column": stiff, "beta_rad": neck_pred["beta_rad"], "eps_z": neck_pred["eps_z"],
        "eps_phi_kirigami": neck_pred.get("eps_phi", np.full(nn, np.nan)),
        "removed_cells": [" ".join(map(str, c)) for c in cells_removed], "n_removed_cells": [len(c) for c in cells_removed],
        "eps_phi": shape.neck_radius / R - 1, "h_mm": neck_pred["h_mm"],
        "theta_rad": neck_pred["theta_rad"], "r_mm": shape.neck_radius, "x_mm": line[:, 0], "z_mm": line[:, 1]})
    return pd.concat([b, n], ignore_index=True)


def run_squash(cfg: dict, target_path, cell_table, ring_table, design_dir, figure_stem,
               summary_name: str = "summary.json") -> dict:
    """The squash: first design (Eq. 1 bulb + Eq. 4 neck), improved (strips + removed cells), joint, S16."""
    from kirigami.geometry import cut_file as pattern
    from kirigami.design import shapes as kshape
    from kirigami.plots import removal as fig

    spec = cfg["removal"]["squash"]
    nb, nn, n_phi = spec["bulb_rows"], spec["neck_rows"], spec["n_phi"]
    L = cfg["geometry"]["L_mm"]
    R = n_phi * L / (2 * np.pi)
    target = load_squash_target(target_path)
    cells = load_cell_table(cell_table)
    ring = load_ring_table(ring_table, cfg["ring"]["H_over_L"], cfg["ring"]["stiff_delta1_over_L"])
    hoop = strip_hoop(cfg, R)
    settings = _settings(cfg)
    m_max = cfg["removal"]["max_removed_per_side"]
    if n_phi != cfg["ring"]["n_cells"]:
        log.warning("squash: the neck's rows (%d cells around) turn as the %d-cell ring of the ring table (the "
                    "paper's approximation; not FE-checked here)", n_phi, cfg["ring"]["n_cells"])
    # -- two steps (the paper): bulb by Eq. 1, neck by Eq. 4
    neck_prob = PathProblem(target.neck, ring, nn, n_phi, L, cells)
    turn = target.neck.max_curvature() * neck_prob.H * (1 + float(np.nanmax(ring.eps_z[ring.converged])))
    neck = _design("squash-neck", neck_prob, settings)
    first_b, bulb, history = strip_design("squash-bulb", target.bulb, cells, nb, n_phi, cfg, hoop, settings)
    before = squash_shape(first_b.prediction, neck.prediction, R, n_phi, hoop, target, 0)
    after = squash_shape(bulb.prediction, neck.prediction, R, n_phi, hoop, target, m_max)
    strips_only = squash_shape(bulb.prediction, neck.prediction, R, n_phi, hoop, target, 0)
    # -- joint: bulb (with the same strip rows) and neck in one objective
    joint_prob = JointSquashProblem(bulb.problem, neck_prob, coupled=True)
    joint_runs = optimise(joint_prob, settings)
    joint = Design("squash-joint", joint_prob, joint_runs)
    ua, up = joint_prob.split(joint.u)
    jb, jn = bulb.problem.predict(ua), neck_prob.predict(up)
    joint_shape = squash_shape(jb, jn, R, n_phi, hoop, target, m_max)
    joint_strips_only = squash_shape(jb, jn, R, n_phi, hoop, target, 0)
    two_step_u = np.concatenate([bulb.u, neck.u])
    # -- S16: one constant w_e for every strip row
    const = cfg["removal"]["constant_w_e_mm"]
    _, bulb_c, _ = strip_design("squash-bulb-constant-w_e", target.bulb, cells, nb, n_phi, cfg, hoop, settings,
                                first=first_b, w_e_const=const)
    const_shape = squash_shape(bulb_c.prediction, neck.prediction, R, n_phi, hoop, target, m_max)
    # -- outputs of the improved two-step design (the paper's)
    design_dir = Path(design_dir)
    stiff_d = cfg["ring"]["stiff_delta1_over_L"]
    sheet, rects, stiff, removed = squash_sheet(bulb.prediction, neck.prediction, after, cfg, n_phi, stiff_d)
    frame = squash_frame(bulb.prediction, neck.prediction, after, stiff, removed, n_phi, R, L)
    write_csv(design_dir / "design.csv", frame)
    s0, _, st0, rm0 = squash_sheet(first_b.prediction, neck.prediction, before, cfg, n_phi, stiff_d)
    f0 = squash_frame(first_b.prediction, neck.prediction, before, st0, rm0, n_phi, R, L)
    write_csv(design_dir / "design_first.csv", f0)
    sj, rj, stj, rmj = squash_sheet(jb, jn, joint_shape, cfg, n_phi, stiff_d)
    fj = squash_frame(jb, jn, joint_shape, stj, rmj, n_phi, R, L)
    write_csv(design_dir / "design_joint.csv", fj)
    n_slits = pattern.write_svg(sheet, design_dir / "cut_pattern.svg", removed=rects,
                                title="kirigami sheet of the squash (strips and cells cut out)")
    pattern.write_svg(s0, design_dir / "cut_pattern_first.svg", title="kirigami sheet of the squash, first design")
    for name, s in (("shape.vtp", after), ("shape_first.vtp", before)):
        kshape.save(squash_mesh(s), design_dir / name)
    mm = {k: mismatch_record(s, target, bulb.problem) for k, s in (
        ("first", before), ("strips_only", strips_only), ("improved", after), ("joint_strips_only", joint_strips_only),
        ("joint", joint_shape), ("constant_w_e", const_shape))}
    summ = {
        "name": "squash", "kind": "axisymmetric bulb (Eq. 1) + path neck (Eq. 4), then removal",
        "bulb_rows": nb, "neck_rows": nn, "n_phi": n_phi, "R_mm": R, "P_kPa": cfg["load"]["Pbar_N_per_mm"] / R / KPA,
        "target": {"path": str(target_path), "sha256": file_digest(target_path), "bulb_height_mm": target.bulb.height,
                   "neck_length_mm": target.neck.length, "bulb_r_max_over_R": float(target.bulb.points[:, 0].max() / R),
                   "neck_tip_r_over_R": float(target.neck_radius[-1] / R), "neck_max_turn_per_row_rad": turn},
        "dtheta_max_rad": ring.dtheta_max, "ring_n_cells": cfg["ring"]["n_cells"],
        "strip_rule": cfg["removal"]["strip_rule"], "reach_eps_phi": reach_eps(cells, cfg["removal"]["reach_fraction"]),
        "strip_rows": np.flatnonzero(bulb.prediction["strip"]).tolist(), "strip_flag_rounds": history,
        "eps_phi_e_range": [float(np.nanmin(bulb.prediction["eps_phi_e"])), float(np.nanmax(bulb.prediction["eps_phi_e"]))]
        if bulb.prediction["strip"].any() else None,
        "neck_removed_cells": {int(i): c for i, c in enumerate(removed) if c},
        "neck_removed_rows": [int(i) for i, c in enumerate(removed) if c],
        "mismatch_mm": mm, "mismatch_measure": "silhouette_mm: outline of the balloon in its bending plane (bulb "
        "profile mirrored, union the neck's tube), mean of the two mean distances between the outlines sampled "
        "every 0.5 mm; the neck starts at the bulb's predicted top",
        "first_bulb": {**_runs_record(first_b), "shape_mismatch_mm": first_b.problem.shape_mismatch(first_b.u)},
        "improved_bulb": {**_runs_record(bulb), "shape_mismatch_mm": bulb.problem.shape_mismatch(bulb.u)},
        "constant_w_e": {**_runs_record(bulb_c), "w_e_mm": const, "shape_mismatch_mm": bulb_c.problem.shape_mismatch(bulb_c.u)},
        "neck": {**_runs_record(neck), "terms": neck_prob.terms(neck.u)},
        "joint": {**_runs_record(joint), "two_step_objective_mm": float(joint_prob.objective(two_step_u)),
                  "terms": joint_prob.terms(joint.u), "two_step_terms": joint_prob.terms(two_step_u)},
        "cut_pattern": {"slits": n_slits, "removed_regions": len(rects), "width_mm": sheet.width, "height_mm": sheet.height},
        "tables": _tables(cell_table, ring_table)}
    write_json(design_dir / summary_name, summ)
    fig.plot_squash(target, {"first": before, "improved": after, "joint": joint_shape}, mm, R, figure_stem,
                    {"per-row $w_e$": bulb, f"constant $w_e$ = {const:g} mm": bulb_c})
    log.info("squash: silhouette mismatch first %.3f mm, strips only %.3f, strips + cells %.3f, joint %.3f, "
             "constant w_e %.3f", *(mm[k]["silhouette_mm"] for k in ("first", "strips_only", "improved", "joint",
                                                                     "constant_w_e")))
    return summ


def squash_mesh(s: SquashShape):
    """The bulb's surface of revolution and the neck's tube (from the bulb's top), one PolyData."""
    from kirigami.design import shapes as kshape

    b = s.bulb
    bulb = kshape.axisymmetric_shape(b["r_mm"], b["z_mm"], float(b["z_top_mm"]))
    line = s.neck_centre_line()
    neck = kshape.tube_surface(line[:, 0], line[:, 1], np.r_[s.neck_radius[0], s.neck_radius])
    return bulb.append_polydata(neck)
