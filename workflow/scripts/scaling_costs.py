"""Failure rates of one shard of the pairs a library size needs beyond the main study."""

import numpy as np

from primsel.io import load_npz, save_npz, write_json
from primsel.motion.problems import unpack_paths
from primsel.motion.study import (
    cost_shard,
    make_adapt_params,
    make_arm,
    pool_problems,
    scaling_cost_pairs,
    shard_ranges,
)
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
kind, size, shard = (
    snakemake.wildcards.kind,
    int(snakemake.wildcards.size),
    int(snakemake.wildcards.shard),
)
pool = load_npz(snakemake.input.pool)
paths = unpack_paths(pool["path_points"], pool["path_offsets"])
if size > len(paths):
    raise ValueError(f"library size {size} exceeds the planned pool of {len(paths)} primitives")
problems = pool_problems(load_npz(snakemake.input.problems), kind)
prob, prim = scaling_cost_pairs(kind, p.seed, len(problems), size, p.base_size, p.edges_per_problem)
mine = shard_ranges(len(problems), p.n_shards)[shard]
keep = (prob >= mine.start) & (prob < mine.stop)
log.info(
    "size %d, %s shard %d: problems %d..%d, %d pairs x %d trials",
    size,
    kind,
    shard,
    mine.start,
    mine.stop - 1,
    int(keep.sum()),
    p.n_trials,
)
arrays, timing = cost_shard(
    paths,
    problems,
    prob[keep],
    prim[keep],
    split=kind,
    seed=p.seed,
    n_trials=p.n_trials,
    params=make_adapt_params(p.adapt),
    arm=make_arm(p.arm),
)
save_npz(snakemake.output.costs, **arrays)
write_json(snakemake.output.timing, timing)
log.info(
    "%d pairs evaluated (%d colliding at the first check, mean rate %.3f) in %.1f s",
    timing["n_pairs"],
    timing["n_colliding"],
    float(np.mean(arrays["rate"])) if arrays["rate"].size else float("nan"),
    timing["seconds"],
)
