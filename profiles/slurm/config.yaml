# Snakemake profile for a SLURM cluster (pip install -e ".[slurm]" for the executor plugin).
#   snakemake --profile profiles/slurm validate
# Without SLURM: profiles/cluster-generic has the same settings for any submit command.
executor: slurm
jobs: 50
latency-wait: 60
retries: 1
rerun-triggers: [mtime, params, input, code]
# after a killed run (and `snakemake --unlock`), the same command redoes the incomplete outputs
rerun-incomplete: true
default-resources:
  # set these for your site
  slurm_partition: "normal"
  slurm_account: "your_account"
  runtime: 30        # minutes
  mem_mb: 2000
  cpus_per_task: 1
# Simulation batches (rule group "simulation") are bundled so one cluster job runs several
# batches of `batch_size` samples each, instead of one submission per batch.
group-components:
  simulation: 4
