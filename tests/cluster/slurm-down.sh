#!/usr/bin/env bash
# Stops the single-node Slurm of tests/cluster/slurm-up.sh and removes its STATE folder.
set -uo pipefail
state=${1:-/tmp/fingering-slurm}
for pidfile in "$state/slurmd.pid" "$state/slurmctld.pid" "$state/munge/munged.pid"; do
  [[ -f "$pidfile" ]] && kill "$(cat "$pidfile")" 2>/dev/null
done
sleep 1
rm -rf "$state"
