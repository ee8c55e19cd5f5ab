"""Gather the planning shards: the pool is the first solved candidates in id order.

With ``motion.pools.distinct_paths`` (the default) a candidate whose path repeats one
already in the pool is skipped (``n_duplicates`` in the summary counts them).

The main study's library is the pool's first ``n_library`` primitives; the library-size
scaling takes other prefixes of the same pool.
"""

from primsel.io import load_npz, read_json, save_npz, write_json
from primsel.motion.domain import make_domain
from primsel.motion.study import build_library, library_prefix
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
shards = [load_npz(f) for f in snakemake.input.shards]
pool, summary, timing = build_library(
    shards,
    load_npz(snakemake.input.problems),
    p.n_pool,
    make_domain(p.domain),
    p.resolution,
    timings=[read_json(f) for f in snakemake.input.timings],
    distinct_paths=p.distinct_paths,
)
summary["pool_size"] = summary["library_size"]
summary["library_size"] = int(p.n_library)
save_npz(snakemake.output.pool, **pool)
save_npz(snakemake.output.library, **library_prefix(pool, p.n_library))
write_json(snakemake.output.summary, summary)
write_json(snakemake.output.timing, timing)
log.info("library: %s", summary)
