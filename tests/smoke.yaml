# Coarse end-to-end run of the whole workflow (make test): writes to smoke_out/, never results/.
out_dir: smoke_out
mesh:
  order: 2
  size_slit_mm: 0.3
  size_panel_mm: 2.0
  size_hinge_mm: 0.3
cell_grid:
  H_over_L: [0.5, 2.0]
  delta1_over_L: [0.02, 0.18]
  fields_for:
    - [0.5, 0.02]
k_sensitivity:
  factors: [0.1, 10.0]
  cells:
    - [0.5, 0.02]
  laws: [linear]
ring:
  n_cells: 8
  H_over_L: 0.5
  stiff_delta1_over_L: 0.18
  delta1_over_L: [0.04, 0.18]
  field_for: 0.04
mesh_convergence:
  cells:
    - [0.5, 0.18]
  factors: [2.0, 1.0]
