"""results/motion/settings.md: which stage folders each named motion setting reads."""

from primsel.io import write_text
from primsel.runtime import setup_logging
from primsel.study_settings import settings_markdown

log = setup_logging(snakemake.log[0])
write_text(snakemake.output.md, settings_markdown(snakemake.params.settings))
log.info("%d motion settings", len(snakemake.params.settings))
