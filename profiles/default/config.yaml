# Used automatically by `snakemake` in this repository (workflow-specific profile).
cores: 2
printshellcmds: true
show-failed-logs: true
rerun-triggers: [mtime, params, input, code]
