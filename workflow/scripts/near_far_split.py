"""Near/far split (paper III.D) of every seed's training edges."""

from primsel.io import load_npz, write_json
from primsel.runtime import limit_threads, setup_logging
from primsel.selection.nearfar import near_far_split

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

summaries = {}
for seed, data_path, out in zip(
    snakemake.params.seeds, snakemake.input.data, snakemake.output.split, strict=True
):
    split = near_far_split(load_npz(data_path)[snakemake.params.cost_key], snakemake.params.eps)
    split.save(out)
    s = split.summary()
    summaries[str(seed)] = s
    log.info(
        "seed %d: eps=%g, %d near / %d far edges, %d primitive(s) without near points",
        seed,
        s["eps"],
        s["n_near_edges"],
        s["n_far_edges"],
        s["n_primitives_without_near"],
    )
    if s["n_primitives_without_near"] or s["n_primitives_without_far"]:
        log.warning(
            "seed %d: %d primitive(s) without near and %d without far points (learners fall back)",
            seed,
            s["n_primitives_without_near"],
            s["n_primitives_without_far"],
        )
write_json(snakemake.output.summary, summaries)
