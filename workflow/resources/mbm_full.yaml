# The MotionBenchMaker study at the size of the split (docs/motionbenchmaker.md, "The study"):
#   snakemake --cores 2 --configfile workflow/resources/mbm_full.yaml mbm
# Every library candidate planned and kept when solved and distinct (40), every training
# and test problem used, 100 trials per pair as in the paper, and the online comparison on
# every test problem. Far beyond the 45 minutes of the default mbm section on 2 cores.
mbm:
  pools: {library: 36, library_candidates: 40, train: 30, test: 29}
  edges_per_problem: 12
  adapt: {n_trials: 100, shards: 8}
  online: {n_problems: 29}
