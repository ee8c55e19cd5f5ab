"""Gather the planning shards: the library is the first solved candidates in id order."""

from primsel.io import load_npz, save_npz, write_json
from primsel.motion.study import build_library, make_arm
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
shards = [load_npz(f) for f in snakemake.input.shards]
library, summary = build_library(
    shards, load_npz(snakemake.input.problems), p.n_library, make_arm(p.arm), p.resolution
)
save_npz(snakemake.output.library, **library)
write_json(snakemake.output.summary, summary)
log.info("library: %s", summary)
