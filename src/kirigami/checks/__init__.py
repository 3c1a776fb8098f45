"""FE checks of the designs: the column and supercell solves held against superposition and Eq. 8."""
