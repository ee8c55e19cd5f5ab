"""Library-size scaling: test loss and selection time per query of every size's methods."""

import pandas as pd

from primsel.io import load_npz, read_json, write_csv
from primsel.motion.domain import make_domain
from primsel.runtime import limit_threads, setup_logging
from primsel.scaling.selection_time import size_rows
from primsel.selection import load_learner
from primsel.selection.registry import make_selector

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
evals, models = iter(snakemake.input.evals), iter(snakemake.input.models)
domain = make_domain(p.domain)
# the full scan counts the arm's collisions: None (left out) for another motion.domain
fullscan = None if p.fullscan is None else make_selector("fullscan", **p.fullscan)
losses, times = [], []
for size, data_path in zip(p.sizes, snakemake.input.data, strict=True):
    learners = {name: (read_json(next(evals)), load_learner(next(models))) for name in p.learners}
    rows = size_rows(
        size,
        load_npz(data_path),
        learners,
        fullscan,
        domain,
        p.repeats,
        p.intervals,
        p.timing_queries,
    )
    losses += rows[0]
    times += rows[1]
    log.info("size %d: %d methods evaluated", size, len(learners) + (fullscan is not None))
losses, times = pd.DataFrame(losses), pd.DataFrame(times)
# losses are deterministic; times are measurements and live in their own file
write_csv(snakemake.output.csv, losses)
write_csv(snakemake.output.timing, times)
log.info("\n%s\n%s", losses.to_string(), times.to_string())
