"""Write data.npz for every seed of one synthetic dataset."""

from primsel.io import save_npz
from primsel.runtime import limit_threads, setup_logging
from primsel.synthetic.datasets import SyntheticSpec, make_synthetic

log = setup_logging(snakemake.log[0])
limit_threads(snakemake.threads)

spec = SyntheticSpec(**snakemake.params.spec)
log.info("dataset %s: %s", snakemake.wildcards.dataset, spec)
for seed, path in zip(snakemake.params.seeds, snakemake.output.data, strict=True):
    arrays = make_synthetic(spec, seed)
    save_npz(path, **arrays)
    n_edges = int((~(arrays["train_cost"] != arrays["train_cost"])).sum())
    log.info("seed %d: %d training edges -> %s", seed, n_edges, path)
