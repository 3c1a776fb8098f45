"""The fabrication sheet as DXF (``ezdxf``): millimetres, exact arcs, one layer per operation.

Each closed cut is one closed ``LWPOLYLINE`` whose arcs are its vertices' bulges
(:mod:`kirigami.geometry.arcs`), so a tip is a true semicircle, not chords.  Layers: ``CUT`` (slits,
red), ``REMOVED`` (removed regions, magenta), ``OUTLINE`` (the sheet's outline, blue; cut last),
``LABELS`` (text, black/white: engrave or switch off).  In centre-line mode the slits are ``LINE``
entities on ``CUT``.  ``$INSUNITS = 4`` (mm) and ``$MEASUREMENT = 1`` (metric).
"""

from __future__ import annotations

from pathlib import Path

import ezdxf
from ezdxf.enums import TextEntityAlignment

from kirigami.files import atomic_path
from kirigami.geometry.cut_sheet import CutSheet

LAYERS = {"CUT": 1, "REMOVED": 6, "OUTLINE": 5, "LABELS": 7}  # AutoCAD colour indices
ALIGN = {"left": TextEntityAlignment.MIDDLE_LEFT, "right": TextEntityAlignment.MIDDLE_RIGHT,
         "centre": TextEntityAlignment.MIDDLE_CENTER}


def sheet_document(sheet: CutSheet) -> ezdxf.document.Drawing:
    """The DXF document of ``sheet`` (R2010, mm)."""
    doc = ezdxf.new("R2010", units=ezdxf.units.MM)
    doc.header["$MEASUREMENT"] = 1
    for name, colour in LAYERS.items():
        doc.layers.add(name, color=colour)
    msp = doc.modelspace()

    def ring(r, layer):
        msp.add_lwpolyline([(float(x), float(y), 0.0, 0.0, float(b)) for x, y, b in r], format="xyseb",
                           close=True, dxfattribs={"layer": layer})

    ring(sheet.outline, "OUTLINE")
    for r in sheet.slits:
        ring(r, "CUT")
    for seg in sheet.lines:
        msp.add_line(tuple(map(float, seg[0])), tuple(map(float, seg[1])), dxfattribs={"layer": "CUT"})
    for r in sheet.removed:
        ring(r, "REMOVED")
    for lb in sheet.labels:
        msp.add_text(lb.text, height=lb.height_mm, dxfattribs={"layer": "LABELS"}).set_placement(
            (lb.x, lb.y), align=ALIGN[lb.anchor])
    return doc


def write_dxf(sheet: CutSheet, path: str | Path) -> None:
    """Write ``sheet`` to ``path`` as DXF, atomically."""
    doc = sheet_document(sheet)
    with atomic_path(path) as tmp:
        doc.saveas(tmp)
