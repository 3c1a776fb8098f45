# Kirigami inflatables study: every modelling value lives here (units: mm, N, MPa).
# Validated against workflow/schemas/config.schema.yaml when the workflow loads.
out_dir: results

geometry:
  L_mm: 12.0                # cell width (circumferential)
  delta2_over_L: 0.03       # hinge width at the tips of the vertical slits
  slit_width_mm: 0.3        # b: not given by the paper

plastic:                    # polyester sheet, thickness-integrated neo-Hookean
  thickness_mm: 0.0762
  E_MPa: 4330.0
  nu: 0.4

elastomer:                  # Ecoflex 00-50, incompressible plane-stress Gent membrane
  model: two_field          # two_field (own displacement field) | smeared (sees the macro stretch only)
  thickness_mm: 0.5
  mu_MPa: 0.0405
  Jm: 20.5                  # calibrated from the paper's strip example (rule strip_calibration)

interface:                  # shear of the face layers tying elastomer to plastic
  law: linear               # linear: (k/2)|d|^2 ; gent: -(k s^2/2) ln(1 - |d|^2/s^2)
  k_factor: 1.0             # k = k_factor * 4 mu / t_f, t_f = (t_e - t_p)/2
  slip_limit_mm: 0.2        # s: lock of the gent law (the face-layer thickness scale)

load:
  Pbar_N_per_mm: 0.3056     # Pbar = P R, the same for every design (20 kPa at n_phi = 8)

mesh:
  order: 2                  # Lagrange order of both fields
  size_slit_mm: 0.12        # element size in and around the slits (2-3 across b)
  size_panel_mm: 0.8        # element size in the middle of the panels
  size_hinge_mm: 0.12       # element size at the hinges

solver:
  linear_solver: auto       # auto (pardiso if installed, else superlu) | pardiso | superlu
  newton_rtol: 1.0e-8       # on the residual norm relative to the load's
  newton_max_iter: 25
  load_steps: 8             # initial number of equal load increments
  min_load_increment: 1.0e-4  # cut-back floor, as a fraction of Pbar
  max_cutbacks: 12

cell_grid:
  H_over_L: [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
  delta1_over_L: [0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.18]
  fields_for:               # cells whose deformed field is written as VTU
    - [0.5, 0.02]
    - [2.0, 0.02]
    - [1.0, 0.10]
    - [2.0, 0.18]

k_sensitivity:
  factors: [0.1, 0.3, 1.0, 3.0, 10.0]
  cells:
    - [2.0, 0.03]
    - [0.5, 0.02]
  laws: [linear, gent]

calibration:
  enabled: false            # fit k_factor to the paper's headline point (rule k_calibration)
  H_over_L: 2.0
  delta1_over_L: 0.03
  eps_phi: 0.428
  k_factor_bounds: [0.01, 100.0]

ring:
  n_cells: 8
  H_over_L: 0.5
  stiff_delta1_over_L: 0.18
  delta1_over_L: [0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.18]
  field_for: 0.04           # d whose deformed ring is written as VTU

strip:                      # Gent thin-cylinder inflation of a bare elastomer strip (Eqs. 7-8)
  worked_example:
    P_kPa: 10.0
    r_mm: 30.56
    t_mm: 0.5
    eps_z: 0.054
    eps_phi_e: 3.59
    eps_phi: 0.428
    eps_tot: 1.094
    delta1_over_L: 0.03
