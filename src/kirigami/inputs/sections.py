"""Typed parameters of the config sections that several layers read: ``geometry`` and ``ring``.

Each is a frozen dataclass built once, from the validated config, by ``from_config(section)``; the
other sections' objects live beside the code that uses them (``NewtonSettings`` in fem/newton.py,
``MeshSizes`` in geometry/mesh.py, ``Materials`` in models/sheet.py).  Values are kept as written
in the config (an integer stays an integer), so records built from them are unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass, fields


@dataclass(frozen=True)
class Section:
    """A config section as a frozen record: each field is the section's key of the same name."""

    @classmethod
    def from_config(cls, section: dict):
        """The record of ``section`` (its keys named by the fields; other keys are not read)."""
        return cls(**{f.name: section[f.name] for f in fields(cls)})


@dataclass(frozen=True)
class Geometry(Section):
    """The ``geometry`` section: cell width ``L`` (mm), hinge ``delta2 = delta2_over_L L``, slit width ``b`` (mm)."""

    L_mm: float
    delta2_over_L: float
    slit_width_mm: float

    def cell_mm(self, H_over_L: float, d1_over_L: float) -> dict[str, float]:
        """Physical sizes (mm) of the cell ``(H/L, delta1/L)``: ``H = (H/L) L``, ``delta1 = (delta1/L) L``."""
        L = self.L_mm
        return {"L": L, "H": H_over_L * L, "delta1": d1_over_L * L, "delta2": self.delta2_over_L * L,
                "b": self.slit_width_mm}


def cell_params_mm(cfg: dict, H_over_L: float, d1_over_L: float) -> dict[str, float]:
    """Physical sizes (mm) of the cell ``(H/L, delta1/L)`` (:meth:`Geometry.cell_mm` of ``cfg["geometry"]``)."""
    return Geometry.from_config(cfg["geometry"]).cell_mm(H_over_L, d1_over_L)


@dataclass(frozen=True)
class RingSettings(Section):
    """The ``ring`` section: ``n_cells`` around the ring, its rows' ``H/L`` and the stiff cell's ``delta1/L``."""

    n_cells: int
    H_over_L: float
    stiff_delta1_over_L: float
