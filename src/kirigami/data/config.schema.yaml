$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the kirigami inflatables study. Units: mm, N, MPa (N/mm^2).
  Unknown keys are refused at every level.
type: object
additionalProperties: false
required: [out_dir, geometry, plastic, elastomer, interface, load, mesh, mesh_convergence, solver, cell_grid,
           k_sensitivity, calibration, ring, strip, designs, balloons, render, removal, column, fe_loop]

$defs:
  H_over_L:
    type: number
    minimum: 0.5
    maximum: 2.0
    description: cell height over cell width, H/L (the paper's design range)
  delta1_over_L:
    type: number
    minimum: 0.02
    maximum: 0.18
    description: hinge width at the tips of the horizontal slits over L (the paper's design range)
  cell_point:
    type: array
    description: one cell as [H/L, delta1/L]
    prefixItems:
      - {$ref: "#/$defs/H_over_L"}
      - {$ref: "#/$defs/delta1_over_L"}
    minItems: 2
    maxItems: 2
    items: false

properties:
  out_dir:
    type: string
    minLength: 1
    description: folder every result is written under (results/ for the study, elsewhere for smoke runs)

  geometry:
    type: object
    additionalProperties: false
    required: [L_mm, delta2_over_L, slit_width_mm]
    properties:
      L_mm: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "cell width L in mm (circumferential)"}
      delta2_over_L: {type: number, exclusiveMinimum: 0, maximum: 0.2, description: "hinge width at the tips of the vertical slits over L"}
      slit_width_mm: {type: number, exclusiveMinimum: 0, maximum: 10, description: "slit width b in mm (not given by the paper)"}

  plastic:
    type: object
    additionalProperties: false
    required: [thickness_mm, E_MPa, nu]
    properties:
      thickness_mm: {type: number, exclusiveMinimum: 0, maximum: 10, description: "plastic sheet thickness t_p in mm"}
      E_MPa: {type: number, exclusiveMinimum: 0, maximum: 1000000, description: "Young's modulus of the sheet in MPa"}
      nu: {type: number, minimum: 0, exclusiveMaximum: 0.5, description: "Poisson's ratio of the sheet"}

  elastomer:
    type: object
    additionalProperties: false
    required: [model, thickness_mm, mu_MPa, Jm]
    properties:
      model: {enum: [two_field, smeared], description: "two_field: the coating has its own displacement field; smeared: it sees the cell's macro stretch only"}
      thickness_mm: {type: number, exclusiveMinimum: 0, maximum: 100, description: "elastomer thickness t_e in mm (must exceed the plastic's)"}
      mu_MPa: {type: number, exclusiveMinimum: 0, maximum: 100, description: "Gent shear modulus in MPa"}
      Jm: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "Gent locking parameter J_m"}

  interface:
    type: object
    additionalProperties: false
    required: [law, k_factor, slip_limit_mm]
    properties:
      law: {enum: [linear, gent], description: "interface law between the elastomer and the plastic"}
      k_factor: {type: number, exclusiveMinimum: 0, maximum: 1000000, description: "factor on k = 4 mu / t_f"}
      slip_limit_mm: {type: number, exclusiveMinimum: 0, maximum: 100, description: "slip at which the gent interface law locks, mm"}

  load:
    type: object
    additionalProperties: false
    required: [Pbar_N_per_mm]
    properties:
      Pbar_N_per_mm: {type: number, exclusiveMinimum: 0, maximum: 10, description: "normalised pressure Pbar = P R in N/mm"}
      path_fractions:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        default: [1.0]
        description: "fractions of Pbar at which the cell and ring sweeps record their converged state (the load-path tables; 1 is always one)"

  mesh:
    type: object
    additionalProperties: false
    required: [order, size_slit_mm, size_panel_mm, size_hinge_mm]
    properties:
      order: {enum: [1, 2], description: "Lagrange order of both displacement fields"}
      size_slit_mm: {type: number, minimum: 0.005, maximum: 5, description: "element size in and around the slits, mm"}
      size_panel_mm: {type: number, minimum: 0.005, maximum: 20, description: "element size in the middle of the panels, mm"}
      size_hinge_mm: {type: number, minimum: 0.005, maximum: 5, description: "element size at the hinges, mm"}

  mesh_convergence:
    type: object
    additionalProperties: false
    required: [cells, factors]
    properties:
      cells:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/cell_point"}
        description: cells [H/L, delta1/L] of the mesh-convergence study
      factors:
        type: array
        minItems: 2
        items: {type: number, minimum: 0.1, maximum: 10}
        description: factors on every mesh size (1 = the default mesh)

  solver:
    type: object
    additionalProperties: false
    required: [linear_solver, newton_rtol, newton_max_iter, load_steps, min_load_increment, max_cutbacks]
    properties:
      linear_solver: {enum: [auto, pardiso, superlu], description: "sparse direct solver (auto: pardiso when installed)"}
      newton_rtol: {type: number, exclusiveMinimum: 0, maximum: 0.01, description: "Newton tolerance on the residual norm relative to the load's"}
      path_rtol: {type: number, exclusiveMinimum: 0, maximum: 0.01, default: 1.0e-5, description: "Newton tolerance of a load step short of the full load (the last step uses newton_rtol)"}
      newton_max_iter: {type: integer, minimum: 2, maximum: 500, description: "Newton iterations per load step before a cut-back"}
      load_steps: {type: integer, minimum: 1, maximum: 1000, description: "initial number of equal load increments"}
      min_load_increment: {type: number, exclusiveMinimum: 0, maximum: 1, description: "smallest load increment (fraction of Pbar) before the point is reported failed"}
      max_cutbacks: {type: integer, minimum: 0, maximum: 100, description: "cut-backs allowed over a solve"}
      stall_step: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 1.0e-3, description: "a line-search step shorter than this counts towards a stall"}
      stall_iterations: {type: integer, minimum: 0, maximum: 100, default: 3, description: "iterations in a row with steps below stall_step that fail a load step (0: never)"}
      chord_rtol: {type: number, minimum: 0, maximum: 0.1, default: 1.0e-3, description: "relative residual below which a Newton iteration reuses the load step's last factorised tangent (a chord step; 0: never)"}
      chord_contraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.1, description: "a chord step follows another only if the last shrank the residual by this factor at least"}

  cell_grid:
    type: object
    additionalProperties: false
    required: [H_over_L, delta1_over_L, fields_for]
    properties:
      H_over_L:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/H_over_L"}
        description: H/L values of the sweep, each in [0.5, 2.0]
      delta1_over_L:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/delta1_over_L"}
        description: delta1/L values of the sweep, each in [0.02, 0.18]
      fields_for:
        type: array
        items: {$ref: "#/$defs/cell_point"}
        description: grid cells whose deformed field is written as VTU

  k_sensitivity:
    type: object
    additionalProperties: false
    required: [factors, cells, laws]
    properties:
      factors:
        type: array
        minItems: 2
        items: {type: number, exclusiveMinimum: 0, maximum: 1000000}
        description: factors on k to sweep (at least two decades apart for the study)
      cells:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/cell_point"}
        description: reference cells [H/L, delta1/L]
      laws:
        type: array
        minItems: 1
        items: {enum: [linear, gent]}
        description: interface laws to sweep

  calibration:
    type: object
    additionalProperties: false
    required: [enabled, H_over_L, delta1_over_L, eps_phi, k_factor_bounds]
    properties:
      enabled: {type: boolean, description: "run the k-factor calibration and the fitted database"}
      H_over_L: {$ref: "#/$defs/H_over_L"}
      delta1_over_L: {$ref: "#/$defs/delta1_over_L"}
      eps_phi: {type: number, exclusiveMinimum: 0, maximum: 5, description: "hoop strain the paper reports at that cell"}
      k_factor_bounds:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, exclusiveMinimum: 0, maximum: 1000000}
        description: "[low, high] search interval of the k factor"

  ring:
    type: object
    additionalProperties: false
    required: [n_cells, H_over_L, stiff_delta1_over_L, delta1_over_L, field_for]
    properties:
      n_cells: {type: integer, minimum: 2, maximum: 64, description: "cells around the ring (n_phi)"}
      H_over_L: {$ref: "#/$defs/H_over_L"}
      stiff_delta1_over_L: {$ref: "#/$defs/delta1_over_L"}
      delta1_over_L:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/delta1_over_L"}
        description: delta1/L of the soft cells, one ring solve each
      field_for: {$ref: "#/$defs/delta1_over_L"}

  strip:
    type: object
    additionalProperties: false
    required: [worked_example, Jm_sensitivity]
    properties:
      Jm_sensitivity:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1000}
        description: Gent locking parameters at which the worked example's eps_phi_e is reported (sensitivity to Jm)
      worked_example:
        type: object
        additionalProperties: false
        required: [P_kPa, r_mm, t_mm, eps_z, eps_phi_e, eps_phi, eps_tot, delta1_over_L]
        description: the paper's worked example of the strip model (section 5 of DESIGN.md)
        properties:
          P_kPa: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "pressure, kPa"}
          r_mm: {type: number, exclusiveMinimum: 0, maximum: 10000, description: "initial radius, mm"}
          t_mm: {type: number, exclusiveMinimum: 0, maximum: 100, description: "elastomer thickness, mm"}
          eps_z: {type: number, minimum: -0.5, maximum: 5, description: "axial strain set by the kirigami"}
          eps_phi_e: {type: number, exclusiveMinimum: 0, maximum: 20, description: "hoop strain of the bare strip the paper reports"}
          eps_phi: {type: number, exclusiveMinimum: 0, maximum: 5, description: "hoop strain of the kirigami cell"}
          eps_tot: {type: number, exclusiveMinimum: 0, maximum: 20, description: "hoop strain wanted of the cell with a strip removed"}
          delta1_over_L: {$ref: "#/$defs/delta1_over_L"}

  designs:
    type: object
    additionalProperties: false
    required: [jar, hook, optimisers, resolution]
    description: inverse design (Eqs. 1-6); every key but optimisers and resolution is a design (rule design)
    properties:
      jar: &design
        type: object
        additionalProperties: false
        required: [target, kind, rows, n_phi]
        description: one design, its target and its resolution
        properties:
          target: {type: string, minLength: 1, description: "target CSV (r,z profile or x,z path, mm), relative to the project"}
          kind: {enum: [axisymmetric, path], description: "axisymmetric: Eq. 1 on the cell table; path: Eq. 4 on the ring table"}
          rows: {type: integer, minimum: 1, maximum: 500, description: "kirigami rows n_z"}
          n_phi: {type: integer, minimum: 3, maximum: 500, description: "cells around n_phi (a path design: ring.n_cells)"}
      hook: *design
      optimisers:
        type: object
        additionalProperties: false
        required: [methods, seed, nelder_mead_maxiter, lbfgsb_starts, lbfgsb_maxiter, de_maxiter, de_popsize, log_every]
        description: optimisers run on every design's objective (nelder-mead is the paper's baseline)
        properties:
          methods:
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [nelder-mead, lbfgsb-multistart, differential-evolution]}
            description: optimisers to run and compare
          seed: {type: integer, minimum: 0, description: "seed of the random starts and of differential evolution"}
          nelder_mead_maxiter: {type: integer, minimum: 1, maximum: 10000000, description: "Nelder-Mead iterations"}
          lbfgsb_starts: {type: integer, minimum: 1, maximum: 1000, description: "L-BFGS-B starts (the common start plus random ones)"}
          lbfgsb_maxiter: {type: integer, minimum: 1, maximum: 1000000, description: "L-BFGS-B iterations per start (and of the DE polish)"}
          de_maxiter: {type: integer, minimum: 1, maximum: 1000000, description: "differential-evolution generations"}
          de_popsize: {type: integer, minimum: 2, maximum: 1000, description: "differential-evolution population per variable"}
          log_every: {type: integer, minimum: 1, maximum: 10000000, description: "iterations between progress lines in the log"}
          smoothness_weights:
            type: array
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0, maximum: 1000000}
            description: "weights w (mm per unit^2) of the smoothness term w sum_i (dH/L)^2 + (ddelta1/L)^2 of an axisymmetric design, tried largest first; the first within smoothness_tolerance_mm is kept; [] turns it off"
          smoothness_tolerance_mm: {type: number, minimum: 0, maximum: 1000, description: "how far the regularised design's plain objective (Eq. 1, mm) may exceed the unregularised optimum's"}
      resolution:
        type: object
        additionalProperties: false
        required: [design, n_z, n_phi, methods, lbfgsb_starts]
        description: jar mismatch over a grid of rows x cells around (Fig. S12), target scaled with R
        properties:
          design: {type: string, minLength: 1, description: "the axisymmetric design whose target is used"}
          n_z:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 1, maximum: 500}
            description: numbers of rows
          n_phi:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 3, maximum: 500}
            description: numbers of cells around
          methods:
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [nelder-mead, lbfgsb-multistart, differential-evolution]}
            description: optimisers per grid point (the best is kept)
          lbfgsb_starts: {type: integer, minimum: 1, maximum: 1000, description: "L-BFGS-B starts per grid point"}

  targets:
    type: object
    additionalProperties: false
    description: "how a design's target is read (kirigami.inputs.targets.TargetSettings; optional, these are the defaults): a CSV of more than exact_up_to_points points, an SVG drawing or a smoothed target is simplified by Douglas-Peucker to tolerance_mm, endpoints kept"
    properties:
      tolerance_mm: {type: number, exclusiveMinimum: 0, maximum: 10, description: "largest distance of the points read from the polyline used, mm (kirigami design --target-tolerance)"}
      exact_up_to_points: {type: integer, minimum: 0, maximum: 100000000, description: "a CSV target of at most this many points is used as written (the study's targets: 57 to 135 points)"}
      smooth_mm: {type: number, minimum: 0, maximum: 1000, description: "width (sigma, mm) of a Gaussian smoothing of the target, 0: none (kirigami design --smooth)"}
      scale_mm_per_unit: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1000000, description: "mm per unit of an SVG target; null: from the document's width and viewBox (kirigami design --scale)"}

  balloons:
    type: object
    additionalProperties: false
    required: [rows, delta1_over_L, cases]
    description: Fig. 1e-g balloons predicted from the cell and ring tables (rule balloon); n_phi and H/L are the ring's
    properties:
      rows: {type: integer, minimum: 1, maximum: 500, description: "kirigami rows n_z of every balloon"}
      delta1_over_L: {$ref: "#/$defs/delta1_over_L"}
      cases:
        type: object
        minProperties: 1
        description: one balloon per key (its name, also its designs/<name>/ folder)
        additionalProperties:
          type: object
          additionalProperties: false
          required: [stiff]
          properties:
            figure: {type: string, description: "the paper's figure this balloon reproduces (for captions)"}
            stiff: {type: boolean, description: "false: identical cells (cell table); true: one stiff cell per row (ring table)"}
            first_column: {type: integer, minimum: 0, maximum: 499, description: "stiff column of row 0"}
            columns_per_row: {type: number, minimum: -10, maximum: 10, description: "stiff column advance per row (0: one column, planar bend; otherwise the balloon also twists)"}
            delta1_over_L: {$ref: "#/$defs/delta1_over_L"}

  products:
    type: object
    additionalProperties: false
    description: what the target all makes for each design besides the design itself
    properties:
      designs:
        description: >
          the designs that get their render, inflation shapes, inflation figure and movie and cut files: all, or a
          list of their names (the others' are made on demand, by naming the file)
        oneOf:
          - {const: all}
          - {type: array, minItems: 1, uniqueItems: true, items: {type: string, minLength: 1}}

  render:
    type: object
    additionalProperties: false
    required: [extra_designs]
    description: pyvista off-screen renders (rule render) of every design with a designs/<name>/shape.vtp
    properties:
      extra_designs:
        type: array
        uniqueItems: true
        items: {type: string, minLength: 1}
        description: designs/<name>/ folders to render besides the designs and balloons sections (e.g. squash, calabash)

  inflation:
    type: object
    additionalProperties: false
    required: [frames, figure_fractions, movie_size, fps]
    description: >
      every design along its load path (rules inflation_<name>, inflation_figure, inflation_movie): its shape at each
      recorded pressure of the load-path tables (shape_P<kPa>.vtp), the figure of its shapes and its movie
    properties:
      frames: {type: integer, minimum: 2, maximum: 500, description: "movie frames, evenly spaced in P from 0 (deflated) to the design pressure"}
      figure_fractions:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0, maximum: 1}
        description: "fractions of the design pressure drawn in <name>_inflation.png: 0 (the deflated cylinder) or fractions of load.path_fractions"
      movie_size:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: integer, minimum: 64, maximum: 4096}
        description: "[width, height] of the movie in pixels"
      fps: {type: number, exclusiveMinimum: 0, maximum: 60, description: "frames per second of the GIF"}

  removal:
    type: object
    additionalProperties: false
    required: [strip_rule, reach_fraction, max_removed_per_side, constant_w_e_mm, n_phi, strip_model, strip_table, squash, calabash, supercell]
    description: removal strategies (rules squash, calabash, supercell_point, supercell_table; docs/sections/removal.md)
    properties:
      strip_rule: {enum: [paper, tip_to_tip], description: "strip width per row: 2 w_e = L/2 - 2 delta1 (paper) or that minus the slit width b (tip_to_tip)"}
      reach_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, description: "a row gets strips where its target hoop strain exceeds this fraction of the cell table's largest eps_phi"}
      max_removed_per_side: {type: integer, minimum: 0, maximum: 50, description: "whole cells removed per side (at +-90 deg from the stiff cell) in a neck row; 0: no cells removed"}
      constant_w_e_mm: {type: number, exclusiveMinimum: 0, maximum: 100, description: "the one strip half-width w_e of the constant-w_e design (Fig. S16), mm"}
      n_phi: {type: integer, minimum: 3, maximum: 500, description: "cells around that set R (so P = Pbar / R and eps_phi_e) in the supercell's Eq. 8 estimate"}
      strip_model: {enum: [eq8, supercell], description: "strip rows' strains in the squash and calabash designs: eq8 (Eq. 8 on the cell table, the paper's) or supercell (the S15b supercell FE table, tables/strip_strains.csv)"}
      strip_table:
        type: object
        additionalProperties: false
        required: [H_over_L, delta1_over_L]
        description: grid of the strip table (rules strip_point, strip_table), one S15b supercell FE per point
        properties:
          H_over_L:
            type: array
            minItems: 2
            uniqueItems: true
            items: {$ref: "#/$defs/H_over_L"}
            description: H/L values of the strip table, each in [0.5, 2.0]
          delta1_over_L:
            type: array
            minItems: 2
            uniqueItems: true
            items: {$ref: "#/$defs/delta1_over_L"}
            description: delta1/L values of the strip table, each in [0.02, 0.18]
      optimisers:
        type: object
        description: optional overrides of designs.optimisers for the removal designs (same keys)
      squash:
        type: object
        additionalProperties: false
        required: [target, bulb_rows, neck_rows, n_phi]
        description: the squash, an Eq. 1 bulb below an Eq. 4 neck, then strips and removed cells
        properties:
          target: {type: string, minLength: 1, description: "squash target CSV (part,x,z,r; mm), relative to the project"}
          bulb_rows: {type: integer, minimum: 1, maximum: 500, description: "rows of the bulb"}
          neck_rows: {type: integer, minimum: 1, maximum: 500, description: "rows of the neck (rings of H/L = ring.H_over_L)"}
          n_phi: {type: integer, minimum: 4, maximum: 500, multipleOf: 4, description: "cells around (divisible by 4: removed cells sit at +-90 deg, strips in every second cell)"}
      calabash:
        type: object
        additionalProperties: false
        required: [target, rows, n_phi]
        description: the calabash, Eq. 1 with strips where the radius requires them
        properties:
          target: {type: string, minLength: 1, description: "calabash target CSV (r,z; mm), relative to the project"}
          rows: {type: integer, minimum: 1, maximum: 500, description: "rows n_z"}
          n_phi: {type: integer, minimum: 4, maximum: 500, multipleOf: 2, description: "cells around (even: strips in every second cell)"}
      supercell:
        type: object
        additionalProperties: false
        required: [cells]
        description: FE check of Eq. 8 (Fig. S15); each cell is solved intact, with a strip w_e (S15a) and as a 2-cell supercell with a strip 2 w_e in one cell (S15b)
        properties:
          cells:
            type: array
            minItems: 1
            items: {$ref: "#/$defs/cell_point"}
            description: cells [H/L, delta1/L] to check
  column:
    type: object
    additionalProperties: false
    required: [designs, row_ranges, mesh_factor, top, reference_cells, load_steps]
    description: FE check of the axisymmetric designs, a column of a design's rows (DESIGN.md section 8)
    properties:
      designs:
        type: array
        uniqueItems: true
        items: {type: string, minLength: 1}
        description: axisymmetric designs (keys of designs) whose column is solved; names without a design are skipped
      row_ranges:
        type: object
        description: per design, the rows [first, stop) to stack (default all)
        additionalProperties:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: integer, minimum: 0, maximum: 500}
      mesh_factor: {type: number, exclusiveMinimum: 0.0, maximum: 4.0, description: "the column's mesh sizes over the cell's"}
      top: {enum: [flat, free], description: "flat: a cap glued on the top edge, one axial displacement; free: no condition"}
      reference_cells: {type: boolean, description: "also solve each row as a periodic cell on the column's mesh"}
      load_steps: {type: integer, minimum: 1, maximum: 1000, description: "initial load increments of the column solve (it follows the load path)"}
      mesh_factors:
        type: object
        description: per design, a mesh_factor replacing column.mesh_factor
        additionalProperties: {type: number, exclusiveMinimum: 0.0, maximum: 4.0}
  fe_loop:
    type: object
    additionalProperties: false
    required: [max_iterations, goal_max_mm, goal_rms_mm, min_improvement, relaxation]
    description: the FE-true loop of the column-checked designs (rule fe_loop, docs/model.md section 8)
    properties:
      max_iterations: {type: integer, minimum: 0, maximum: 20, description: "column solves after the check's; 0 keeps the table design"}
      goal_max_mm: {type: number, exclusiveMinimum: 0.0, description: "stop when the FE rows' largest distance to the target is at most this"}
      goal_rms_mm: {type: number, exclusiveMinimum: 0.0, description: "... and their rms at most this"}
      min_improvement: {type: number, minimum: 0.0, maximum: 1.0, description: "stop when the rms falls by less than this fraction"}
      relaxation: {type: number, exclusiveMinimum: 0.0, maximum: 1.0, description: "fraction of each new correction taken (1: the plain fixed point)"}
      trial_max_cutbacks: {type: integer, minimum: 0, maximum: 100, default: 0, description: "cut-backs a redesign's column may take before the loop gives it up and keeps the iterate before"}
      goals:
        type: object
        description: per design, [max, rms] (mm) replacing goal_max_mm and goal_rms_mm
        additionalProperties:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: number, exclusiveMinimum: 0.0}
  path_check:
    type: object
    additionalProperties: false
    required: [segments, mesh_factor]
    description: FE check of the path designs (issue 19), segments of their rows as ring columns against the ring table
    properties:
      segments:
        type: object
        description: per design (a path design of designs, or removal.squash), named segments of rows [first, stop) of its design.csv
        additionalProperties:
          type: object
          minProperties: 1
          additionalProperties:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: integer, minimum: 0, maximum: 500}
      bulk:
        type: object
        description: per design, the segment whose mean FE-to-table ratio the ring rows outside every segment take (the whole design's end)
        additionalProperties: {type: string, minLength: 1}
      mesh_factor: {type: number, minimum: 0.5, maximum: 4.0, description: "the ring columns' mesh sizes over the cell's"}
      load_steps: {type: integer, minimum: 1, maximum: 100, description: "initial load increments of a ring column solve"}
      reference_delta1_over_L: {type: number, minimum: 0.0, maximum: 0.5, description: "the ring (a point of ring.delta1_over_L) solved on the check's mesh: its error scales the FE values"}
      correct:
        type: object
        description: per design, the segment whose junction is corrected (its ring rows redesigned for the turning the FE adds) when the end error is over correct_above_mm
        additionalProperties: {type: string, minLength: 1}
      correct_above_mm: {type: number, minimum: 0.0, maximum: 1000.0, description: "the whole design's end error (mm) above which the junction is corrected"}
  two_shape:
    type: object
    additionalProperties: false
    description: "one balloon, two shapes (rules two_shape_design, two_shape_check, two_shape_figure): the rows whose profile follows target_A at pressure_A_kPa and target_B at pressure_B_kPa, on the load-path tables"
    required: [enabled, name, target_A, target_B, pressure_A_kPa, pressure_B_kPa, rows, n_phi]
    properties:
      enabled: {type: boolean, description: "run the two-shape design in the study"}
      name: {type: string, pattern: "^[A-Za-z0-9_-]+$", description: "folder under designs/ and the figure's name"}
      target_A: {type: string, description: "r,z profile CSV the balloon takes at pressure_A_kPa"}
      target_B: {type: string, description: "r,z profile CSV the balloon takes at pressure_B_kPa"}
      pressure_A_kPa: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "the lower pressure (kPa), inside the recorded load path"}
      pressure_B_kPa: {type: number, exclusiveMinimum: 0, maximum: 1000, description: "the higher pressure (kPa), inside the recorded load path"}
      rows: {type: integer, minimum: 1, maximum: 100, description: "kirigami rows n_z"}
      n_phi: {type: integer, minimum: 3, maximum: 500, description: "cells around (R = n_phi L / 2 pi)"}
  reproduction:
    type: object
    additionalProperties: false
    description: tolerances of the reproduction report of make reproduce (|computed - committed| <= atol + rtol |committed|)
    properties:
      rtol: {type: number, minimum: 0, maximum: 1, description: "relative tolerance"}
      atol: {type: number, minimum: 0, maximum: 1, description: "absolute tolerance"}
      design_distance_mm: {type: number, minimum: 0, maximum: 10, description: "a design whose values differ is reproduced when every distance of its summary to its target agrees within this (mm); 0: values only"}
  export:
    type: object
    additionalProperties: false
    description: >
      fabrication files of every design (rule export; also kirigami export): cut_pattern.dxf, a 1:1 cut_pattern.pdf,
      shape.stl/.ply. The seam flap and end margins lie outside the model's cells and change none of them
    properties:
      kerf_mm: {type: number, minimum: 0, maximum: 1, description: "cutter kerf (mm): each closed cut offset inwards by half of it, the outline outwards; 0 = as drawn"}
      seam_overlap_mm: {type: number, minimum: 0, maximum: 50, description: "width of the glue flap beyond the seam x = W (mm), carrying the slits of the band it covers; 0 = none"}
      end_margin_mm: {type: number, minimum: 0, maximum: 100, description: "plain strip below the bottom row and above the top row, for bonding the caps (mm)"}
      labels: {type: boolean, description: "labels layer: name, n_phi, R, sheet size, row numbers"}
      stroke_mm: {type: number, exclusiveMinimum: 0, maximum: 1, description: "SVG stroke width (mm); 0.0254 = hairline"}
      paper: {enum: [a4, letter], description: "PDF page size (the sheet is tiled at 1:1 onto as many pages as it needs)"}
      bed_mm:
        description: "cutter bed [width, height] (mm) the sheet must fit, or null for no check"
        oneOf:
          - {type: "null"}
          - {type: array, minItems: 2, maxItems: 2, items: {type: number, exclusiveMinimum: 0}}
  cell_3d:
    type: object
    additionalProperties: false
    description: >
      on-demand 3D check of the sheet model (issue 18; snakemake target check_3d, not part of all): a layered
      periodic cell with the elastomer bonded to the plastic and filling the slits, no interface spring
    required: [points, paper, layers_plastic, layers_film, size_factor, bulk_ratio, start_bulk_ratio, load_steps,
               convergence, bulk_check, k_bounds]
    properties:
      points:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/cell_point"}
        description: cells [H/L, delta1/L] solved in 3D
      paper:
        type: array
        description: "the paper's eps_phi where it gives one: [H/L, delta1/L, eps_phi]"
        items:
          type: array
          prefixItems:
            - {$ref: "#/$defs/H_over_L"}
            - {$ref: "#/$defs/delta1_over_L"}
            - {type: number, minimum: 0, maximum: 5}
          minItems: 3
          maxItems: 3
          items: false
      layers_plastic: {type: integer, minimum: 1, maximum: 8, description: "quadratic tet layers through the half plastic t_p/2"}
      layers_film: {type: integer, minimum: 1, maximum: 16, description: "quadratic tet layers through each elastomer film (t_e - t_p)/2"}
      size_factor: {type: number, minimum: 0.25, maximum: 8, description: "in-plane mesh sizes = this x the mesh section's"}
      bulk_ratio: {type: number, minimum: 10, maximum: 1000000, description: "the elastomer's bulk modulus over mu, K / mu"}
      start_bulk_ratio: {type: number, minimum: 1, maximum: 1000000, description: "the K / mu the pressure is ramped with before K is raised to bulk_ratio"}
      load_steps: {type: integer, minimum: 1, maximum: 1000, description: "first increments of the 3D pressure ramp"}
      convergence:
        type: object
        additionalProperties: false
        description: each point solved again with one of these changes (the strains compared with the base run)
        properties:
          layers_film: {type: integer, minimum: 1, maximum: 16}
          size_factor: {type: number, minimum: 0.25, maximum: 8}
          fine_size_factor:
            type: number
            minimum: 0.25
            maximum: 8
            description: a second, finer in-plane mesh (its strains compared with the size_factor run's)
      convergence_points:
        type: array
        items: {$ref: "#/$defs/cell_point"}
        description: the points of the convergence runs (default every point)
      mesh_points:
        type: array
        items: {$ref: "#/$defs/cell_point"}
        description: the points of the in-plane mesh runs (default convergence_points)
      fine_points:
        type: array
        items: {$ref: "#/$defs/cell_point"}
        description: the points of the finer in-plane mesh runs (convergence.fine_size_factor; default none)
      bulk_check:
        description: the point solved again with twice the bulk modulus, or null for none
        oneOf:
          - {type: "null"}
          - {$ref: "#/$defs/cell_point"}
      k_bounds:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, exclusiveMinimum: 0, maximum: 1000000}
        description: k_factor range searched for the 2D model's match of the 3D hoop strain
