# Local runs: `snakemake --profile profiles/default` (same as `make study`'s defaults).
cores: 2
rerun-incomplete: true
keep-going: false
printshellcmds: true
show-failed-logs: true
# The scheduler's own CPU is taken from the jobs. With a job-rate limit, Snakemake starts a
# re-evaluation timer on every scheduling pass, so the passes per second grow with the
# number of jobs finished (each pass sizes every input of every ready job). A limit that a
# local run never reaches, over a long timespan, keeps the passes to about one per job;
# common.smk stops the timers left when the run ends, so the long timespan adds no wait.
max-jobs-per-timespan: 1000/60s
# No temporary files to plan around: the greedy selector does what the ILP one would here,
# without building and solving an ILP on every pass.
scheduler: greedy
