"""The config sections a design reads, as small typed objects built once from the validated config.

* :class:`DesignSpec`: one design request (name, kind, rows x cells) with the above, the load and the
  optimiser settings (:class:`kirigami.design.optimisers.OptimiserSettings`), and how its target is read
  (:class:`kirigami.inputs.targets.TargetSettings`, config section ``targets``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from kirigami.design.optimisers import OptimiserSettings
from kirigami.design.problems import KINDS, DesignError
from kirigami.inputs.sections import Geometry, RingSettings
from kirigami.inputs.targets import TargetSettings


@dataclass(frozen=True)
class DesignSpec:
    """One design request: ``kind`` with ``n_rows x n_phi`` cells, and the config values it reads."""

    name: str
    kind: str
    n_rows: int
    n_phi: int
    geometry: Geometry
    ring: RingSettings
    Pbar_N_per_mm: float
    optimisers: OptimiserSettings
    target: TargetSettings = TargetSettings()

    @classmethod
    def from_config(cls, name: str, kind: str, n_rows: int, n_phi: int, cfg: dict) -> DesignSpec:
        """From the ``geometry``, ``ring``, ``load`` and ``designs.optimisers`` sections of ``cfg``."""
        return cls(name, kind, n_rows, n_phi, Geometry.from_config(cfg["geometry"]),
                   RingSettings.from_config(cfg["ring"]), float(cfg["load"]["Pbar_N_per_mm"]),
                   OptimiserSettings.from_config(cfg.get("designs", {}).get("optimisers", {})),
                   TargetSettings.from_config(cfg.get("targets")))

    @property
    def L(self) -> float:
        return self.geometry.L_mm

    @property
    def R(self) -> float:
        """The deflated radius ``R = n_phi L / 2 pi`` (mm)."""
        return self.n_phi * self.L / (2.0 * math.pi)

    def check(self) -> None:
        """Refuse an impossible request (kind, rows, cells) with a :class:`DesignError` saying which."""
        if self.kind not in KINDS:
            raise DesignError(f"design kind {self.kind!r} is not one of {', '.join(KINDS)}")
        if int(self.n_rows) != self.n_rows or self.n_rows < 1:
            raise DesignError(f"rows = {self.n_rows}: a design needs at least one row (an integer)")
        if int(self.n_phi) != self.n_phi or self.n_phi < 3:
            raise DesignError(f"n_phi = {self.n_phi}: a balloon needs at least 3 cells around (an integer)")
        if self.kind == "path" and self.n_phi != self.ring.n_cells:
            raise DesignError(f"n_phi = {self.n_phi}: a path design bends with the ring table, computed for a ring "
                              f"of ring.n_cells = {self.ring.n_cells} cells; use that n_phi or recompute the ring")
