# Local runs: `snakemake --profile profiles/default` (same as `make study`'s defaults).
cores: 2
rerun-incomplete: true
keep-going: false
printshellcmds: true
show-failed-logs: true
