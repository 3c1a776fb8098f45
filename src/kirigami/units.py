"""Units of the study: lengths in mm, forces in N, so stresses and pressures in N/mm^2 = MPa."""

KPA = 1.0e-3  # N/mm^2 (MPa) per kPa
