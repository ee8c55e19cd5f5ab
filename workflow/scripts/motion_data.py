"""Assemble the motion study's data.npz (same layout as the synthetic study's)."""

from primsel.io import load_npz, read_json, save_npz, write_json
from primsel.motion.study import assemble_data, cost_timing_summary
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

data, summary = assemble_data(
    load_npz(snakemake.input.problems),
    load_npz(snakemake.input.library),
    [load_npz(f) for f in snakemake.input.train],
    [load_npz(f) for f in snakemake.input.test],
)
timings = [
    read_json(f) for f in list(snakemake.input.train_timing) + list(snakemake.input.test_timing)
]
save_npz(snakemake.output.data, **data)
write_json(snakemake.output.summary, summary)
# Timings vary run to run: kept apart from the deterministic outputs.
write_json(snakemake.output.timing, cost_timing_summary(timings))
log.info("data: %s", summary)
