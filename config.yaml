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
  path_fractions: [0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0]   # of Pbar: the states the cell and ring sweeps record (load-path tables)

mesh:
  order: 2                  # Lagrange order of both fields
  size_slit_mm: 0.15        # element size in and around the slits (2 across b)
  size_panel_mm: 1.5        # element size in the middle of the panels
  size_hinge_mm: 0.05       # element size at the hinges (what convergence hinges on)

mesh_convergence:           # strains against all mesh sizes scaled by a factor (docs/model.md)
  cells:
    - [0.5, 0.02]
    - [2.0, 0.02]
  factors: [2.0, 1.4, 1.0, 0.7, 0.5]

solver:
  linear_solver: auto       # auto (pardiso if installed, else superlu) | pardiso | superlu
  newton_rtol: 1.0e-8       # on the residual norm relative to the load's
  path_rtol: 1.0e-5         # the same, for a load step short of the full load (a way to the next step only)
  newton_max_iter: 25
  load_steps: 1             # initial number of equal load increments (the ramp cuts back on failure)
  min_load_increment: 1.0e-4  # cut-back floor, as a fraction of Pbar
  max_cutbacks: 12
  stall_step: 1.0e-3        # a line-search step shorter than this, ...
  stall_iterations: 3       # ... this many iterations in a row, fails the load step (it crawls to the admissible set's edge; 0: never)
  chord_rtol: 1.0e-3        # below this residual (relative, as newton_rtol) an iteration reuses the step's last factorised tangent (0: never) ...
  chord_contraction: 0.1    # ... while each such chord step shrinks the residual by this factor at least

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
  Jm_sensitivity: [15.0, 18.0, 20.0, 20.5, 21.0, 23.0, 25.0]   # Jm at which eps_phi_e of the example is reported

designs:                    # inverse design (Eqs. 1-6): rules design (one per name below) and jar_resolution
  jar:
    target: resources/targets/jar.csv
    kind: axisymmetric      # Eq. 1: rows (H, delta1) from the cell table
    rows: 10
    n_phi: 25               # R = 47.75 mm, P = Pbar / R = 6.4 kPa
  hook:
    target: resources/targets/hook.csv
    kind: path              # Eq. 4: rings of H/L = ring.H_over_L, one stiff cell each, from the ring table
    rows: 50
    n_phi: 8                # must be ring.n_cells; P = 20 kPa
  optimisers:               # all on the same objective; the kept design is the lowest
    methods: [nelder-mead, lbfgsb-multistart, differential-evolution]
    seed: 20200716
    nelder_mead_maxiter: 20000
    lbfgsb_starts: 4        # the common start + seeded random ones
    lbfgsb_maxiter: 2000
    de_maxiter: 300         # generations
    de_popsize: 10          # population = de_popsize x variables
    log_every: 500          # a progress line every this many iterations
    smoothness_weights: [10, 3, 1, 0.3, 0.1, 0.03]  # axisymmetric: w of f + w sum (dH/L^2 + ddelta1/L^2) over neighbouring rows, tried largest first ([]: off)
    smoothness_tolerance_mm: 0.1  # keep the first w whose plain objective is within this of the unregularised optimum
  resolution:               # jar mismatch over n_z x n_phi (Fig. S12); target scaled with R
    design: jar
    n_z: [4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
    n_phi: [15, 20, 25, 30]
    methods: [lbfgsb-multistart]
    lbfgsb_starts: 3

targets:                    # how a design's target is read (inputs/targets.py TargetSettings; docs/model.md)
  tolerance_mm: 0.05        # Douglas-Peucker tolerance of a dense CSV, a drawing (.svg) or a smoothed target
  exact_up_to_points: 500   # a CSV of at most this many points is used as written (the study's: 57 to 145)
  smooth_mm: 0.0            # Gaussian smoothing width (sigma) of a digitised target's jitter; 0: none

balloons:                   # Fig. 1e-g: 20 x 8 balloons predicted from the tables (rule balloon), no optimisation
  rows: 20                  # rows n_z; cells around and H/L are the ring's (ring.n_cells, ring.H_over_L)
  delta1_over_L: 0.03       # every soft cell; stiff cells take ring.stiff_delta1_over_L
  cases:                    # stiff column of row i: floor(first_column + columns_per_row * i) mod n_phi
    fig1e:
      figure: Fig. 1e       # identical cells: elongates
      stiff: false
    fig1f:
      figure: Fig. 1f       # one stiff column: bends in a plane
      stiff: true
      first_column: 0
      columns_per_row: 0.0
    fig1g:
      figure: Fig. 1g       # stiff cells spread over columns 0..4: bends and twists (non-planar centre line)
      stiff: true
      first_column: 0
      columns_per_row: 0.25

products:                   # what `all` makes for each design besides the design: render, inflation shapes/figure/movie, cut files
  designs: all              # all | [names]: the designs that get them (the others' on demand: snakemake <the file>)

render:                     # pyvista off-screen renders (rule render), one per design with a shape.vtp
  extra_designs: [squash, calabash]  # more designs/<name>/ folders to render besides designs and balloons (e.g. squash)

inflation:                  # every design along its load path (rules inflation_<name>, inflation_figure, inflation_movie)
  frames: 24                # movie frames, evenly spaced in P from 0 (the deflated cylinder) to the design pressure
  figure_fractions: [0.0, 0.25, 0.5, 0.75, 1.0]  # of the design pressure: the shapes in <name>_inflation.png (0 or recorded fractions)
  movie_size: [480, 360]    # pixels of the GIF
  fps: 8                    # frames per second of the GIF

removal:                    # removal strategies (Fig. 4c-d, S15-S16, S19): rules squash, calabash, supercell_*
  strip_rule: paper         # 2 w_e = L/2 - 2 delta1 (paper) | L/2 - 2 delta1 - b (tip_to_tip: stop at the slit tips)
  reach_fraction: 0.9       # rows whose target hoop strain exceeds this x the table's largest eps_phi get strips
  max_removed_per_side: 1   # whole cells removed per side (at +-90 deg from the stiff cell) in a neck row
  constant_w_e_mm: 2.53     # Fig. S16: one strip width for every strip row (the paper's worked example)
  n_phi: 16                 # cells around of the supercell's pressure (R, eps_phi_e of Eq. 8)
  strip_model: eq8          # strip rows' strains in the squash and calabash: eq8 (the paper's) | supercell (tables/strip_strains.csv)
  strip_table:              # grid of the S15b supercell table (rules strip_point, strip_table): covers the designs' strip rows
    H_over_L: [0.5, 0.75, 1.0]
    delta1_over_L: [0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.18]
  squash:
    target: resources/targets/squash.csv
    bulb_rows: 16           # Eq. 1 + strips
    neck_rows: 23           # Eq. 4 (rings of H/L = ring.H_over_L) + removed cells at the tip
    n_phi: 16               # P = Pbar / R = 10 kPa
  calabash:
    target: resources/targets/calabash.csv
    rows: 20                # Eq. 1 + strips
    n_phi: 16
  supercell:                # FE check of Eq. 8 (Fig. S15): cells [H/L, delta1/L], each as intact | cell | pair
    cells:
      - [2.0, 0.03]
      - [1.0, 0.06]

column:                     # FE check of the axisymmetric designs (DESIGN.md section 8): rules column_check, superposition_figure
  designs: [jar, squash, calabash]  # designs checked: axisymmetric ones of designs, or removal.squash (its bulb) / removal.calabash
  row_ranges: {}            # optional name: [first, stop) rows of a design to stack (e.g. squash: [0, 16], its bulb)
  mesh_factor: 2.0          # the column's mesh sizes = this x the cell's (mesh.size_*_mm); 2: rows within 0.2 mm of 1 (docs/model.md section 8)
  top: flat                 # flat: a cap on the top edge, one axial displacement, free to move; free: no condition
  reference_cells: true     # also solve each row as a periodic cell on the column's mesh (superposition without table interpolation)
  load_steps: 2             # the column's first increments (8 reach the same states in 36 % more Newton iterations: docs/model.md section 8)
  mesh_factors: {}          # per design, a mesh_factor replacing the one above (e.g. calabash: 1.5)

fe_loop:                    # FE-true designs (rule fe_loop): correct each checked design's rows by its column FE, redesign
  max_iterations: 3         # column solves after the check's (each one the column's cost)
  goal_max_mm: 1.0          # stop when every FE row (and the top) is within this of the target ...
  goal_rms_mm: 0.5          # ... and their rms within this
  min_improvement: 0.05     # stop when the rms falls by less than 5 %
  relaxation: 1.0           # fraction of each new correction taken
  trial_max_cutbacks: 0     # cut-backs a redesign's column may take before it is given up (the iterate before kept; 0: at its first failed step)
  goals: {squash: [2.0, 1.0], calabash: [2.0, 1.0]}  # per design, [max, rms] (mm) replacing the two goals above

path_check:                 # FE check of the path designs (issue 19): rules path_check_mesh, path_check, path_check_figure
  segments:                 # per design, named rows [first, stop) of its design.csv stacked in one ring column
    hook: {transition: [10, 14], curl: [30, 33]}   # straight rows 10-11 into the curl (row 12 the first ring); a piece of the curl
    squash: {neck_transition: [19, 22]}            # the neck's straight row 19 into its curl (rows 20-21), 16 cells around
  bulk: {hook: curl}        # the ring rows outside every segment take this segment's mean FE-to-table ratio (the whole hook's end)
  mesh_factor: 2.0          # the ring columns' mesh = 2 x the cell's sizes (tables/path_check_mesh.json: the ring's turning 1.4 % off)
  load_steps: 1             # the ramp's first increment (it cuts back on failure)
  reference_delta1_over_L: 0.02  # the ring solved on the check's mesh, its error divided out of the FE values
  correct: {hook: transition}  # the junction redesigned for the turning the ring column adds (one more segment solve) ...
  correct_above_mm: 2.0     # ... when the whole design's end is more than this off its own prediction

two_shape:                  # one balloon, two shapes (issue 17; rules two_shape_*): target_A at pressure_A, target_B at pressure_B
  enabled: true
  name: cylinder_to_barrel
  target_A: resources/targets/two_shape_cylinder.csv   # at 1.6 kPa (Pbar / 4 at n_phi = 25)
  target_B: resources/targets/two_shape_barrel.csv     # at 6.4 kPa (the study's Pbar)
  pressure_A_kPa: 1.6
  pressure_B_kPa: 6.4
  rows: 10
  n_phi: 25

reproduction:               # make reproduce: a recomputed value reproduces the committed one when |a - b| <= atol + rtol |b|
  rtol: 1.0e-6
  atol: 1.0e-9
  design_distance_mm: 0.25  # or a design whose every distance to its target (summary.json, mm) agrees within this:
                            # its optimiser's flat valley moves its variables, not its quality (docs/model.md section 11)

export:                     # fabrication files of every design (rule export; kirigami export): DXF, 1:1 PDF, STL/PLY
  kerf_mm: 0.0              # cutter kerf: each closed cut offset inwards by half of it (0: as drawn)
  seam_overlap_mm: 0.0      # glue flap beyond the seam x = W, with the slits of the band it covers (0: none)
  end_margin_mm: 10.0       # plain strips below and above the cell grid for bonding the caps (no cell changes)
  labels: true              # name, n_phi, R, sheet size, row numbers (layer LABELS / labels)
  stroke_mm: 0.0254         # SVG stroke (hairline = 0.001 in)
  paper: a4                 # PDF pages: a4 | letter (tiled at 1:1)
  bed_mm: null              # [width, height] of the cutter's bed to check against, or null

cell_3d:                    # on-demand 3D check of the sheet model (issue 18; target check_3d, not in all): docs/model.md section 12
  points: [[2.0, 0.03], [0.5, 0.02], [1.0, 0.10]]   # cells [H/L, delta1/L] solved in 3D
  paper: [[2.0, 0.03, 0.428]]   # the paper's eps_phi where it gives one [H/L, delta1/L, eps_phi]
  layers_plastic: 1         # quadratic tet layers through the half plastic t_p/2 (mid-plane symmetry)
  layers_film: 2            # ... through each elastomer film (t_e - t_p)/2
  size_factor: 4.0          # in-plane mesh = this x the cell's mesh sizes (2D at 4: eps_phi within about 5 %)
  bulk_ratio: 1000.0        # the elastomer's K / mu (reached by continuation from start_bulk_ratio at full pressure)
  start_bulk_ratio: 10.0    # the soft K / mu the pressure is ramped with
  load_steps: 4             # the 3D pressure ramp's first increments (the ramp cuts back on failure)
  convergence:              # the convergence points again with one change each:
    layers_film: 4          # film 2 -> 4 layers
    size_factor: 2.8        # in-plane mesh 4 -> 2.8 times the cell's sizes
    fine_size_factor: 2.0   # a second refinement, 2.8 -> 2.0 (compared with the 2.8 run), at fine_points
  convergence_points: [[2.0, 0.03], [0.5, 0.02], [1.0, 0.10]]   # the film runs (default: every point)
  mesh_points: [[2.0, 0.03], [0.5, 0.02], [1.0, 0.10]]   # the in-plane mesh runs (default convergence_points)
  fine_points: [[2.0, 0.03]]   # the finer mesh runs (the headline's eps_z moved by 2.4 % from 4 to 2.8)
  bulk_check: [1.0, 0.10]   # a point [H/L, delta1/L] solved again at 2 K, or null
  k_bounds: [0.01, 1000.0]  # k_factor range searched for the 2D model's match of the 3D hoop strain
