# Used automatically by `snakemake` in this repository (workflow-specific profile).
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-triggers: [mtime, params, input, code]
# after a killed run (and `snakemake --unlock`), the same command redoes the incomplete outputs
rerun-incomplete: true
