# Coarse end-to-end run of the whole workflow (make test): writes to smoke_out/, never results/.
# It checks the wiring of every rule, not the numbers: meshes, grids and optimisers are cut down.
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
mesh_convergence:
  cells:
    - [0.5, 0.18]
  factors: [2.0, 1.0]
ring:
  n_cells: 8
  H_over_L: 0.5
  stiff_delta1_over_L: 0.18
  delta1_over_L: [0.02, 0.18]
  field_for: 0.02
designs:
  jar:
    target: resources/targets/jar.csv
    kind: axisymmetric
    rows: 4
    n_phi: 25
  hook:
    target: resources/targets/hook.csv
    kind: path
    rows: 10
    n_phi: 8
  optimisers:
    methods: [nelder-mead, lbfgsb-multistart]
    seed: 20200716
    nelder_mead_maxiter: 300
    lbfgsb_starts: 1
    lbfgsb_maxiter: 50
    de_maxiter: 5
    de_popsize: 5
    log_every: 100
  resolution:
    design: jar
    n_z: [4, 5]
    n_phi: [25]
    methods: [lbfgsb-multistart]
    lbfgsb_starts: 1
balloons:
  rows: 4
  delta1_over_L: 0.02
removal:
  strip_table:
    H_over_L: [0.5, 1.0]
    delta1_over_L: [0.02, 0.18]
  squash:
    target: resources/targets/squash.csv
    bulb_rows: 4
    neck_rows: 4
    n_phi: 16
  calabash:
    target: resources/targets/calabash.csv
    rows: 5
    n_phi: 16
  supercell:
    cells:
      - [2.0, 0.02]
inflation:
  frames: 3
  movie_size: [160, 120]
products:                 # three designs get their render, inflation and cut files: the rules' wiring, an
  designs: [jar, hook, squash]   # axisymmetric, a path (ring tables) and a removal design (bulb and neck)
column:
  designs: [jar]
  row_ranges: {}
  mesh_factor: 1.0
  top: flat
  reference_cells: false
  load_steps: 2
  mesh_factors: {}

path_check:                 # short ring columns on the smoke mesh (about 40 s in all); every key of config.yaml's named (they merge)
  segments:
    hook: {transition: [0, 2], curl: [2, 3]}
    squash: {neck_transition: [4, 5]}
  bulk: {hook: curl}
  mesh_factor: 1.0
  load_steps: 1
  reference_delta1_over_L: 0.02
  correct: {hook: transition}
  correct_above_mm: 1000.0  # no junction correction (one more solve) in the smoke run

fe_loop:                    # one corrected redesign of the smoke jar (a coarse column solve, about a minute)
  max_iterations: 1
  goal_max_mm: 1.0
  goal_rms_mm: 0.5
  min_improvement: 0.05
  relaxation: 1.0

load:                       # four recorded pressures: the load-path tables' wiring at half the cost of eight
  Pbar_N_per_mm: 0.3056
  path_fractions: [0.25, 0.5, 0.75, 1.0]

two_shape:                  # three rows; P_A inside the smoke's recorded path (1.6 to 6.4 kPa at n_phi = 25)
  rows: 3
  pressure_A_kPa: 2.0

inflation:                  # four small frames per movie: the wiring of the movies, not their look
  frames: 4
  movie_size: [160, 120]
