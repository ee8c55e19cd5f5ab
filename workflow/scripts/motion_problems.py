"""Sample the motion study's problem pools (library candidates, train, test) and features."""

from primsel.io import save_npz, write_json
from primsel.motion.study import make_arm, make_sampler, sample_pools
from primsel.runtime import limit_threads, setup_logging

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

p = snakemake.params
arm = make_arm(p.arm)
sampler = make_sampler(arm, p.problems)
sizes = {
    "library": p.pools["library_candidates"],
    "train": p.pools["train"],
    "test": p.pools["test"],
}
arrays = sample_pools(sampler, int(snakemake.wildcards.seed), sizes, p.problems["grid"])
save_npz(snakemake.output.problems, **arrays)
write_json(
    snakemake.output.summary,
    {
        pool: {
            "n_problems": int(n),
            "n_obstacles": int(arrays[f"{pool}_counts"].sum()),
            "n_rejected_draws": int(arrays[f"{pool}_n_rejected"].sum()),
        }
        for pool, n in sizes.items()
    },
)
