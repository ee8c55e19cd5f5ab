"""Gather the planning shards: the library is the first solved candidates in id order."""

from primsel.io import load_npz, read_json, save_npz, write_json
from primsel.motion.study import build_library, make_arm
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
shards = [load_npz(f) for f in snakemake.input.shards]
library, summary, timing = build_library(
    shards,
    load_npz(snakemake.input.problems),
    p.n_library,
    make_arm(p.arm),
    p.resolution,
    timings=[read_json(f) for f in snakemake.input.timings],
)
save_npz(snakemake.output.library, **library)
write_json(snakemake.output.summary, summary)
write_json(snakemake.output.timing, timing)
log.info("library: %s", summary)
