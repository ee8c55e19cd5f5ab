# primsel study configuration.
# Every parameter a rule uses is read from here (through the rule's params:), so changing
# a value reruns exactly the jobs it affects.  Defaults are the paper's values
# (Poffald, Zhang, Hauser, "Learning problem space metrics for motion primitive selection").
# The schema in workflow/schemas/config.schema.yaml checks this file before any job runs.
# Override with `--configfile my.yaml` (recommended) or `--config key=value`.

# Near/far split of training edges (paper III.D): x is near p_j when
# cost(x, p_j) <= (1 + eps) * best cost of x among its edges.
near_far:
  eps: 0.1

# Which of the eight learners run (any subset, any order).
learners:
  - random
  - euclidean
  - direct_global
  - covariance_local
  - kissme_global
  - kissme_local
  - lmnn_global
  - lmnn_local

# Selectors that predict the adaptation cost instead of learning a metric (not from the
# paper; primsel.selection.cost_predictors), fitted on the same data beside the learners and
# shown apart in every table: constant (the lowest mean training cost, for every problem),
# cost_ridge (ridge regression per primitive), cost_boosted (boosted trees per primitive),
# cost_pairwise (one boosted model over (problem, primitive) pairs). [] leaves them out.
predictors: [constant, cost_ridge, cost_boosted, cost_pairwise]

# Selection time per single query, measured after every fit (beside the losses): the first
# `queries` test problems, each the fastest of `repeats` calls.
selection_timing: {queries: 50, repeats: 3}

# Intervals on every comparison (not from the paper): the motion tables carry a paired
# bootstrap over test problems at this level, seeded; the synthetic tables a paired
# Student-t interval over seeds at the same level.
intervals: {level: 0.9, n_resamples: 2000, seed: 0}

# Hyper-parameters per learner (constructor arguments of primsel.selection.*).
learner_params:
  random:
    random_state: 0         # seed of the random selection
  euclidean: {}
  covariance_local:
    reg: 0.1                # lambda in M^j = (A_j + lambda I)^-1 (paper III.E)
  kissme_global:
    reg: 0.1                # lambda added to both second moments before inversion
  kissme_local:
    reg: 0.1
  lmnn_global:
    mu: 0.5                 # pull/push trade-off of eq. (15)
    margin: 1.0             # unit margin of eq. (12)
    normalize: pairs        # divide eq. (15) by the number of near pairs (same minimiser)
    lr: 0.1                 # first step, relative to ||M0||_F (then adaptive)
    max_iter: 200           # projected-gradient iterations at most
    tol: 1.0e-5             # stop when 10 steps gain less than tol * 10 * initial loss
  lmnn_local:
    mu: 0.5
    margin: 1.0
    normalize: pairs
    lr: 0.1
    max_iter: 150
    tol: 1.0e-5
  direct_global:
    margin: 1.0             # margin of the cost-weighted surrogate of eq. (17)
    reg: 0.0                # Frobenius penalty on M
    lr: 0.1
    max_iter: 200
    tol: 1.0e-5
  # the predictors (not from the paper)
  constant: {}
  cost_ridge:
    alphas: [0.001, 0.01, 0.1, 1.0, 10.0, 100.0, 1000.0]   # penalties RidgeCV chooses from
    min_edges: 5            # fewer training edges: predict the primitive's mean cost
  cost_boosted:             # scikit-learn HistGradientBoostingRegressor per primitive
    max_iter: 100
    learning_rate: 0.1
    max_leaf_nodes: 31
    min_samples_leaf: 20
    l2_regularization: 0.0
    min_edges: 5
    random_state: 0
  cost_pairwise:            # one HistGradientBoostingRegressor over (x, p, |x - p|)
    max_iter: 100
    learning_rate: 0.1
    max_leaf_nodes: 31
    min_samples_leaf: 20
    l2_regularization: 0.0
    random_state: 0

# Synthetic study (paper V.A, Tables I and II).
synthetic:
  # Replicates: every table cell is the mean ± std over these seeds.
  seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
  n_primitives: 10          # k
  dim: 10                   # relevant dimensions before the warp
  # One entry per dataset: warp power alpha (eq. 18), irrelevant U[0,1] dimensions
  # (eq. 19), training/test points, and the fraction of training edges kept.
  datasets:
    basic:     {alpha: 2.0, noise_dims: 0, n_train: 1000, n_test: 100, edge_fraction: 1.0}
    high_warp: {alpha: 5.0, noise_dims: 0, n_train: 1000, n_test: 100, edge_fraction: 1.0}
    noisy:     {alpha: 2.0, noise_dims: 3, n_train: 1000, n_test: 100, edge_fraction: 1.0}
    # Table II ablations, all on Noisy.
    x10:       {alpha: 2.0, noise_dims: 3, n_train: 10000, n_test: 1000, edge_fraction: 1.0}
    baseline:  {alpha: 2.0, noise_dims: 3, n_train: 1000, n_test: 1000, edge_fraction: 1.0}
    div10:     {alpha: 2.0, noise_dims: 3, n_train: 100, n_test: 1000, edge_fraction: 1.0}
    edges20:   {alpha: 2.0, noise_dims: 3, n_train: 1000, n_test: 1000, edge_fraction: 0.2}
    edges5:    {alpha: 2.0, noise_dims: 3, n_train: 1000, n_test: 1000, edge_fraction: 0.05}
  # Which datasets form which table (columns in this order).
  tables:
    table1_synthetic: [basic, high_warp, noisy]
    table2_ablation: [x10, baseline, div10, edges20, edges5]

# Figure 1: a 5-primitive dataset in 2 relevant + 1 irrelevant dimension.
figure1:
  seed: 0
  n_primitives: 5
  alpha: 2.0
  noise_dims: 1
  n_train: 1000
  n_test: 1000
  grid: 200                 # pixels per side of each panel
  noise_value: 0.5          # value of the irrelevant coordinate on the drawn plane
  learners: [euclidean, direct_global, kissme_local, lmnn_global, lmnn_local]

# Ablation sweeps (synthetic study): each varies one parameter of one dataset over a list of
# values; results/sweeps/{sweep}/{param}~{value}/ holds one cell, results/sweeps/{sweep}/ the
# combined table and plot. Parameters: eps, alpha, noise_dims, n_train, n_test,
# edge_fraction, mu, margin, reg, max_iter. Adding a value runs only its cell. Each sweep
# carries the trivial baselines (random, the constant choice, a ridge cost regression).
# Give sweeps in a --configfile (lists given with --config arrive as strings).
sweeps:
  eps:
    dataset: noisy
    param: eps
    values: [0.0, 0.05, 0.1, 0.2, 0.5]
    learners: [random, euclidean, direct_global, covariance_local, kissme_local, lmnn_global, lmnn_local,
               constant, cost_ridge]
  alpha:
    dataset: basic
    param: alpha
    values: [1.0, 2.0, 3.0, 5.0, 8.0]
    learners: [random, euclidean, direct_global, covariance_local, kissme_local, lmnn_global, lmnn_local,
               constant, cost_ridge]
  n_train:
    dataset: noisy
    param: n_train
    values: [100, 300, 1000, 3000]
    learners: [random, euclidean, direct_global, covariance_local, kissme_local, lmnn_global, lmnn_local,
               constant, cost_ridge]
  lmnn_mu:
    dataset: noisy
    param: mu
    values: [0.1, 0.5, 0.9]
    learners: [random, euclidean, lmnn_global, lmnn_local, constant, cost_ridge]

# Sweeps of the motion study's adaptation settings: each value is a motion setting whose
# data are the adaptation costs of the first n_train / n_test problems against the study's
# library (the study's own value is the study's costs there, so they are not computed
# again), then the sweep's learners are fitted; one folder of evaluations per value,
# results/sweeps/{sweep}/{param}~{value}/. Parameters: max_rounds (the budget), sigma_deg,
# taper, merge_gap, length_cap, n_trials, edges_per_problem. (The library size is swept by
# motion.scaling.)
motion_sweeps:
  adapt_budget:
    param: max_rounds
    values: [25, 50, 100]   # below and at the default budget (the paper's is about 200)
    n_train: 200
    n_test: 200
    learners: [random, euclidean, constant, kissme_local, lmnn_local, cost_ridge, cost_pairwise]

# Motion study (paper V.B, Table III, Figure 2, the speedup).
motion:
  seeds: [0]                # replicates (each plans its own library)
  domain: planar_arm        # the robot (primsel.motion.domain): planar_arm, the paper's arm
                            # (parameters under arm), or point_disc (a point among the discs)
  arm:
    link_lengths: [0.25, 0.25, 0.25, 0.25]   # 4-link planar arm, base at the origin
    start: [0.7853981633974483, -0.7853981633974483, 0.0, 0.0]   # (pi/4, -pi/4, 0, 0)
    goal: [2.356194490192345, 0.7853981633974483, 0.0, 0.0]      # (3pi/4, pi/4, 0, 0)
  problems:
    min_obstacles: 1
    max_obstacles: 8
    box: 1.2                # task-space box [-box, box]^2 for obstacle centres and the grid
    min_radius: 0.05
    max_radius: 0.25
    grid: 10                # feature grid: grid x grid vertices (d = 100)
  pools:
    library: 100            # primitives in the library (first solved distinct, in id order)
    library_candidates: 330 # candidates planned: the pool holds the first solved ones, enough
                            # for the largest library of motion.scaling (>= its sizes); about
                            # a third of the candidates leave the straight start-goal motion
                            # free and so all get that one path (skipped as repeats)
    distinct_paths: true    # true: a candidate whose path repeats one already in the pool
                            # (same waypoint count, every joint within 1e-9 rad:
                            # primsel.motion.study.PATH_TOLERANCE) is skipped and counted
                            # (n_duplicates); false: the paper's first solved candidates
    train: 500
    test: 500
  planning:
    termination: vertices   # vertices (default): a fixed roadmap size, exact and repeatable;
                            # time: the paper-literal 1 s PRM* cutoff (time_limit_s), which
                            # depends on the machine and its load
    time_limit_s: 1.0
    n_vertices: 8000        # roadmap size for termination: vertices: the calibrated equivalent
                            # of the paper's 1 s (docs/reading.md; benchmarks/bench_planning.py
                            # measures the vertices PRM* reaches in 1 s on a machine)
    simplify: true          # OMPL vertex reduction + shortcutting, then the certified check
    shards: 4               # parallel planning jobs
  adapt:
    resolution: 0.05        # e, rad per joint between neighbouring configurations
    sigma_deg: 5.0          # perturbation std per joint (paper: 5 degrees)
    taper: 20               # neighbours each side receiving a cosine-tapered displacement
    merge_gap: 20           # colliding ranges closer than this share one displacement
    max_rounds: 100         # deterministic round budget per trial, chosen for the default
                            # run's time bound (docs/motion.md, "The round budget"); the
                            # paper's 0.1 s is about 200 rounds of a straightforward
                            # implementation (the adaptation report calibrates it;
                            # workflow/resources/motion_paper_budget.yaml runs the study so)
    length_cap: 4.0         # a trial whose dense path grows beyond this x its length fails
    time_limit_s: null      # opt-in wall-clock cutoff per trial (paper: 0.1 s); null = off
    n_trials: 100           # trials per (primitive, problem) pair: cost = failure rate
    shards: 8               # parallel cost jobs per split (train, test)
  edges_per_problem: 20     # library primitives paired with each training problem (|D|)
  report:
    n_pairs: 400            # test pairs sampled for the adaptation report
    budgets: [10, 25, 50, 100, 200]
    caps: [1.5, 2.0, 3.0, 4.0, 8.0]
  speedup:
    nominal_adapt_s: 0.1    # the paper's adaptation cutoff
    nominal_plan_s: 1.0     # the paper's planning cutoff
  figure2:
    problem: 0              # library primitive drawn in Figure 2
  # Baselines beside Table III (not from the paper): scikit-learn NCA, Lightning-style
  # retrieval (candidates, fewest invalid states) and the full collision scan.
  baselines:
    nca_global: {max_iter: 50, random_state: 0}
    lightning: {n_candidates: 10, random_state: 0}
    fullscan: {}
  timing_repeats: 3         # repeats of the selection-time measurement
  topk_max: 5               # top-k retrieval: try up to this many primitives in order
  # Library-size scaling (not from the paper): a size-s library is the first s primitives of
  # one planned pool, so no problem is planned twice; each size gets its own training edges
  # (edges_per_problem of its s primitives) and the test costs of its s columns.
  # One motion setting per size (results/motion/settings.md names its folders); the table
  # and figure: results/sweeps/library_size/.
  scaling:
    sizes: [25, 50, 100, 200]
  # The measured online pipeline (not from the paper): on the first n_problems test problems,
  # select -> adapt once (the study's round budget) -> on failure PRM* for plan_time_s; beside
  # it PRM* from scratch (plan_time_s) and RRTConnect to its first solution (rrtconnect_cap_s
  # caps it).  Selectors: the learners above plus these collision-count baselines.
  online:
    n_problems: 100
    plan_time_s: 1.0
    rrtconnect_cap_s: 10.0
    baselines: [lightning, fullscan]
    # Every online comparison (this one, the difficulty levels', the MotionBenchMaker
    # scenarios') also races the library against RRTConnect from scratch on two threads, as
    # Lightning does (docs/online.md, "The race"): the library side tries the selector's
    # top_k primitives in order, each adapted by the paper's rounds and, where that fails,
    # its invalid stretches replanned with RRTConnect (mode: adapt, repair or
    # adapt_then_repair); the first certified path wins. A race beats RRTConnect alone at
    # the margin when the whole interval of its speedup lies above margin.
    race: {mode: adapt_then_repair, top_k: 3, margin: 1.05}

# Difficulty study (not from the paper): `snakemake --cores 2 difficulty`, apart from the
# default run. Each level is one planar arm (n links, the rule of Arm.with_links: reach 1,
# the paper's start and goal at n = 4) among its own obstacle distribution; add a level by
# adding an entry. Per level: a library of `pools.library` distinct primitives planned as
# motion.planning says, training problems x motion.edges_per_problem edges, every test
# problem against every primitive at the study's round budget (motion.adapt), n_trials
# trials per pair, the learners and predictors above with the Table III baselines.
# Results: each level is a motion setting (results/motion/settings.md names its folders),
# its online comparison in results/difficulty/{level}/seed{seed}/ (the study's first
# seed), the combined results/difficulty/table.csv.
difficulty:
  levels:
    # main_study: true makes a level the main study itself (its first seed's library, costs,
    # learners and Table III baselines, at motion.pools and motion.adapt.n_trials): only its
    # online comparison runs. library_candidates: a level's own count of candidates planned
    # (default: pools'). The long arms' straight path is almost never free (few repeated
    # paths) and PRM* solves most of their candidates, so they need fewer.
    paper:   {n_links: 4,  min_obstacles: 1,  max_obstacles: 8,  clutter: 0.0, main_study: true}
    links7:  {n_links: 7,  min_obstacles: 4,  max_obstacles: 12, clutter: 0.0, library_candidates: 130}
    links10: {n_links: 10, min_obstacles: 12, max_obstacles: 20, clutter: 0.5, library_candidates: 150}
  pools: {library: 100, library_candidates: 240, train: 200, test: 200}
  n_trials: 20              # trials per pair (the main study: 100): rates in steps of 0.05
  online:                   # on the first n_problems test problems: the best learned metric,
                            # the best cost predictor and the full scan, each select -> adapt
                            # once -> fallback (PRM* for plan_time_s; RRTConnect capped), and
                            # the planners from scratch (docs/difficulty.md)
    n_problems: 40
    plan_time_s: 1.0
    rrtconnect_cap_s: 5.0
    cost_cap_s: 5.0         # a planner run to the learned pipeline's path length, at most this long
    equal_length_planners: [prmstar, bitstar]   # the asymptotically optimal planners so run
                                                # (the ompl wheel has no AIT*)

# MotionBenchMaker's Franka Panda problems (not from the paper; docs/motionbenchmaker.md):
# `snakemake --cores 2 mbm`, nothing of it in the default target. Each scenario is a motion
# setting ``mbm/{scenario}`` of the panda_mbm domain (the study's first seed), built by the
# motion study's rules: its problems come from the scenario's split (library candidates,
# training problems, the rest for testing; invalid problems left out), and a problem selects
# within its own scenario's library.
mbm:
  scenarios: [table_pick, table_under_pick, box, bookshelf_small, bookshelf_tall, bookshelf_thin, cage]
  split: {library: 40, train: 30}           # parts of each scenario's valid problems
  pools: {library: 12, library_candidates: 24, train: 30, test: 29}
  edges_per_problem: 6
  planning:                 # on the exact check and the certified motion check; RRTConnect
    planner: rrtconnect     # to its first solution, then shortcut (docs/motionbenchmaker.md,
    termination: checks     # "Planning the library": why not PRM*); capped by its motion
    n_checks: 200000        # checks, not by time, so the library is the same on any load
    time_limit_s: 10.0      # unused by termination checks
    n_vertices: 1500        # unused by rrtconnect
    simplify: true
    shards: 4
  adapt:                    # the paper's rounds; e = 1/32 rad is VAMP's motion resolution
    resolution: 0.03125
    sigma_deg: 5.0
    taper: 20
    merge_gap: 20
    max_rounds: 100
    length_cap: 4.0
    time_limit_s: null
    n_trials: 10
    shards: 4
  grid: {shape: [5, 5, 4], low: [-0.8, -0.8, 0.0], high: [0.8, 0.8, 1.2]}
  online:                   # per scenario, on its first n_problems test problems: as the
    n_problems: 20          # difficulty study's (docs/difficulty.md), the best learned metric
    plan_time_s: 1.0        # and the best cost predictor, select -> adapt once -> fallback,
    rrtconnect_cap_s: 10.0  # and the planners from scratch
    cost_cap_s: 3.0
    equal_length_planners: [prmstar, bitstar]
