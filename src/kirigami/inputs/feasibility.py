"""Every cell the config names can be cut: the slit conditions, told in the config's own keys.

A cell ``(H/L, delta1/L)`` of the geometry ``(L, delta2/L, b)`` can be cut when each slit is longer
than its width (geometry/sheet.py, ``check_cell``):

    horizontal slit:  L - b - 2 delta1 > b   <=>  delta1 < L/2 - b
    vertical slit:    H - b - 2 delta2 > b   <=>  delta2 < H/2 - b

An infeasible cell is refused with the config key(s) the user wrote (``geometry.slit_width_mm``,
``cell_grid.H_over_L[0]``, ...) and, for each key, the bound that would make the cells feasible with
the other values as written; the bounds of the ``geometry`` keys hold for every cell of the config.
"""

from __future__ import annotations

from dataclasses import dataclass

from kirigami.inputs.schema import ConfigError
from kirigami.inputs.sections import Geometry


@dataclass(frozen=True)
class ConfigCell:
    """A cell the config names: ``H/L``, ``delta1/L``, the keys they were written under, and where it is used."""

    H_over_L: float
    d1_over_L: float
    H_key: str
    d1_key: str
    where: str


def config_cells(cfg: dict) -> list[ConfigCell]:
    """The grid points, the sensitivity, convergence and calibration cells, the rings (soft and stiff)."""
    grid, cal, ring = cfg["cell_grid"], cfg["calibration"], cfg["ring"]
    cells = [ConfigCell(H, d, f"cell_grid.H_over_L[{i}]", f"cell_grid.delta1_over_L[{j}]", "cell_grid point")
             for i, H in enumerate(grid["H_over_L"]) for j, d in enumerate(grid["delta1_over_L"])]
    for section in ("k_sensitivity", "mesh_convergence"):
        cells += [ConfigCell(H, d, f"{section}.cells[{k}][0]", f"{section}.cells[{k}][1]", f"{section} cell")
                  for k, (H, d) in enumerate(cfg[section]["cells"])]
    cells.append(ConfigCell(cal["H_over_L"], cal["delta1_over_L"], "calibration.H_over_L",
                            "calibration.delta1_over_L", "calibration cell"))
    cells += [ConfigCell(ring["H_over_L"], d, "ring.H_over_L", f"ring.delta1_over_L[{k}]", "ring cell")
              for k, d in enumerate(ring["delta1_over_L"])]
    cells.append(ConfigCell(ring["H_over_L"], ring["stiff_delta1_over_L"], "ring.H_over_L",
                            "ring.stiff_delta1_over_L", "stiff ring cell"))
    return cells


def _positive_bound(key: str, op: str, value: float, unit: str = "") -> list[str]:
    """``['key < value unit']``, or nothing when no positive value of ``key`` meets the bound."""
    return [f"{key} {op} {value:.4g}{unit}"] if value > 0 else []


def _horizontal_bounds(g: Geometry, c: ConfigCell) -> list[str]:
    """The bound of the cell's own key for ``delta1 < L/2 - b``: ``delta1/L < 1/2 - b/L``."""
    return _positive_bound(c.d1_key, "<", 0.5 - g.slit_width_mm / g.L_mm)


def _vertical_bounds(g: Geometry, c: ConfigCell) -> list[str]:
    """The bound of the cell's own key for ``delta2 < H/2 - b``: ``H/L > 2 (b/L + delta2/L)``."""
    return [f"{c.H_key} > {2 * (g.slit_width_mm / g.L_mm + g.delta2_over_L):.4g}"]


def slit_fault(g: Geometry, c: ConfigCell) -> tuple[str, list[str]] | None:
    """Why cell ``c`` cannot be cut, leading with the config keys and values involved, and the bound of the
    cell's own key; None if it can be cut."""
    p = g.cell_mm(c.H_over_L, c.d1_over_L)
    lead = f"config field 'geometry.slit_width_mm' = {p['b']:g} mm (with "
    cell = f"the {c.where} (H/L = {c.H_over_L:g}, delta1/L = {c.d1_over_L:g}) cannot be cut"
    if not p["delta1"] < p["L"] / 2 - p["b"]:
        return (lead + f"{c.d1_key} = {c.d1_over_L:g}, geometry.L_mm = {p['L']:g} mm): {cell}: its horizontal "
                f"slit (tip-to-tip L - b - 2 delta1 = {p['L'] - p['b'] - 2 * p['delta1']:.4g} mm) is not longer than "
                f"its width b, needs delta1 = {p['delta1']:.4g} mm < L/2 - b = {p['L'] / 2 - p['b']:.4g} mm"
                ), _horizontal_bounds(g, c)
    if not p["delta2"] < p["H"] / 2 - p["b"]:
        return (lead + f"geometry.delta2_over_L = {g.delta2_over_L:g}, {c.H_key} = {c.H_over_L:g}, "
                f"geometry.L_mm = {p['L']:g} mm): {cell}: its vertical slit (tip-to-tip H - b - 2 delta2 = "
                f"{p['H'] - p['b'] - 2 * p['delta2']:.4g} mm) is not longer than its width b, needs "
                f"H = {p['H']:.4g} mm > 2 (b + delta2) = {2 * (p['b'] + p['delta2']):.4g} mm"), _vertical_bounds(g, c)
    return None


def geometry_bounds(g: Geometry, cells: list[ConfigCell]) -> list[str]:
    """The bounds on ``geometry.slit_width_mm``, ``geometry.delta2_over_L`` and ``geometry.L_mm`` that make
    every cell of ``cells`` feasible (the other values as written)."""
    b, L = g.slit_width_mm, g.L_mm
    b_max = min(min(L * (0.5 - c.d1_over_L), L * (c.H_over_L / 2 - g.delta2_over_L)) for c in cells)
    d2_max = min(c.H_over_L / 2 - b / L for c in cells)
    rooms = [r for c in cells for r in (0.5 - c.d1_over_L, c.H_over_L / 2 - g.delta2_over_L)]
    out = _positive_bound("geometry.slit_width_mm", "<", b_max, " mm") + _positive_bound(
        "geometry.delta2_over_L", "<", d2_max)
    if min(rooms) > 0:
        out += [f"geometry.L_mm > {b / min(rooms):.4g} mm"]
    return out


def check_cells_feasible(cfg: dict) -> None:
    """Refuse the first config cell that cannot be cut, naming the keys and the bound of each."""
    g = Geometry.from_config(cfg["geometry"])
    cells = config_cells(cfg)
    for c in cells:
        fault = slit_fault(g, c)
        if fault is None:
            continue
        reason, bounds = fault
        every = geometry_bounds(g, cells)
        raise ConfigError(f"{reason}; allowed (each with the other values as written): " + ", or ".join(every + bounds)
                          + (" (the geometry bounds make every cell of the config feasible)" if every else ""))
