# Snakemake profile: each rule of workflows/paper/Snakefile submitted with sbatch, with the cpus,
# memory and time the rule declares (threads, resources.mem_mb, resources.runtime in minutes);
# watched by slurm-status.py (scontrol, then sacct); cancelled with scancel on Ctrl-C.
#
# For your site: sbatch reads SBATCH_PARTITION and SBATCH_ACCOUNT (and SBATCH_QOS) from the
# environment, so `export SBATCH_PARTITION=compute SBATCH_ACCOUNT=myproject` before
# scripts/reproduce-paper.sh --slurm is enough; or add --partition/--account to `cluster` below.
cluster: >-
  mkdir -p logs/slurm &&
  sbatch --parsable --job-name=fingering-{rule}
  --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime}
  --output=logs/slurm/{rule}-%j.log
cluster-status: slurm-status.py
cluster-cancel: scancel
jobs: 50
latency-wait: 60
max-status-checks-per-second: 2
rerun-incomplete: true
