"""data.npz of one library size: the pool's first s primitives and their cost matrices."""

from primsel.io import load_npz, read_json, save_npz, write_json
from primsel.motion.study import assemble_data, cost_timing_summary, library_prefix
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

size = int(snakemake.wildcards.size)
data, summary = assemble_data(
    load_npz(snakemake.input.problems),
    library_prefix(load_npz(snakemake.input.pool), size),
    [load_npz(f) for f in snakemake.input.train],
    [load_npz(f) for f in snakemake.input.test],
)
timings = [
    read_json(f) for f in list(snakemake.input.train_timing) + list(snakemake.input.test_timing)
]
save_npz(snakemake.output.data, **data)
write_json(snakemake.output.summary, {"library_size": size, **summary})
write_json(snakemake.output.timing, cost_timing_summary(timings))
log.info("size %d: %s", size, summary)
