"""Layer 7, FE checks of the designs: the column solve of a design against its superposition (``column.py``) and
the supercells of strip removal against Eq. 8 (``supercell.py``).  They combine a model (layer 5) with a design
(layer 6) and return the comparison as records.  May import every layer below: ``files`` to ``design``."""
