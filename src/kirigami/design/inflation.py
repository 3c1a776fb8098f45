r"""The shapes of a design along its inflation: the rows of its ``design.csv`` at any pressure of the load path.

A design's cut is fixed: every row keeps the ``H``, ``delta1``, kind (a ring with its stiff cell, a uniform
row), strips cut out and cells removed that its ``design.csv`` gives; only the pressure changes.  At
``Pbar`` the tables are the load-path tables read there
(:func:`kirigami.inputs.pressure_tables.cell_table_at`, :func:`~kirigami.inputs.pressure_tables.ring_table_at`:
linear in ``Pbar`` between recorded pressures, and from the deflated state, every strain 0 at ``Pbar = 0``,
below the lowest one), and each row follows the forward model of its design:

* a cell row (the jar, the bulbs, a path's uniform rows): ``eps = eps_table(H/L, delta1/L)``, bilinear;
* a strip row (the calabash, the squash's bulb), Eq. 8 with the row's cut ``w_e``:
  ``eps_tot = ((L - w_e) eps_phi + w_e eps_phi_e(eps_z)) / L``, ``eps_phi_e`` Eq. 7 at ``P = Pbar / R``,
  ``r = R`` (:func:`kirigami.models.strip_removal.strip_hoop`);
* a ring row (the hook, the squash's neck): ``dtheta(delta1)`` of the ring table, the turning
  ``beta = cos(phi) dtheta`` towards its stiff cell, ``eps_z`` the ring's at that turning; a path's tube
  radius ``R (1 + eps_phi(H/L, delta1))`` as the path designs have it;
* a neck row with ``2m`` cells removed: ``r = R (1 + ((n_phi - 2m) eps_phi + 2m eps_phi_e) / n_phi)``
  (:func:`kirigami.design.neck.ring_hoop`);
* a balloon of Fig. 1e-g: :func:`kirigami.design.balloons.build_balloon` on the tables at ``Pbar``.

Then Eqs. 2-3 (:func:`~kirigami.design.forward.axisymmetric_rows`), Eqs. 5-6
(:func:`~kirigami.design.forward.path_rows`) or the frame path place the rows, and the shape is the
design's own surface.  At ``Pbar = 0`` every row is deflated, ``r = R``, ``h = H``, no turning: the
cylinder the sheet rolls into.  Nothing is written here (:mod:`kirigami.pipeline.inflation` writes).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyvista as pv

from kirigami.design.balloons import Balloon, BalloonSettings, build_balloon, frame_path
from kirigami.design.forward import axisymmetric_rows, path_rows
from kirigami.design.neck import SquashShape, ring_hoop
from kirigami.design.shapes import axisymmetric_shape, path_shape
from kirigami.design.squash import squash_mesh
from kirigami.models.strip_removal import StripHoop, strip_hoop
from kirigami.inputs.pressure_tables import (SAME_PRESSURE, cell_path_frame, cell_table_at, recorded_pressures,
                                             ring_path_frame, ring_table_at)
from kirigami.inputs.tables import CellTable, RingTable, TableError
from kirigami.models.strip_removal import eps_total
from kirigami.units import KPA

#: the design kinds along the inflation: Eq. 1 rows, Eq. 1 rows with strips, a path, the squash, a balloon
KINDS = ("axisymmetric", "strips", "path", "squash", "balloon")
#: the columns of ``design.csv`` each kind reads
ROW_COLUMNS = {"axisymmetric": ("H_over_L", "delta1_over_L"),
               "strips": ("H_over_L", "delta1_over_L", "strip_removed", "w_e_mm"),
               "path": ("H_over_L", "delta1_over_L", "row", "phi_rad"),
               "squash": ("part", "H_over_L", "delta1_over_L", "strip_removed", "w_e_mm", "row", "phi_rad",
                          "n_removed_cells"),
               "balloon": ("H_over_L", "delta1_over_L", "stiff_column")}


class InflationError(ValueError):
    """A design or pressure the inflation cannot evaluate; the message names the design, field or pressure."""


@dataclass(frozen=True)
class InflationDesign:
    """A design's rows (its ``design.csv``), kind, cells around, design pressure ``Pbar`` (N/mm) and the
    config sections its forward model reads (``geometry``, ``ring``, ``elastomer``, ``removal``, ``balloons``)."""

    name: str
    kind: str
    rows: pd.DataFrame
    n_phi: int
    Pbar: float
    cfg: dict

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InflationError(f"design {self.name}: kind {self.kind!r} is not one of {', '.join(KINDS)}")
        missing = [c for c in ROW_COLUMNS[self.kind] if c not in self.rows.columns]
        if missing:
            raise InflationError(f"design {self.name}: its design.csv lacks the column(s) {', '.join(missing)} "
                                 f"a {self.kind} design's rows need")
        if self.kind in ("strips", "squash") and self.cfg["removal"].get("strip_model", "eq8") != "eq8":
            raise InflationError(f"design {self.name}: removal.strip_model = {self.cfg['removal']['strip_model']}: "
                                 "the strip table has no load path, so its strip rows cannot be followed along "
                                 "the inflation (use eq8)")

    @classmethod
    def read(cls, name: str, kind: str, design_csv: str | Path, n_phi: int, Pbar: float, cfg: dict) -> InflationDesign:
        return cls(name, kind, pd.read_csv(design_csv), int(n_phi), float(Pbar), cfg)

    @property
    def L(self) -> float:
        return float(self.cfg["geometry"]["L_mm"])

    @property
    def R(self) -> float:
        """``R = n_phi L / 2 pi`` (mm)."""
        return self.n_phi * self.L / (2.0 * np.pi)

    def P_kPa(self, Pbar: float) -> float:
        """The pressure ``P = Pbar / R`` in kPa."""
        return float(Pbar) / self.R / KPA


@dataclass(frozen=True)
class PathTables:
    """The cell and ring load-path tables (``cell_strains_path.csv``, ``ring_path.csv``), read once."""

    cell_path: Path
    cell_frame: pd.DataFrame
    ring_path: Path | None = None
    ring_frame: pd.DataFrame | None = None

    @classmethod
    def read(cls, cell_path, ring_path=None) -> PathTables:
        """Both tables; the ring's recorded pressures must be the cell table's."""
        t = cls(Path(cell_path), cell_path_frame(cell_path), None if ring_path is None else Path(ring_path),
                None if ring_path is None else ring_path_frame(ring_path))
        if t.ring_frame is not None:
            a, b = t.pressures(), recorded_pressures(t.ring_frame)
            if a.shape != b.shape or not np.allclose(a, b, rtol=SAME_PRESSURE, atol=0):
                raise TableError(f"the load-path tables {cell_path} and {ring_path} record different pressures "
                                 f"({a.tolist()} and {b.tolist()} N/mm)")
        return t

    def pressures(self) -> np.ndarray:
        """The recorded ``Pbar`` (N/mm), ascending."""
        return recorded_pressures(self.cell_frame)

    def cells_at(self, Pbar: float) -> CellTable:
        return cell_table_at(self.cell_path, Pbar, from_zero=True, frame=self.cell_frame)

    def ring_at(self, Pbar: float, ring_cfg: dict) -> RingTable:
        if self.ring_frame is None:
            raise InflationError("this design has ring rows: it needs the ring load-path table (ring_path.csv)")
        return ring_table_at(self.ring_path, Pbar, ring_cfg["H_over_L"], ring_cfg["stiff_delta1_over_L"],
                             from_zero=True, frame=self.ring_frame)


@dataclass
class InflationState:
    """A design at ``Pbar``: its shape, the lines a figure draws (``profile``: ``(m, 4)`` of ``r, 0, z, r``;
    ``centre_line``: ``(m, 4)`` of ``x, y, z, radius``) and each row's strains (``rows``)."""

    Pbar: float
    P_kPa: float
    fraction: float
    shape: pv.PolyData
    lines: dict[str, np.ndarray]
    rows: pd.DataFrame


# --------------------------------------------------------------------------- the rows at a pressure


def cell_part(rows: pd.DataFrame, cells: CellTable, hoop: StripHoop | None, R: float, L: float) -> dict:
    """Eq. 1 rows at the tables ``cells``: Eqs. 2-3 on ``eps_table(H/L, delta1/L)``, Eq. 8 in the strip rows
    (``hoop``: Eq. 7 at the pressure; None: the deflated elastomer, ``eps_phi_e = 0``)."""
    Hl, d = rows["H_over_L"].to_numpy(float), rows["delta1_over_L"].to_numpy(float)
    eps_z, eps_phi = cells.strains(Hl, d)
    if "strip_removed" in rows.columns:
        w_e = np.where(rows["strip_removed"].astype(bool), rows["w_e_mm"].to_numpy(float), 0.0)
        eps_e = np.zeros_like(eps_z) if hoop is None else np.nan_to_num(hoop(eps_z))
        eps_phi = eps_total(eps_phi, eps_e, w_e, L)
    H = Hl * L
    r, z, top = axisymmetric_rows(H, eps_z, eps_phi, R)
    return {"H_mm": H, "eps_z": eps_z, "eps_phi": eps_phi, "h_mm": H * (1 + eps_z), "r_mm": r, "z_mm": z,
            "z_top_mm": float(top)}


def ring_part(rows: pd.DataFrame, cells: CellTable, ring: RingTable | None, R: float, L: float) -> dict:
    """A path's rows at the tables: ring rows turn by ``dtheta(delta1)`` towards their stiff cell (``eps_z``
    the ring's, :meth:`~kirigami.inputs.tables.RingTable.row` of that turning), uniform rows take the cell
    table's ``eps_z``; Eqs. 5-6 place them; the tube radius is ``R (1 + eps_phi(H/L, delta1))``.
    ``ring`` None: the deflated rows (no turning, the ring's ``eps_z = 0``)."""
    Hl, d = rows["H_over_L"].to_numpy(float), rows["delta1_over_L"].to_numpy(float)
    is_ring = (rows["row"] == "ring").to_numpy()
    eps_z, eps_phi = cells.strains(Hl, d)
    dtheta = np.zeros_like(d)
    if ring is not None and is_ring.any():
        dtheta[is_ring] = ring.dtheta_of(d[is_ring])
        d_back, ez_ring = ring.row(dtheta[is_ring])
        ez_ring = np.where(np.abs(d_back - d[is_ring]) < 1e-6, ez_ring, np.nan)  # a failed point or a flat curve
        eps_z[is_ring] = ez_ring
    elif is_ring.any():
        eps_z[is_ring] = 0.0
    beta = np.where(is_ring, np.cos(np.nan_to_num(rows["phi_rad"].to_numpy(float))) * dtheta, 0.0)
    H = Hl * L
    h = H * (1 + eps_z)
    x, z, theta = path_rows(h, beta)
    return {"H_mm": H, "eps_z": eps_z, "eps_phi": eps_phi, "beta_rad": beta, "h_mm": h, "theta_rad": theta,
            "x_mm": x, "z_mm": z, "radius_mm": R * (1 + eps_phi)}


def neck_radius(neck: dict, rows: pd.DataFrame, hoop: StripHoop | None, n_phi: int, R: float) -> np.ndarray:
    """The neck rows' radii with their removed cells (``n_removed_cells = 2m``, Eq. 8 on the ring)."""
    m = rows["n_removed_cells"].fillna(0).to_numpy(float) / 2.0
    eps_e = np.zeros_like(neck["eps_z"]) if hoop is None else np.nan_to_num(hoop(neck["eps_z"]))
    return R * (1 + ring_hoop(neck["eps_phi"], eps_e, n_phi, m))


def profile_line(part: dict) -> np.ndarray:
    """``(r^0, 0), (r^i, z^i)..., (r^{n-1}, z_top)`` as ``(m, 4)`` lines ``r, 0, z, r``."""
    r = np.r_[part["r_mm"][0], part["r_mm"], part["r_mm"][-1]]
    z = np.r_[0.0, part["z_mm"], part["z_top_mm"]]
    return np.column_stack([r, np.zeros_like(r), z, r])


def centre_line(points: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """``(m, 4)`` lines ``x, y, z, radius`` of a centre line ``(m, 2 | 3)`` (2: the ``x-z`` plane)."""
    points = np.asarray(points, float)
    if points.shape[1] == 2:
        points = np.column_stack([points[:, 0], np.zeros(len(points)), points[:, 1]])
    return np.column_stack([points, np.asarray(radius, float)])


def row_frame(part: dict, name: str) -> pd.DataFrame:
    """The rows' strains and places in a part's record (the keys it has of a fixed list)."""
    keys = [k for k in ("eps_z", "eps_phi", "beta_rad", "h_mm", "r_mm", "radius_mm", "x_mm", "z_mm") if k in part]
    frame = pd.DataFrame({k: np.asarray(part[k], float) for k in keys})
    frame.insert(0, "part", name)
    return frame


# --------------------------------------------------------------------------- each kind at a pressure


def hoop_at(design: InflationDesign, Pbar: float) -> StripHoop | None:
    """Eq. 7 of the bare elastomer at ``P = Pbar / R``, ``r = R`` (tabulated in ``eps_z``); None at ``Pbar = 0``."""
    if Pbar <= 0:
        return None
    return strip_hoop({"elastomer": design.cfg["elastomer"], "load": {"Pbar_N_per_mm": Pbar}}, design.R)


def _ring(design: InflationDesign, tables: PathTables, Pbar: float) -> RingTable | None:
    """The ring table at ``Pbar``; None deflated (``Pbar = 0``: every ring row straight)."""
    return tables.ring_at(Pbar, design.cfg["ring"]) if Pbar > 0 else None


def _axisymmetric(design: InflationDesign, tables: PathTables, Pbar: float):
    hoop = hoop_at(design, Pbar) if design.kind == "strips" else None
    part = cell_part(design.rows, tables.cells_at(Pbar), hoop, design.R, design.L)
    shape = axisymmetric_shape(part["r_mm"], part["z_mm"], part["z_top_mm"])
    return shape, {"profile": profile_line(part)}, row_frame(part, "body")


def _path(design: InflationDesign, tables: PathTables, Pbar: float):
    part = ring_part(design.rows, tables.cells_at(Pbar), _ring(design, tables, Pbar), design.R, design.L)
    shape = path_shape(part["x_mm"], part["z_mm"], part["radius_mm"])
    radius = np.r_[part["radius_mm"][0], part["radius_mm"]]
    line = centre_line(np.column_stack([np.r_[0.0, part["x_mm"]], np.r_[0.0, part["z_mm"]]]), radius)
    return shape, {"centre_line": line}, row_frame(part, "path")


def _squash(design: InflationDesign, tables: PathTables, Pbar: float):
    rows = design.rows
    bulb_rows, neck_rows = rows[rows["part"] == "bulb"], rows[rows["part"] == "neck"]
    cells, hoop = tables.cells_at(Pbar), hoop_at(design, Pbar)
    bulb = cell_part(bulb_rows, cells, hoop, design.R, design.L)
    neck = ring_part(neck_rows, cells, _ring(design, tables, Pbar), design.R, design.L)
    neck["radius_mm"] = neck_radius(neck, neck_rows, hoop, design.n_phi, design.R)
    m = (neck_rows["n_removed_cells"].fillna(0).to_numpy(float) // 2).astype(int)
    s = SquashShape(bulb, neck, neck["radius_mm"], m)
    lines = {"profile": profile_line(bulb),
             "centre_line": centre_line(s.neck_centre_line(), np.r_[s.neck_radius[0], s.neck_radius])}
    return squash_mesh(s), lines, pd.concat([row_frame(bulb, "bulb"), row_frame(neck, "neck")], ignore_index=True)


def balloon_at(design: InflationDesign, tables: PathTables, Pbar: float) -> Balloon:
    """The balloon ``design.name`` of the ``balloons`` section on the tables at ``Pbar`` (deflated at 0), its
    rows checked against ``design.csv``."""
    rows, cfg = design.rows, design.cfg
    cols = rows["stiff_column"].to_numpy(int)
    if Pbar <= 0:
        n, H = len(rows), float(rows["H_over_L"].iloc[0]) * design.L
        zero = np.zeros(n)
        p, F = frame_path(np.full(n, H), zero, zero)
        return Balloon(design.name, design.n_phi, design.L, H, float(rows["delta1_over_L"].iloc[0]),
                       cfg["ring"]["stiff_delta1_over_L"], cols, zero, zero, zero, p, F)
    ring = tables.ring_at(Pbar, cfg["ring"]) if (cols >= 0).any() else None
    b = build_balloon(design.name, cfg["balloons"]["cases"][design.name], BalloonSettings.from_config(cfg),
                      tables.cells_at(Pbar), ring)
    same = b.n_rows == len(rows) and np.array_equal(b.columns, cols) and np.allclose(
        b.delta1_over_L, rows["delta1_over_L"].to_numpy(float), rtol=0, atol=1e-12)
    if not same:
        raise InflationError(f"balloon {design.name}: balloons.cases.{design.name} no longer makes the rows of its "
                             "design.csv (rerun rule balloon)")
    return b


def _balloon(design: InflationDesign, tables: PathTables, Pbar: float):
    b = balloon_at(design, tables, Pbar)
    rows = pd.DataFrame({"part": "balloon", "eps_z": b.eps_z, "eps_phi": b.eps_phi, "beta_rad": b.dtheta,
                         "h_mm": b.h, "radius_mm": b.radius, "x_mm": b.p[1:, 0], "y_mm": b.p[1:, 1],
                         "z_mm": b.p[1:, 2]})
    return b.shape(), {"centre_line": centre_line(b.p, np.r_[b.radius[0], b.radius])}, rows


BUILDERS = {"axisymmetric": _axisymmetric, "strips": _axisymmetric, "path": _path, "squash": _squash,
            "balloon": _balloon}


def state_at(design: InflationDesign, tables: PathTables, Pbar: float) -> InflationState:
    """The design at ``Pbar`` (N/mm, from 0 to the largest recorded pressure; see the module).

    Raises :class:`InflationError` outside the recorded range, or where a row lands where the tables have no
    converged data (the message names the pressure)."""
    P_max = float(tables.pressures()[-1])
    tol = SAME_PRESSURE * P_max
    where = f"design {design.name} at Pbar = {Pbar:.6g} N/mm (P = {design.P_kPa(max(Pbar, 0.0)):.4g} kPa)"
    if not -tol <= Pbar <= P_max + tol:
        raise InflationError(f"{where}: outside the recorded load path, 0 to {P_max:.6g} N/mm")
    at = 0.0 if Pbar <= tol else float(Pbar)
    try:
        shape, lines, rows = BUILDERS[design.kind](design, tables, at)
    except InflationError:
        raise
    except ValueError as e:  # a table that cannot be read there (TableError), a balloon's row (BalloonError)
        raise InflationError(f"{where}: {e}") from None
    bad = rows.index[~np.isfinite(rows[["eps_z", "eps_phi"]].to_numpy()).all(axis=1)].tolist()
    if bad or not np.isfinite(shape.points).all():
        raise InflationError(f"{where}: row(s) {bad} fall where the tables have no converged data")
    return InflationState(at, design.P_kPa(at), at / design.Pbar, shape, lines, rows)


# --------------------------------------------------------------------------- pressures and measures


def frame_pressures(Pbar: float, frames: int) -> np.ndarray:
    """``frames`` pressures evenly spaced from 0 (the deflated cylinder) to the design's ``Pbar``."""
    if int(frames) < 2:
        raise InflationError(f"inflation.frames = {frames}: a movie needs at least 2 frames (allowed: 2 to 500)")
    return np.linspace(0.0, float(Pbar), int(frames))


def measures(state: InflationState) -> dict:
    """Height (mm, the shape's extent in ``z``), the largest section radius, and of a centre line its length,
    tip and the angle of its last segment to the ``z`` axis (deg)."""
    lo, hi = np.asarray(state.shape.bounds[0::2]), np.asarray(state.shape.bounds[1::2])
    out = {"height_mm": float(hi[2] - lo[2]), "width_mm": float(hi[0] - lo[0]),
           "r_max_mm": float(np.max(state.shape.point_data["radius"]))}
    if "centre_line" in state.lines:
        c = state.lines["centre_line"][:, :3]
        seg = np.diff(c, axis=0)
        t = seg[-1] / np.linalg.norm(seg[-1])
        out.update({"centre_line_length_mm": float(np.linalg.norm(seg, axis=1).sum()), "tip_mm": c[-1].tolist(),
                    "tip_angle_deg": float(np.degrees(np.arccos(np.clip(t[2], -1.0, 1.0))))})
    return out


def shape_distance(a: pv.PolyData, b: pv.PolyData) -> float | None:
    """The largest distance (mm) between corresponding points of two shapes of one topology; None otherwise."""
    if a.n_points != b.n_points:
        return None
    return float(np.linalg.norm(np.asarray(a.points) - np.asarray(b.points), axis=1).max())
