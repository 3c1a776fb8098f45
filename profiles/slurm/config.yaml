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
# the cell sweep's jobs take 10-30 s each: submit them eight to a SLURM job
groups:
  - cell_mesh=cell_sweep
  - cell_point=cell_sweep
  - cell_point_fitted=cell_sweep
  - k_sensitivity_point=cell_sweep
group-components:
  - cell_sweep=8
slurm-logdir: .snakemake/slurm_logs
slurm-keep-successful-logs: false
