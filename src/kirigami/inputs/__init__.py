"""Layer 4, what the study reads: the config (``config.py``: the schema's faults in words, ``schema.py``; the
cross-field checks, ``feasibility.py`` for the cells the config names; the typed objects of the sections no
compute layer owns, ``sections.py``), the FE strain tables and their interpolation (``tables.py``) and the target
shapes (``targets.py``: every target-file reader lives here).  Every fault is refused with the config key or
file named.  May import ``kirigami.files``, ``kirigami.geometry`` and ``kirigami.fem``."""
