"""Layer 5, the physical models: the periodic sheet under pressure (``sheet.py``), the unit cell, ring,
supercell and column FE (``cell.py``, ``ring.py``, ``supercell.py``, ``column*.py``), the Gent strip of Eqs. 7-8
(``strip*.py``), the interface-stiffness sensitivity and the mesh convergence.  Functions take typed parameters
and RETURN records (dicts, frames, arrays); they write nothing (no json, csv, figure or vtu).  May import
``files``, ``geometry``, ``fem`` and ``inputs``."""
