"""Layer 3, the finite-element machinery, independent of kirigami: assembly of energy terms over regions and
periodic DOF maps (``assembly.py``), hyperelastic materials and interface laws (``materials.py``), Newton's
method with a load ramp (``newton.py``), sparse direct solvers (``linsolve.py``) and VTU output (``vtu.py``).
May import ``kirigami.files`` and ``kirigami.geometry``."""
