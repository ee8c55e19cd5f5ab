"""Assemble a motion data.npz (the synthetic study's layout) from the cost shards.

With ``params.size`` the library is the first ``size`` primitives of the planned pool (a
cell of the library-size sweep); without it, the study's library as given.
"""

from primsel.io import load_npz, read_json, save_npz, write_json
from primsel.motion.costs import assemble_data, cost_timing_summary
from primsel.motion.study import library_prefix
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

size = snakemake.params.get("size")
library = load_npz(snakemake.input.library)
if size is not None:
    library = library_prefix(library, int(size))
data, summary = assemble_data(
    load_npz(snakemake.input.problems),
    library,
    [load_npz(f) for f in snakemake.input.train],
    [load_npz(f) for f in snakemake.input.test],
)
timings = [
    read_json(f) for f in list(snakemake.input.train_timing) + list(snakemake.input.test_timing)
]
save_npz(snakemake.output.data, **data)
write_json(snakemake.output.summary, summary if size is None else {"library_size": size, **summary})
# Timings vary run to run: kept apart from the deterministic outputs.
write_json(snakemake.output.timing, cost_timing_summary(timings))
log.info("data%s: %s", "" if size is None else f" (library size {size})", summary)
