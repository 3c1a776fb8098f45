"""Target shapes of the inverse design: loading and validation.

A target is a CSV polyline in mm, ``#`` lines are comments (the note of how
the file was made), the first other line is the header:

* ``axisymmetric`` (Eq. 1): the profile ``A`` of a surface of revolution,
  columns ``r, z``; ``r > 0`` everywhere, ``z`` starts at 0 (the balloon's
  base) and increases strictly, so the profile is a function ``r(z)``.  Its
  height is ``H_A = z_last``.
* ``path`` (Eq. 4): the planar centre line ``P`` of a bending balloon,
  columns ``x, z``; it starts at ``(0, 0)`` (the base, where the forward model
  starts heading along ``+z``) and has no repeated consecutive points.  Its
  length ``L_P`` is the polyline's.

Anything else is refused with a :class:`TargetError` naming the file and the
line.  A target may also be drawn: an ``.svg`` file (:mod:`kirigami.inputs.svg_target`).

On loading, a target is brought to what a design resolves (:class:`TargetSettings`,
:mod:`kirigami.inputs.resample`): a file of more than ``exact_up_to_points`` points (a digitised
photograph, a CAD export, a scan), a drawing, or a target smoothed on request is simplified by
Douglas-Peucker to ``tolerance_mm``, endpoints kept; a smaller one is used as written.  What was done
is the target's ``preparation`` (recorded in the design's ``summary.json``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from kirigami.inputs.resample import ResampleError, prepare
from kirigami.inputs.tables import cells_around_range
from kirigami.inputs.svg_target import SvgTargetError, read_svg_target

KINDS = ("axisymmetric", "path")
COLUMNS = {"axisymmetric": ("r", "z"), "path": ("x", "z")}
MIN_POINTS = 2


class TargetError(ValueError):
    """A target file that cannot be used; the message names the file and line."""


@dataclass(frozen=True)
class TargetSettings:
    """How a target is read (config section ``targets``; ``kirigami design --target-tolerance``, ``--smooth``,
    ``--scale``): the Douglas-Peucker tolerance (mm), the largest point count used as written, the
    smoothing width (mm, 0: none) and an SVG drawing's mm per user unit (None: the document's)."""

    tolerance_mm: float = 0.05
    exact_up_to_points: int = 500
    smooth_mm: float = 0.0
    scale_mm_per_unit: float | None = None

    @classmethod
    def from_config(cls, section: dict | None) -> "TargetSettings":
        """From the config's ``targets`` section (absent keys: the defaults); checked."""
        known = {k: v for k, v in (section or {}).items() if k in cls.__dataclass_fields__}
        settings = cls(**known)
        settings.check()
        return settings

    def check(self) -> None:
        """Refuse a setting outside its range with a :class:`TargetError` naming it."""
        if not (isinstance(self.tolerance_mm, (int, float)) and 0 < self.tolerance_mm <= 10):
            raise TargetError(f"target tolerance (--target-tolerance, targets.tolerance_mm) = {self.tolerance_mm!r} "
                              "must be in (0, 10] mm")
        if not (isinstance(self.exact_up_to_points, int) and self.exact_up_to_points >= 0):
            raise TargetError(f"targets.exact_up_to_points = {self.exact_up_to_points!r} must be an integer >= 0")
        if not (isinstance(self.smooth_mm, (int, float)) and 0 <= self.smooth_mm <= 1000):
            raise TargetError(f"smoothing width (--smooth, targets.smooth_mm) = {self.smooth_mm!r} must be in [0, 1000] mm")
        if self.scale_mm_per_unit is not None and not (isinstance(self.scale_mm_per_unit, (int, float))
                                                       and 0 < self.scale_mm_per_unit <= 1e6):
            raise TargetError(f"SVG scale (--scale, targets.scale_mm_per_unit) = {self.scale_mm_per_unit!r} must be "
                              "a number of mm per drawing unit in (0, 1e6]")

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class Target:
    """A target polyline ``points[k] = (r_k, z_k)`` or ``(x_k, z_k)`` in mm.

    ``length_mm``: the path's length before simplification (None: the polyline's); ``preparation``:
    how the points were read and resampled (:func:`kirigami.inputs.resample.prepare`), None when
    built directly."""

    kind: str
    points: np.ndarray
    source: str = ""
    length_mm: float | None = None
    preparation: dict | None = None

    @property
    def height(self) -> float:
        """``H_A``: the profile's height (its last ``z``, the base being at 0)."""
        return float(self.points[-1, 1] - self.points[0, 1])

    @property
    def length(self) -> float:
        """``L_P``: the length of the path read (kept through its simplification)."""
        if self.length_mm is not None:
            return float(self.length_mm)
        return float(np.sum(np.hypot(*np.diff(self.points, axis=0).T)))

    def max_curvature(self) -> float:
        """Largest curvature of the polyline, 1/mm: turning angle at a vertex over the mean of its two segments."""
        seg = np.diff(self.points, axis=0)
        if len(seg) < 2:
            return 0.0
        ang = np.unwrap(np.arctan2(seg[:, 0], seg[:, 1]))
        ds = np.hypot(*seg.T)
        return float(np.max(np.abs(np.diff(ang)) / (0.5 * (ds[1:] + ds[:-1]))))

    def scaled(self, factor: float) -> "Target":
        """The same shape, every coordinate times ``factor``."""
        length = None if self.length_mm is None else self.length_mm * float(factor)
        return replace(self, points=self.points * float(factor), source=f"{self.source} (scaled x{factor:.6g})",
                       length_mm=length)


def _fail(path: Path, line: int | None, msg: str) -> None:
    where = f"target file {path}" + (f", line {line}" if line is not None else "")
    raise TargetError(f"{where}: {msg}")


def load_target(path: str | Path, kind: str, settings: TargetSettings | None = None) -> Target:
    """Read and validate the target ``path`` of ``kind`` (``axisymmetric`` or ``path``): a CSV, or an SVG
    drawing (``.svg``), then prepared by ``settings`` (default :class:`TargetSettings`; see the module)."""
    path = Path(path)
    settings = settings or TargetSettings()
    settings.check()
    if kind not in KINDS:
        raise TargetError(f"target kind {kind!r} is not one of {', '.join(KINDS)}")
    if not path.is_file():
        _fail(path, None, "does not exist (or is not a file)")
    if path.suffix.lower() == ".svg":
        try:
            drawn = read_svg_target(path, kind, settings.tolerance_mm, settings.scale_mm_per_unit)
        except SvgTargetError as e:
            _fail(path, None, str(e))
        check_points(path, kind, None, drawn.points)
        return prepared(path, kind, drawn.points, settings, drawn.info, always=True)
    return prepared(path, kind, read_csv_points(path, kind), settings, {"format": "csv"})


def check_points(path: Path, kind: str, lines: list[int] | None, pts: np.ndarray) -> None:
    """The rules of ``kind`` on ``pts`` (``lines``: their file lines, None for a drawing's samples)."""
    lines = lines if lines is not None else [None] * len(pts)
    if kind == "axisymmetric":
        check_profile_points(path, lines, pts)
    else:
        check_path_points(path, lines, pts)


def prepared(path: Path, kind: str, pts: np.ndarray, settings: TargetSettings, info: dict,
             always: bool = False) -> Target:
    """The target of the points read, smoothed and simplified by ``settings`` (:func:`~kirigami.inputs.resample.prepare`)."""
    try:
        used, length, report = prepare(pts, kind, settings.tolerance_mm, settings.exact_up_to_points,
                                       settings.smooth_mm, always)
    except ResampleError as e:
        _fail(path, None, str(e))
    if settings.smooth_mm:
        check_points(path, kind, None, used)
    report = {**info, **report, "settings": settings.as_dict()}
    length = length if kind == "path" and report["resampled"] else None   # as read: the polyline's own
    return Target(kind, used, str(path), length, report)


def read_csv_points(path: Path, kind: str) -> np.ndarray:
    """The points of a CSV target of ``kind``, checked by its rules (the module's note)."""
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        _fail(path, None, f"cannot be read as text: {e}")
    want = COLUMNS[kind]
    header: list[str] | None = None
    header_line = None
    rows: list[tuple[int, list[float]]] = []
    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.split(",")]
        if header is None:
            header, header_line = [f.lower() for f in fields], n
            missing = [c for c in want if c not in header]
            extra = [c for c in header if c not in want]
            if missing or extra or len(header) != len(want):
                _fail(path, n, f"header {', '.join(fields)!s} must name exactly the columns "
                      f"{', '.join(want)} of {'an' if kind[0] in 'aeiou' else 'a'} {kind} target"
                      + (f" (missing: {', '.join(missing)})" if missing else "")
                      + (f" (unexpected: {', '.join(extra)})" if extra else ""))
            continue
        if len(fields) != len(header):
            _fail(path, n, f"expected {len(header)} comma-separated values ({', '.join(header)}), got {len(fields)}")
        values = []
        for name, f in zip(header, fields):
            try:
                v = float(f)
            except ValueError:
                _fail(path, n, f"{name} = {f!r} is not a number")
            if not math.isfinite(v):
                _fail(path, n, f"{name} = {f} is not finite")
            values.append(v)
        rows.append((n, [values[header.index(c)] for c in want]))
    if header is None:
        _fail(path, None, f"is empty: it needs a header line '{','.join(want)}' and at least {MIN_POINTS} points")
    if len(rows) < MIN_POINTS:
        _fail(path, header_line, f"has {len(rows)} data line(s) after the header; a polyline needs at least {MIN_POINTS}")
    pts = np.array([v for _, v in rows], dtype=float)
    check_points(path, kind, [n for n, _ in rows], pts)
    return pts


def check_profile_points(path: Path, lines: list[int], pts: np.ndarray) -> None:
    r, z = pts.T
    for k in range(len(r)):
        if r[k] <= 0:
            _fail(path, lines[k], f"r = {r[k]:g} must be > 0 (a radius of the surface of revolution)")
    if z[0] != 0.0:
        _fail(path, lines[0], f"the profile must start at z = 0 (the balloon's base), not z = {z[0]:g}")
    for k in range(1, len(z)):
        if not z[k] > z[k - 1]:
            _fail(path, lines[k], f"z = {z[k]:g} does not increase (z = {z[k - 1]:g} on line {lines[k - 1]}); "
                  "an axisymmetric profile must be a function r(z) with z strictly increasing")


def check_path_points(path: Path, lines: list[int], pts: np.ndarray) -> None:
    if not np.allclose(pts[0], 0.0, atol=1e-9):
        _fail(path, lines[0], f"the path must start at (x, z) = (0, 0), the balloon's base, not ({pts[0, 0]:g}, {pts[0, 1]:g})")
    seg = np.hypot(*np.diff(pts, axis=0).T)
    for k in np.flatnonzero(seg <= 1e-9):
        _fail(path, lines[k + 1], f"repeats the point of line {lines[k]}: the path's segments must have positive length")


def _range(lo: float, hi: float) -> str:
    return f"[{lo:.4g}, {hi:.4g}] mm"


def check_reach(target: Target, *, radius: tuple[float, float] | None = None,
                size: tuple[float, float] | None = None, R: float | None = None, L: float | None = None,
                size_hint: str = "") -> list[str]:
    """Can a design reach ``target`` at all?  Returns warnings; raises :class:`TargetError` when it cannot.

    ``radius = (r_lo, r_hi)``: the inflated radii the rows can take, ``R (1 + eps_phi)`` over the
    converged cell table (axisymmetric targets).  ``size = (lo, hi)``: the heights (axisymmetric)
    or lengths (path) ``n_z`` rows can add up to.  A profile whose radii all lie outside the
    reachable band is refused (with the ``n_phi`` that would cover it, given ``R`` and ``L``);
    one partly outside, or a size outside its range, gives a warning that says what the
    optimiser will do: the closest fit, with the rows held at the limit where the target is out
    of reach (``size_hint``: what to change, appended to a size warning).
    """
    warnings: list[str] = []
    where = f"target file {target.source}"
    if radius is not None and target.kind == "axisymmetric":
        lo, hi = radius
        r = target.points[:, 0]
        out = (r < lo) | (r > hi)
        short = float(np.max(np.maximum(lo - r, r - hi), initial=0.0))
        hint = ""
        if R is not None and L is not None and R > 0:
            e_lo, e_hi = lo / R - 1.0, hi / R - 1.0
            n_lo, n_hi = cells_around_range(float(r.min()), float(r.max()), e_lo, e_hi, L)
            hint = (f"; n_phi in [{n_lo}, {n_hi}] would cover the whole profile" if n_lo <= n_hi else
                    f"; no n_phi covers it all: r_max / r_min = {r.max() / r.min():.3g} exceeds what the cells "
                    f"allow, (1 + eps_phi_max) / (1 + eps_phi_min) = {(1 + e_hi) / (1 + e_lo):.3g} (scale the "
                    "target's radii or use strip removal)")
        span = f"r from {r.min():.4g} to {r.max():.4g} mm, but the rows of this design reach only r in {_range(lo, hi)}"
        if out.all():
            raise TargetError(f"{where}: {span}: no point of the profile can be reached{hint}")
        if out.any():
            warnings.append(f"{where}: {span}: {int(out.sum())} of {out.size} profile points lie outside, up to "
                            f"{short:.3g} mm; the design will be the closest fit, with its rows held at the radius "
                            f"limit there (see objective_terms in summary.json){hint}")
    if size is not None:
        lo, hi = size
        what, value = ("height", target.height) if target.kind == "axisymmetric" else ("length", target.length)
        if not lo <= value <= hi:
            warnings.append(f"{where}: {what} {value:.4g} mm is outside the {what}s the rows can add up to, about "
                            f"{_range(lo, hi)}; the design will miss it by at least {min(abs(value - lo), abs(value - hi)):.3g} "
                            f"mm (the size term of the objective): change the number of rows{size_hint} or scale the target")
    return warnings


@dataclass(frozen=True)
class SquashTarget:
    """Bulb profile (``r, z`` from 0), neck centre line in its own frame (from ``(0, 0)``), its radii, the joint."""

    bulb: Target
    neck: Target
    neck_radius: np.ndarray
    joint_z: float
    source: str = ""

    @property
    def neck_in_frame(self) -> np.ndarray:
        """The neck's centre line in the balloon's frame (starting at the bulb's top, ``(0, joint_z)``)."""
        return self.neck.points + [0.0, self.joint_z]


SQUASH_COLUMNS = ("part", "x", "z", "r")


def load_squash_target(path: str | Path) -> SquashTarget:
    """Read ``squash.csv``: columns ``part,x,z,r``; ``part`` is ``bulb`` (lines first) then ``neck``.

    Bulb lines: ``x = 0`` and the profile ``(r, z)`` (rules of an axisymmetric target); neck lines: the
    centre line ``(x, z)`` in the same frame, starting at the bulb's top centre ``(0, z_top)``, no repeated
    points (rules of a path target), and ``r > 0`` the tube radius wanted there.
    """
    path = Path(path)

    def fail(line, msg):
        raise TargetError(f"squash target {path}" + (f", line {line}" if line else "") + f": {msg}")

    if not path.is_file():
        fail(None, "does not exist (or is not a file)")
    header, rows = None, {"bulb": [], "neck": []}
    order: list[str] = []
    for n, raw in enumerate(path.read_text().splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        f = [s.strip() for s in line.split(",")]
        if header is None:
            header = [s.lower() for s in f]
            if tuple(header) != SQUASH_COLUMNS:
                fail(n, f"header {', '.join(f)} must be exactly {','.join(SQUASH_COLUMNS)}")
            continue
        if len(f) != 4:
            fail(n, f"expected 4 comma-separated values (part, x, z, r), got {len(f)}")
        part = f[0].lower()
        if part not in rows:
            fail(n, f"part = {f[0]!r} is not 'bulb' or 'neck'")
        if not order or order[-1] != part:
            if part in order:
                fail(n, f"the {part} lines must be consecutive")
            order.append(part)
        try:
            v = [float(s) for s in f[1:]]
        except ValueError:
            fail(n, f"x, z, r = {', '.join(f[1:])} are not all numbers")
        if not all(math.isfinite(x) for x in v):
            fail(n, "x, z, r must be finite")
        if not v[2] > 0:
            fail(n, f"r = {v[2]:g} must be > 0")
        rows[part].append((n, v))
    if header is None:
        fail(None, f"is empty: it needs the header {','.join(SQUASH_COLUMNS)}")
    if order != ["bulb", "neck"]:
        fail(None, f"needs bulb lines followed by neck lines (found parts in the order {order})")
    for part in order:
        if len(rows[part]) < 2:
            fail(rows[part][0][0], f"the {part} needs at least 2 points")
    bl = [n for n, _ in rows["bulb"]]
    bv = np.array([v for _, v in rows["bulb"]])
    for k, (n, v) in enumerate(rows["bulb"]):
        if v[0] != 0:
            fail(n, f"a bulb line has x = {v[0]:g}; the bulb is axisymmetric about x = 0")
    bulb_pts = bv[:, [2, 1]]
    check_profile_points(path, bl, bulb_pts)
    z_top = float(bulb_pts[-1, 1])
    nl = [n for n, _ in rows["neck"]]
    nv = np.array([v for _, v in rows["neck"]])
    if not np.allclose(nv[0, :2], [0.0, z_top], atol=1e-6):
        fail(nl[0], f"the neck must start at the bulb's top centre (0, {z_top:g}), not ({nv[0, 0]:g}, {nv[0, 1]:g})")
    neck_pts = nv[:, :2] - [0.0, z_top]
    check_path_points(path, nl, neck_pts)
    return SquashTarget(Target("axisymmetric", bulb_pts, str(path)), Target("path", neck_pts, str(path)),
                        nv[:, 2].copy(), z_top, str(path))


def load_design_target(path: str | Path, kind: str = "") -> Target | list[Target] | None:
    """The target of a design, for drawing: read as ``kind`` when it names a target kind, else as whichever
    kind reads; a two-part squash target as ``[bulb, neck]`` (the neck in the balloon's frame).  ``None``
    when nothing reads."""
    for k in [k for k in KINDS if kind.startswith(k)] or list(KINDS):
        try:
            return load_target(path, k)
        except TargetError:
            continue
    try:
        squash = load_squash_target(path)
    except TargetError:
        return None
    return [squash.bulb, Target("path", squash.neck_in_frame, str(path))]


def profile_points(path: str | Path) -> np.ndarray:
    """``(r, z)`` points of an axisymmetric target, or of a squash target's bulb."""
    try:
        return load_target(path, "axisymmetric").points
    except TargetError:
        return load_squash_target(path).bulb.points
