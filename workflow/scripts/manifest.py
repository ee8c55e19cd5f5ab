"""A study target's manifest: every file it names, with its size and SHA-256."""

from primsel.io import write_manifest
from primsel.runtime import setup_logging

log = setup_logging(snakemake.log[0])
files = list(snakemake.input.files)
write_manifest(snakemake.output.manifest, files)
log.info("%d files", len(files))
