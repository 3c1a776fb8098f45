# SLURM profile: snakemake --profile profiles/slurm   (snakemake >= 9, snakemake-executor-plugin-slurm 2.x)
# Per-rule threads, mem_mb and runtime (minutes) are in workflow/rules/*.smk, set from the benchmarks
# (results/benchmarks/**/*.tsv: max_rss, s) with headroom; default-resources covers the rest.
# Site settings: uncomment slurm_partition / slurm_account below, or pass them with
#   --default-resources slurm_partition=<p> slurm_account=<a>
executor: slurm
jobs: 100                      # SLURM jobs in flight at once
latency-wait: 60               # seconds to wait for files on a shared file system
retries: 1                     # resubmit a failed job once (a node failure, a timeout)
rerun-incomplete: true
keep-going: true               # one failed sweep point does not stop the others
printshellcmds: true
max-jobs-per-timespan: 10/1s   # be kind to the scheduler
default-resources:
  mem_mb: 1000
  runtime: 15
  cpus_per_task: 1
  # slurm_partition: "standard"
  # slurm_account: "myproject"
# A SLURM job holds two Snakemake processes besides the rule's own: the job's (the batch step, 0.38 GB)
# and the step's that runs the rule (0.37 GB), both measured with sstat on the one-node Slurm of
# tests/test_slurm.py.  The rules' mem_mb (workflow/rules/*.smk) size the rule's work (its benchmark
# max_rss); a SLURM job needs that plus the two, so the jobs below, whose rule's mem_mb is under
# 1.25 x the rule's largest max_rss (results/benchmarks) + 900 MB, ask for that and at least 150 MB more
# (a rule's max_rss moves by tens of MB from run to run) instead
# (tests/test_profile.py checks the rule); the rest keep their rule's mem_mb.
set-resources:
  cell_point: {mem_mb: 1900}
  cell_field: {mem_mb: 1900}
  cell_table: {mem_mb: 1300}
  fig2a: {mem_mb: 1400}
  geometry_figure: {mem_mb: 1500}
  design_summary: {mem_mb: 1200}
  superposition_figure: {mem_mb: 1400}
  path_check_figure: {mem_mb: 1400}
  design: {mem_mb: 1500}
  design_figure: {mem_mb: 1400}
  jar_resolution: {mem_mb: 1400}
  jar_resolution_figure: {mem_mb: 1400}
  export: {mem_mb: 1400}
  squash: {mem_mb: 1400}
  squash_figure: {mem_mb: 1500}
  calabash: {mem_mb: 1400}
  calabash_figure: {mem_mb: 1500}
  supercell_point: {mem_mb: 2100}
  supercell_table: {mem_mb: 1300}
  strip_point: {mem_mb: 2200}
  strip_table: {mem_mb: 1300}
  supercell_figure: {mem_mb: 1400}
  balloon: {mem_mb: 1600}
  fig1_balloons: {mem_mb: 1600}
  render: {mem_mb: 2100}
  provenance: {mem_mb: 1500}
  ring_table: {mem_mb: 1300}
  fig3b_ring: {mem_mb: 1400}
  k_sensitivity_point: {mem_mb: 1800}
  k_sensitivity: {mem_mb: 1300}
  k_sensitivity_figure: {mem_mb: 1400}
  cell_table_fitted: {mem_mb: 1200}
  fig2a_fitted: {mem_mb: 1200}
  strip_calibration: {mem_mb: 1200}
  strip_gent: {mem_mb: 1400}
  two_shape_design: {mem_mb: 1500}
  two_shape_figure: {mem_mb: 1500}
  inflation_figure: {mem_mb: 1600}
  inflation_movie: {mem_mb: 1700}
# the cell sweep's jobs take 10-30 s each: submit them eight to a SLURM job
groups:
  - cell_point=cell_sweep
  - cell_point_fitted=cell_sweep
  - k_sensitivity_point=cell_sweep
group-components:
  - cell_sweep=8
slurm-logdir: .snakemake/slurm_logs
slurm-keep-successful-logs: false
