"""Layer 2, the geometry of the kirigami sheet: cells, sheets, slits and removed regions (``sheet.py``), strips cut
out of a cell row (``strips.py``), the gmsh mesher (``mesh.py``) and the laser-cut file, SVG writer and reader
(``cut_file.py``).  Pure geometry in mm: no material, no load, no FE.  May import ``kirigami.files`` only (and
its own modules)."""
