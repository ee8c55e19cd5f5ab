"""Adaptation failure rates (cost) of one shard of (primitive, problem) pairs.

One cost stage (primsel.study_settings): a split's pairs on the first ``n_problems``
problems, against the first ``n_library`` primitives of the planned pool (test: the
columns from ``first_test_primitive``).
"""

import numpy as np

from primsel.io import load_npz, save_npz, write_json
from primsel.motion.costs import cost_pairs, cost_shard
from primsel.motion.domain import make_domain
from primsel.motion.study import pool_problems, shard_ranges
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
split, shard = p.split, int(snakemake.wildcards.shard)
domain = make_domain(p.domain)  # the domain's config (primsel.motion.domain.domain_config)
library = load_npz(snakemake.input.pool)
paths = domain.unpack_paths(library["path_points"], library["path_offsets"])
if p.n_library > len(paths):
    raise ValueError(f"library size {p.n_library} exceeds the {len(paths)} planned primitives")
paths = paths[: p.n_library]
problems = pool_problems(load_npz(snakemake.input.problems), split, domain)[: p.n_problems]
prob, prim = cost_pairs(
    split, p.seed, len(problems), p.n_library, p.edges_per_problem, p.first_test_primitive
)
mine = shard_ranges(len(problems), p.n_shards)[shard]
keep = (prob >= mine.start) & (prob < mine.stop)
log.info(
    "%s shard %d of a %d-primitive library: problems %d..%d, %d pairs x %d trials",
    split,
    shard,
    p.n_library,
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
    split=split,
    seed=p.seed,
    n_trials=p.n_trials,
    params=domain.adapt_params(p.adapt),
    domain=domain,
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
