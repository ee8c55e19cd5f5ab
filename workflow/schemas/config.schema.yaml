$schema: "https://json-schema.org/draft/2020-12/schema"
description: primsel study configuration (config.yaml)
type: object
# Unknown keys are rejected at every level (primsel.config_checks.unknown_keys names them).
additionalProperties: false
$defs:
  learner_name:
    type: string
    enum: [random, euclidean, direct_global, covariance_local, kissme_global, kissme_local, lmnn_global, lmnn_local]
  predictor_name:
    type: string
    enum: [constant, cost_ridge, cost_boosted, cost_pairwise]
  selector_name:
    description: "a paper learner or a predictor"
    type: string
    enum: [random, euclidean, direct_global, covariance_local, kissme_global, kissme_local, lmnn_global, lmnn_local, constant, cost_ridge, cost_boosted, cost_pairwise]
  positive_int:
    type: integer
    minimum: 1
  dataset:
    type: object
    additionalProperties: false
    required: [alpha, noise_dims, n_train, n_test, edge_fraction]
    properties:
      alpha: {type: number, exclusiveMinimum: 0, description: "warp power of eq. (18)"}
      noise_dims: {type: integer, minimum: 0, description: "irrelevant U[0,1] dimensions"}
      n_train: {$ref: "#/$defs/positive_int"}
      n_test: {$ref: "#/$defs/positive_int"}
      edge_fraction: {type: number, exclusiveMinimum: 0, maximum: 1}
properties:
  near_far:
    type: object
    additionalProperties: false
    required: [eps]
    properties:
      eps: {type: number, minimum: 0, description: "tolerance of the near/far split"}
  learners:
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/learner_name"}
  predictors:
    description: "selectors that predict the cost (not from the paper), fitted beside the learners"
    type: array
    uniqueItems: true
    items: {$ref: "#/$defs/predictor_name"}
    default: [constant, cost_ridge, cost_boosted, cost_pairwise]
  selection_timing:
    type: object
    additionalProperties: false
    default: {queries: 50, repeats: 3}
    properties:
      queries: {$ref: "#/$defs/positive_int", default: 50}
      repeats: {$ref: "#/$defs/positive_int", default: 3}
  intervals:
    type: object
    additionalProperties: false
    default: {level: 0.9, n_resamples: 2000, seed: 0}
    properties:
      level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.9}
      n_resamples: {type: integer, minimum: 100, default: 2000}
      seed: {type: integer, minimum: 0, default: 0}
  learner_params:
    type: object
    propertyNames: {$ref: "#/$defs/selector_name"}
    additionalProperties: {type: object}
  synthetic:
    type: object
    additionalProperties: false
    required: [seeds, n_primitives, dim, datasets, tables]
    properties:
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
        description: replicate seeds, a list of non-negative integers
      n_primitives: {$ref: "#/$defs/positive_int"}
      dim: {$ref: "#/$defs/positive_int"}
      datasets:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties: {$ref: "#/$defs/dataset"}
      tables:
        type: object
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties:
          type: array
          minItems: 1
          items: {type: string}
  figure1:
    type: object
    additionalProperties: false
    required: [seed, n_primitives, alpha, noise_dims, n_train, n_test, grid, noise_value, learners]
    properties:
      seed: {type: integer, minimum: 0}
      n_primitives: {type: integer, minimum: 2}
      alpha: {type: number, exclusiveMinimum: 0}
      noise_dims: {type: integer, minimum: 0}
      n_train: {$ref: "#/$defs/positive_int"}
      n_test: {$ref: "#/$defs/positive_int"}
      grid: {type: integer, minimum: 4}
      noise_value: {type: number}
      learners:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/learner_name"}
  sweeps:
    type: object
    propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [dataset, param, values, learners]
      properties:
        dataset: {type: string}
        param:
          type: string
          enum: [eps, alpha, noise_dims, n_train, n_test, edge_fraction, mu, margin, reg, max_iter]
        values:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: number}
          description: "numbers (use --configfile: lists given with --config arrive as strings)"
        learners:
          type: array
          minItems: 1
          items: {$ref: "#/$defs/selector_name"}
  motion_sweeps:
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      required: [param, values, n_train, n_test, learners]
      properties:
        param:
          type: string
          enum: [max_rounds, sigma_deg, taper, merge_gap, length_cap, n_trials, edges_per_problem]
        values:
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: number, minimum: 0}
          description: "numbers (use --configfile: lists given with --config arrive as strings)"
        n_train: {$ref: "#/$defs/positive_int"}
        n_test: {$ref: "#/$defs/positive_int"}
        learners:
          type: array
          minItems: 1
          items: {$ref: "#/$defs/selector_name"}
  mbm:
    type: object
    additionalProperties: false
    required: [scenarios, split, pools, edges_per_problem, planning, adapt, grid, online]
    description: "MotionBenchMaker's Franka Panda problems (not from the paper): snakemake mbm"
    properties:
      scenarios:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [table_pick, table_under_pick, box, bookshelf_small, bookshelf_tall, bookshelf_thin, cage]}
      split:
        type: object
        additionalProperties: false
        required: [library, train]
        description: "sizes of the first two parts of each scenario's valid problems (library candidates, training problems); the test part has the rest"
        properties:
          library: {type: integer, minimum: 2}
          train: {$ref: "#/$defs/positive_int"}
      pools: {$ref: "#/properties/motion/properties/pools"}
      edges_per_problem: {$ref: "#/$defs/positive_int"}
      planning: {$ref: "#/properties/motion/properties/planning"}
      adapt: {$ref: "#/properties/motion/properties/adapt"}
      online: {$ref: "#/properties/difficulty/properties/online"}
      grid:
        type: object
        additionalProperties: false
        required: [shape, low, high]
        description: "the feature grid: vertices per axis and the box they span (m, about the robot's base)"
        properties:
          shape: {type: array, minItems: 3, maxItems: 3, items: {type: integer, minimum: 2}}
          low: {type: array, minItems: 3, maxItems: 3, items: {type: number}}
          high: {type: array, minItems: 3, maxItems: 3, items: {type: number}}
  difficulty:
    type: object
    additionalProperties: false
    required: [levels, pools, n_trials, online]
    description: "the difficulty study (not from the paper): snakemake difficulty"
    properties:
      levels:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [n_links, min_obstacles, max_obstacles]
          properties:
            n_links: {type: integer, minimum: 2}
            min_obstacles: {type: integer, minimum: 0}
            max_obstacles: {type: integer, minimum: 0}
            min_radius: {type: number, exclusiveMinimum: 0}
            max_radius: {type: number, exclusiveMinimum: 0}
            clutter: {type: number, minimum: 0, maximum: 1}
            library_candidates: {type: integer, minimum: 2, description: "optional: the level's own count of candidates planned (default difficulty.pools.library_candidates)"}
            main_study: {type: boolean, description: "optional: the level is the main study itself (its first seed's library, costs, learners and baselines at motion.pools and motion.adapt.n_trials); only its online comparison runs; its arm and obstacles must be the main study's"}
      pools:
        type: object
        additionalProperties: false
        required: [library, library_candidates, train, test]
        properties:
          library: {type: integer, minimum: 2}
          library_candidates: {type: integer, minimum: 2}
          train: {$ref: "#/$defs/positive_int"}
          test: {$ref: "#/$defs/positive_int"}
      n_trials: {$ref: "#/$defs/positive_int"}
      online:
        type: object
        additionalProperties: false
        required: [n_problems, plan_time_s, rrtconnect_cap_s, cost_cap_s, equal_length_planners]
        properties:
          n_problems: {$ref: "#/$defs/positive_int"}
          plan_time_s: {type: number, exclusiveMinimum: 0}
          rrtconnect_cap_s: {type: number, exclusiveMinimum: 0}
          cost_cap_s: {type: number, exclusiveMinimum: 0}
          equal_length_planners:
            type: array
            minItems: 1
            uniqueItems: true
            items: {enum: [prmstar, bitstar, aitstar]}
            description: "asymptotically optimal planners run to the learned pipeline's path length; prmstar must be among them (the picture's line)"
  motion:
    type: object
    additionalProperties: false
    required: [seeds, arm, problems, pools, planning, adapt, edges_per_problem, report, speedup, figure2, baselines, timing_repeats, topk_max, scaling, online]
    properties:
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
      domain:
        type: string
        enum: [planar_arm, point_disc]
        default: planar_arm
        description: "the robot (primsel.motion.domain): planar_arm (parameters under arm) or point_disc (under point_disc)"
      point_disc:
        type: object
        additionalProperties: false
        description: "the point robot of motion.domain point_disc (every key optional)"
        properties:
          start: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
          goal: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
          half_width: {type: number, exclusiveMinimum: 0}
          sigma: {type: number, minimum: 0}
          taper: {type: integer, minimum: 0}
      arm:
        type: object
        additionalProperties: false
        description: "either n_links (the n-link rule of primsel.motion.arm.Arm.with_links) or link_lengths, start and goal (one number per link each)"
        oneOf:
          - required: [n_links]
            not: {anyOf: [{required: [link_lengths]}, {required: [start]}, {required: [goal]}]}
          - required: [link_lengths, start, goal]
            not: {required: [n_links]}
        properties:
          n_links: {type: integer, minimum: 2, description: "links of reach 1/n each, start (pi/4, -pi/4, 0, ...), goal (3pi/4, pi/4, 0, ...); 4 is the paper's arm"}
          link_lengths:
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0}
          start: {type: array, minItems: 2, items: {type: number, minimum: -3.141592653589793, maximum: 3.141592653589793}}
          goal: {type: array, minItems: 2, items: {type: number, minimum: -3.141592653589793, maximum: 3.141592653589793}}
      problems:
        type: object
        additionalProperties: false
        required: [min_obstacles, max_obstacles, box, min_radius, max_radius, grid]
        properties:
          min_obstacles: {type: integer, minimum: 0}
          max_obstacles: {type: integer, minimum: 0}
          box: {type: number, exclusiveMinimum: 0}
          min_radius: {type: number, exclusiveMinimum: 0}
          max_radius: {type: number, exclusiveMinimum: 0}
          clutter: {type: number, minimum: 0, maximum: 1, description: "optional, 0 when absent (not filled in, so the default config is unchanged): probability that an obstacle is placed near the straight start-goal sweep (planar_arm; docs/motion.md, The n-link arm and clutter)"}
          grid: {type: integer, minimum: 2}
      pools:
        type: object
        additionalProperties: false
        required: [library, library_candidates, train, test]
        properties:
          library: {type: integer, minimum: 2}
          library_candidates: {type: integer, minimum: 2}
          distinct_paths:
            type: boolean
            default: true
            description: "true: the pool (and so the library) holds only distinct paths: a solved candidate whose path repeats one already in it (same waypoint count, every coordinate within primsel.motion.study.PATH_TOLERANCE = 1e-9 rad) is skipped and counted (n_duplicates in planning_summary.json); false: the paper's first solved candidates, repeats kept"
          train: {$ref: "#/$defs/positive_int"}
          test: {$ref: "#/$defs/positive_int"}
      planning:
        type: object
        additionalProperties: false
        required: [termination, time_limit_s, n_vertices, simplify, shards]
        properties:
          planner: {type: string, enum: [prmstar, rrtconnect], description: "optional, prmstar when absent (the paper's); rrtconnect runs to its first solution (termination time: time_limit_s its cap; checks: n_checks motion checks its cap, repeatable on any load)"}
          termination: {type: string, enum: [time, vertices, checks]}
          n_checks: {type: integer, minimum: 1, description: "the cap of termination checks (rrtconnect)"}
          time_limit_s: {type: number, exclusiveMinimum: 0}
          n_vertices: {type: integer, minimum: 3}
          simplify: {type: boolean}
          shards: {$ref: "#/$defs/positive_int"}
      adapt:
        type: object
        additionalProperties: false
        required: [resolution, sigma_deg, taper, merge_gap, max_rounds, length_cap, time_limit_s, n_trials, shards]
        properties:
          resolution: {type: number, exclusiveMinimum: 0}
          sigma_deg: {type: number, minimum: 0}
          taper: {type: integer, minimum: 0}
          merge_gap: {type: integer, minimum: 0}
          max_rounds: {type: integer, minimum: 0}
          length_cap: {type: number, minimum: 1}
          time_limit_s: {type: ["number", "null"], exclusiveMinimum: 0}
          n_trials: {$ref: "#/$defs/positive_int"}
          shards: {$ref: "#/$defs/positive_int"}
      edges_per_problem: {$ref: "#/$defs/positive_int"}
      report:
        type: object
        additionalProperties: false
        required: [n_pairs, budgets, caps]
        properties:
          n_pairs: {$ref: "#/$defs/positive_int"}
          budgets: {type: array, minItems: 1, items: {type: integer, minimum: 0}}
          caps: {type: array, minItems: 1, items: {type: number, minimum: 1}}
      speedup:
        type: object
        additionalProperties: false
        required: [nominal_adapt_s, nominal_plan_s]
        properties:
          nominal_adapt_s: {type: number, exclusiveMinimum: 0}
          nominal_plan_s: {type: number, exclusiveMinimum: 0}
      baselines:
        type: object
        additionalProperties: false
        required: [nca_global, lightning, fullscan]
        properties:
          nca_global: {type: object}
          lightning: {type: object}
          fullscan: {type: object}
      timing_repeats: {$ref: "#/$defs/positive_int"}
      topk_max: {$ref: "#/$defs/positive_int"}
      scaling:
        type: object
        additionalProperties: false
        required: [sizes]
        properties:
          sizes:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, minimum: 2}
            description: "library sizes (use --configfile: lists given with --config arrive as strings)"
      online:
        type: object
        additionalProperties: false
        required: [n_problems, plan_time_s, rrtconnect_cap_s, baselines, race]
        properties:
          n_problems: {$ref: "#/$defs/positive_int"}
          plan_time_s: {type: number, exclusiveMinimum: 0}
          rrtconnect_cap_s: {type: number, exclusiveMinimum: 0}
          baselines:
            type: array
            uniqueItems: true
            items: {type: string, enum: [lightning, fullscan]}
          race:
            type: object
            additionalProperties: false
            required: [mode, top_k, margin]
            description: "the race of the library against RRTConnect, in every online comparison (main study, difficulty levels, MotionBenchMaker scenarios)"
            properties:
              mode: {enum: [adapt, repair, adapt_then_repair], description: "how the library side turns a primitive into a path"}
              top_k: {$ref: "#/$defs/positive_int", description: "primitives the library side tries, best first"}
              margin: {type: number, minimum: 1, description: "a race beats RRTConnect at the margin when the whole interval of its speedup lies above this"}
      figure2:
        type: object
        additionalProperties: false
        required: [problem]
        properties:
          problem: {type: integer, minimum: 0}
required: [near_far, learners, learner_params, synthetic, figure1, motion]
