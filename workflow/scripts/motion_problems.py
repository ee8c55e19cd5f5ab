"""Sample the motion study's problem pools (library candidates, train, test) and features."""

from primsel.io import save_npz, write_json
from primsel.motion.domain import make_domain
from primsel.motion.study import sample_pools
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
sizes = {
    "library": p.pools["library_candidates"],
    "train": p.pools["train"],
    "test": p.pools["test"],
}
arrays, summary = sample_pools(make_domain(p.domain), int(p.seed), sizes)
save_npz(snakemake.output.problems, **arrays)
write_json(snakemake.output.summary, summary)
