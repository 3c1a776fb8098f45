"""The notebook API: ``kirigami.design_balloon(target, ...)`` designs a balloon and returns it as one object.

::

    import kirigami as kg
    b = kg.design_balloon("my_profile.csv")          # kind, rows and cells around chosen for you
    b.table                                           # one line per row: H, delta1, the strains, r, z
    b.shape                                           # the predicted inflated surface (pyvista.PolyData)
    b.write_cut_file("sheet.svg")                     # the laser-cut sheet (svg; dxf and pdf: kirigami export)
    b.save("my_design")                               # every file of ``kirigami design``
    b                                                 # in a notebook: the design figure (target vs prediction)

It makes the same request as the ``kirigami design`` command (:func:`kirigami.pipeline.request.resolve_request`:
the shipped tables and config when the user gives none) and runs the same design code, in memory.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd
import pyvista as pv

from kirigami.design.designs import Design, build_design
from kirigami.design.summary import summary
from kirigami.geometry.cut_file import write_svg
from kirigami.plots.design import plot_design
from kirigami.pipeline.design import design_shape, save_polydata
from kirigami.pipeline.request import DesignRequest, resolve_request, save_design


@dataclass
class BalloonDesign:
    """A designed balloon: the request it answers, the design, and what a user looks at or cuts."""

    request: DesignRequest
    design: Design
    record: dict            # what summary.json holds

    @property
    def table(self) -> pd.DataFrame:
        """The rows (row 0 at the base), as ``design.csv``."""
        return self.design.rows()

    @property
    def shape(self) -> pv.PolyData:
        """The predicted inflated shape: a surface of revolution, or the tube of a path."""
        return design_shape(self.design)

    @property
    def objective_mm(self) -> float:
        """The kept design's objective (Eq. 1 or 4), mm."""
        return self.design.objective

    def sheet(self):
        """The flat kirigami sheet (:class:`~kirigami.geometry.sheet.Sheet`) the cut file draws."""
        spec = self.request.spec
        return self.design.sheet(spec.geometry, spec.ring.stiff_delta1_over_L)

    def write_cut_file(self, path: str | Path) -> int:
        """The cut file (SVG) at ``path``; the number of slits.  DXF and PDF: ``kirigami export`` of a saved folder."""
        return write_svg(self.sheet(), path, title=f"kirigami sheet of design {self.request.name}")

    def write_shape(self, path: str | Path) -> None:
        """The predicted shape as VTP, STL or PLY (by the suffix of ``path``; STL and PLY triangulated)."""
        shape = self.shape
        save_polydata(shape if Path(path).suffix.lower() == ".vtp" else shape.triangulate(), path)

    def save(self, folder: str | Path) -> Path:
        """Every file ``kirigami design`` writes (``design.csv``, ``summary.json``, ``cut_pattern.svg``,
        ``shape.vtp``, the figure), into ``folder`` atomically; the folder."""
        save_design(self.request, self.design, Path(folder))
        return Path(folder)

    def figure(self):
        """The design figure: target against prediction, and the rows (a matplotlib Figure)."""
        return plot_design(self.request.name, self.table, self.record, self.request.loaded.target)

    def _figure_bytes(self, fmt: str) -> bytes:
        fig = self.figure()
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, dpi=110 if fmt == "png" else None)
        plt.close(fig)
        return buf.getvalue()

    def _repr_png_(self) -> bytes:
        return self._figure_bytes("png")

    def _repr_svg_(self) -> str:
        return self._figure_bytes("svg").decode()

    def __repr__(self) -> str:
        r = self.request
        return (f"BalloonDesign({r.name!r}, {r.kind}, {r.rows} rows x {r.n_phi} cells, objective "
                f"{self.objective_mm:.4g} mm)")


def design_balloon(target: str | Path, kind: str | None = None, rows: int | None = None, n_phi: int | None = None,
                   **options) -> BalloonDesign:
    """Design a balloon for ``target`` (a CSV profile or path, or an SVG drawing).  ``options``: those of
    :func:`~kirigami.pipeline.request.resolve_request` (``config``, ``cell_table``, ``ring_table``, ``name``,
    ``methods``, ``target_tolerance``, ``smooth``, ``scale``; ``pressure_kPa``: design at that pressure).
    Raises the same errors, with the same messages, as ``kirigami design``; the choices made for the user
    are in ``.request.notes``."""
    request = resolve_request(target, kind=kind, rows=rows, n_phi=n_phi, **options)
    t = request.loaded
    design = build_design(request.spec, t.target, t.cells, t.ring)
    return BalloonDesign(request, design, summary(design, request.spec, t.target, t.tables))
