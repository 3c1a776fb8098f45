"""Layer 6, the inverse design from the strain tables: forward models of Eqs. 1-6 (``forward.py``), the design
problems (``problems.py``), optimisers (``optimisers.py``), a design of a kind with all optimiser runs
(``designs.py``), its record (``summary.py``), the resolution study (``resolution.py``), the removal strategies
(strip rows, the squash and the calabash), the balloons of Fig. 1 and the predicted shapes (pyvista surfaces,
built, not saved).  May import ``files``, ``geometry``, ``fem``, ``inputs`` and ``models``."""
