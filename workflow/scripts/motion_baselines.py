"""Table III, extra rows (not from the paper): what a user would pick instead.

NCA (scikit-learn) on the features, Lightning-style retrieval and the full collision scan,
each with its test loss and selection time per query, beside the eight learners' selection
times (measured on the saved models).
"""

import pandas as pd

from primsel.extensions.baselines import baseline_rows
from primsel.io import load_npz, read_json, write_csv, write_json
from primsel.motion.domain import make_domain
from primsel.runtime import limit_threads, setup_logging
from primsel.selection import load_learner
from primsel.selection.nearfar import NearFarSplit

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
files = zip(p.learners, snakemake.input.evals, snakemake.input.models, strict=True)
learners = {name: (read_json(ev), load_learner(model)) for name, ev, model in files}
rows, seconds = baseline_rows(
    load_npz(snakemake.input.data),
    NearFarSplit.load(snakemake.input.split),
    learners,
    p.baselines,
    make_domain(p.domain),
    p.repeats,
)
table = pd.DataFrame(rows)
write_csv(snakemake.output.csv, table)
write_json(snakemake.output.timing, {"selection_seconds_median": seconds})
log.info("\n%s", table.to_string())
