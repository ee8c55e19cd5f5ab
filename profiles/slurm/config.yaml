# SLURM: `snakemake --profile profiles/slurm` with snakemake-executor-plugin-slurm installed
# (pip install snakemake-executor-plugin-slurm). Set slurm_account / slurm_partition for your
# site below or with --default-resources. Every job is self-contained: it reads its declared
# inputs and writes its declared outputs on the shared file system.
executor: slurm
jobs: 50
latency-wait: 60
rerun-incomplete: true
retries: 1
show-failed-logs: true
default-resources:
  mem_mb: 2000
  runtime: 15            # minutes
  cpus_per_task: 1
  # slurm_account: "my_account"
  # slurm_partition: "short"
set-resources:
  motion_plan_shard:
    runtime: 20          # 1 s PRM* per candidate, about 33 candidates per shard
  motion_costs_shard:
    mem_mb: 3000
    runtime: 30
  motion_adaptation_diagnostics:
    cpus_per_task: 2
    runtime: 20
  fit_learner:
    mem_mb: 4000
  motion_fit_learner:
    mem_mb: 6000         # local metrics at 200 primitives: 200 (100 x 100) matrices + gradients
    runtime: 20
  motion_online_run:
    runtime: 20          # PRM* fallbacks at 1 s each; the PRM* baseline ~100 s
# The many small jobs (one per dataset and learner, tables, figures) run together in a few
# allocations instead of one each: group them and let each group run 8 jobs at a time.
groups:
  synthetic_dataset: synthetic
  near_far_split: synthetic
  fit_learner: synthetic
  synthetic_table: summaries
  synthetic_bar_chart: summaries
  motion_table: summaries
  speedup: summaries
  figure1: summaries
  figure2: summaries
  motion_baselines: summaries
  motion_baselines_table: summaries
  motion_settings_index: summaries
  motion_topk: summaries
  scaling_table: summaries
  scaling_report: summaries
  speedup_report: summaries
  motion_baselines_report: summaries
  motion_topk_report: summaries
  motion_online_table: summaries
  motion_online_report: summaries
  summary: summaries
  motion_adaptation_report: summaries
  sweep_table: summaries
group-components:
  synthetic: 8
  summaries: 8
