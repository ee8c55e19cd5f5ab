"""Assemble a motion data.npz (the synthetic study's layout) from the cost shards.

One data stage (primsel.study_settings): the first ``n_library`` primitives of the planned
pool, the first ``n_train`` / ``n_test`` problems of each split and their pairs' costs.
With ``library_size`` (a library cut from the pool other than the planned one, a cell of
the library-size sweep) the summary states its size.
"""

from primsel.io import load_npz, read_json, save_npz, write_json
from primsel.motion.costs import assemble_first, cost_timing_summary
from primsel.motion.study import library_prefix
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p, inp = snakemake.params, snakemake.input
data, summary = assemble_first(
    load_npz(inp.problems),
    library_prefix(load_npz(inp.pool), int(p.n_library)),
    [load_npz(f) for f in inp.train],
    [load_npz(f) for f in inp.test],
    n_train=int(p.n_train),
    n_test=int(p.n_test),
)
timings = [read_json(f) for f in list(inp.train_timing) + list(inp.test_timing)]
save_npz(snakemake.output.data, **data)
size = p.library_size
write_json(snakemake.output.summary, summary if size is None else {"library_size": size, **summary})
# Timings vary run to run: kept apart from the deterministic outputs.
write_json(snakemake.output.timing, cost_timing_summary(timings))
log.info("data%s: %s", "" if size is None else f" (library size {size})", summary)
