"""Plan one shard of the library candidates with OMPL PRM*."""

from primsel.io import load_npz, save_npz, write_json
from primsel.motion.domain import make_domain
from primsel.motion.study import plan_shard, pool_problems, shard_ranges
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
domain = make_domain(p.domain)
problems = pool_problems(load_npz(snakemake.input.problems), "library", domain)
ids = shard_ranges(len(problems), p.n_shards)[int(snakemake.wildcards.shard)]
log.info("planning candidates %d..%d with %s", ids.start, ids.stop - 1, p.planning)
arrays, timing = plan_shard(problems, ids, domain, int(p.seed), p.planning, p.resolution)
save_npz(snakemake.output.shard, **arrays)
write_json(snakemake.output.timing, timing)
