#!/usr/bin/python3
"""Snakemake's --cluster-status for Slurm: prints `running`, `success` or `failed` for a job id.

scontrol knows a job while slurmctld keeps it (MinJobAge); sacct after that, where the site has
accounting. A job neither knows yet (just submitted) counts as running.
"""
import subprocess
import sys

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
           "RESIZING", "SIGNALING", "STAGE_OUT", "STOPPED"}


def state_from_scontrol(job):
    p = subprocess.run(["scontrol", "show", "job", "-o", job], capture_output=True, text=True)
    for field in p.stdout.split():
        if field.startswith("JobState="):
            return field.split("=", 1)[1]
    return None


def state_from_sacct(job):
    p = subprocess.run(["sacct", "-n", "-X", "-P", "-j", job, "-o", "State"],
                       capture_output=True, text=True)
    lines = [line.split()[0] for line in p.stdout.splitlines() if line.strip()]
    return lines[0] if p.returncode == 0 and lines else None


def main(job):
    state = state_from_scontrol(job) or state_from_sacct(job)
    if state is None or state in RUNNING:
        return "running"
    return "success" if state == "COMPLETED" else "failed"


if __name__ == "__main__":
    print(main(sys.argv[1]))
