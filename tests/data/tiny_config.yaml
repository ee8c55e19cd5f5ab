# A tiny study for the workflow tests: every rule runs, in seconds.
near_far:
  eps: 0.1
# six of the paper's eight learners: the trivial ones, a global and two local learned metrics,
# and both LMNN forms (the unit tests cover covariance_local and kissme_global)
learners: [random, euclidean, direct_global, kissme_local, lmnn_global, lmnn_local]
# the predictors beside the learners: the constant choice and one regression (the others
# run the same code paths; the unit tests cover them and the default config runs them)
predictors: [constant, cost_pairwise]
learner_params:
  random: {random_state: 0}
  euclidean: {}
  kissme_local: {reg: 0.1}
  lmnn_global: {mu: 0.5, margin: 1.0, max_iter: 20}
  lmnn_local: {mu: 0.5, margin: 1.0, max_iter: 20}
  direct_global: {margin: 1.0, max_iter: 20}
  cost_pairwise: {max_iter: 20}
synthetic:
  seeds: [0, 1]
  n_primitives: 4
  dim: 3
  datasets:
    basic: {alpha: 2.0, noise_dims: 0, n_train: 60, n_test: 30, edge_fraction: 1.0}
    noisy: {alpha: 2.0, noise_dims: 2, n_train: 60, n_test: 30, edge_fraction: 1.0}
    edges20: {alpha: 2.0, noise_dims: 2, n_train: 60, n_test: 30, edge_fraction: 0.2}
  tables:
    table1_synthetic: [basic, noisy]
    table2_ablation: [noisy, edges20]
figure1:
  seed: 0
  n_primitives: 3
  alpha: 2.0
  noise_dims: 1
  n_train: 80
  n_test: 50
  grid: 16
  noise_value: 0.5
  learners: [euclidean, lmnn_global]
sweeps:
  eps:
    dataset: noisy
    param: eps
    values: [0.0, 0.2]
    learners: [euclidean, kissme_local]
motion_sweeps:
  adapt_budget: {param: max_rounds, values: [5, 10], n_train: 6, n_test: 4, learners: [euclidean, kissme_local]}
motion:
  seeds: [0]
  domain: planar_arm
  arm:
    link_lengths: [0.25, 0.25, 0.25, 0.25]
    start: [0.7853981633974483, -0.7853981633974483, 0.0, 0.0]
    goal: [2.356194490192345, 0.7853981633974483, 0.0, 0.0]
  problems: {min_obstacles: 1, max_obstacles: 6, box: 1.2, min_radius: 0.05, max_radius: 0.25, grid: 10}
  # distinct paths (the default): the pool of 7 (scaling.sizes) distinct paths needs the
  # first 14 candidates (7 of them repeat the straight start-goal path); 18 leave a margin
  pools: {library: 5, library_candidates: 18, train: 8, test: 10, distinct_paths: true}
  # termination: vertices, the default planning mode (config.yaml), exactly repeatable
  planning: {termination: vertices, time_limit_s: 1.0, n_vertices: 400, simplify: true, shards: 2}
  adapt: {resolution: 0.05, sigma_deg: 5.0, taper: 20, merge_gap: 20, max_rounds: 10, length_cap: 4.0, time_limit_s: null, n_trials: 10, shards: 2}
  edges_per_problem: 3
  report: {n_pairs: 12, budgets: [5, 10], caps: [2.0, 4.0]}
  speedup: {nominal_adapt_s: 0.1, nominal_plan_s: 1.0}
  figure2: {problem: 0}
  baselines:
    nca_global: {max_iter: 10, random_state: 0}
    lightning: {n_candidates: 3, random_state: 0}
    fullscan: {}
  timing_repeats: 1
  topk_max: 3
  scaling: {sizes: [5, 7]}
  online:
    {n_problems: 9, plan_time_s: 0.2, rrtconnect_cap_s: 2.0, baselines: [lightning, fullscan],
     race: {mode: adapt_then_repair, top_k: 2, margin: 1.05}}
# MotionBenchMaker (snakemake mbm; not in the default target): two scenarios, a few problems
mbm:
  scenarios: [bookshelf_thin, cage]
  split: {library: 40, train: 30}
  pools: {library: 3, library_candidates: 5, train: 6, test: 5}
  edges_per_problem: 3
  planning: {planner: rrtconnect, termination: checks, n_checks: 200000, n_vertices: 300, time_limit_s: 10.0, simplify: true, shards: 1}
  adapt: {resolution: 0.03125, sigma_deg: 5.0, taper: 20, merge_gap: 20, max_rounds: 30, length_cap: 4.0, time_limit_s: null, n_trials: 3, shards: 1}
  grid: {shape: [3, 3, 2], low: [-0.8, -0.8, 0.0], high: [0.8, 0.8, 1.2]}
  online: {n_problems: 2, plan_time_s: 0.2, rrtconnect_cap_s: 2.0, cost_cap_s: 0.2, equal_length_planners: [prmstar, bitstar]}
