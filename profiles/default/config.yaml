# Workflow profile: Snakemake reads it for every run in this directory (snakemake >= 8; --workflow-profile none
# skips it), and its keys override a --profile's (profiles/slurm).
#
# The job rate limit, at Snakemake's default average (10 jobs a second) but over a 100-s window. With the
# default window of 1 s, Snakemake 9.27 re-runs its job selection one second after every selection, and
# every finished job starts one more such chain, so a long run re-selects hundreds of times a second over
# all ready jobs (stat-ing their inputs). On the whole study that kept the main process at a quarter of a
# core (444 CPU-s in the first 36 minutes of a run from scratch); on the smoke run (tests/smoke.yaml, -c1)
# it halved the main process's CPU (docs/model.md section 10). A window of 100 s makes the chains fire a
# hundred times less often; no run here submits more than 1000 jobs in 100 s, so it never limits one.
max-jobs-per-timespan: 1000/100s
