# Snakemake profile for a cluster reached through a submit command (the cluster-generic executor
# plugin, installed with the test extra: pip install -e ".[test]"). Every job is submitted as a
# separate process, exactly as on a cluster:
#   snakemake --profile profiles/cluster-generic validate
# As shipped, the submit, status and cancel commands are local_*.sh beside this
# file, which start each job as a background process on this machine (the test suite runs the
# workflow this way). On a cluster, replace them with the site's commands, e.g. for SGE
#   cluster-generic-submit-cmd: "qsub -terse -cwd -V -pe smp {threads} -l h_vmem={resources.mem_mb}M"
#   cluster-generic-status-cmd: <a script mapping the job id to running/success/failed>
# (for SLURM prefer profiles/slurm). Relative script paths are resolved against this folder.
executor: cluster-generic
cluster-generic-submit-cmd: local_submit.sh
cluster-generic-status-cmd: local_status.sh
cluster-generic-cancel-cmd: local_cancel.sh
jobs: 4
latency-wait: 60
max-status-checks-per-second: 5
rerun-triggers: [mtime, params, input, code]
# after a killed run (and `snakemake --unlock`), the same command redoes the incomplete outputs
rerun-incomplete: true
default-resources:
  mem_mb: 2000
  runtime: 30        # minutes
# As in profiles/slurm: the simulation batches (rule group "simulation") are bundled, four batches
# of `batch_size` samples per submitted job.
group-components:
  simulation: 4
