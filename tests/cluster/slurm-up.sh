#!/usr/bin/env bash
# A real single-node Slurm on this machine, for the workflow's cluster test (docs/paper-reproduction.md,
# "On a Slurm cluster"): munged, slurmctld and slurmd on localhost, with their own configuration,
# state and logs under STATE (default /tmp/fingering-slurm). Needs root (the daemons) and
# Debian's slurm-wlm and munge (installed here if missing).
#
#   tests/cluster/slurm-up.sh [STATE]     start (idempotent); prints `export SLURM_CONF=...`
#   tests/cluster/slurm-down.sh [STATE]   stop and remove STATE
set -euo pipefail
state=${1:-/tmp/fingering-slurm}
die() { echo "slurm-up.sh: error: $*" >&2; exit 2; }
[[ $(id -u) -eq 0 ]] || die "needs root (it starts munged, slurmctld and slurmd)"
missing=()
for p in slurm-wlm munge; do
  [[ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" == "install ok installed" ]] || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
mkdir -p "$state"/{spool/ctld,spool/d,log,munge}
host=$(hostname -s)
cpus=$(nproc)
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
conf="$state/slurm.conf"
cat > "$conf" <<CONF
# Written by tests/cluster/slurm-up.sh: one node, no accounting database, no cgroups.
ClusterName=fingering-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$state/munge/munge.socket.2
StateSaveLocation=$state/spool/ctld
SlurmdSpoolDir=$state/spool/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
SwitchType=switch/none
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=3600
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$conf"
if [[ ! -f "$state/munge/munge.key" ]]; then
  dd if=/dev/urandom bs=1 count=1024 of="$state/munge/munge.key" status=none
  chmod 400 "$state/munge/munge.key"
fi
pgrep -f "munged.*$state" >/dev/null || munged --force --key-file="$state/munge/munge.key" \
  --socket="$state/munge/munge.socket.2" --pid-file="$state/munge/munged.pid" \
  --log-file="$state/log/munged.log" --seed-file="$state/munge/munge.seed"
pgrep -f "slurmctld -f $conf" >/dev/null || slurmctld -f "$conf"
pgrep -f "slurmd -f $conf" >/dev/null || slurmd -f "$conf"
# Wait for the node to be idle (a bound on a failure, not a guess of the speed).
for _ in $(seq 1 120); do
  if sinfo -h -o '%T' 2>/dev/null | grep -q idle; then
    echo "export SLURM_CONF=$conf"
    exit 0
  fi
  sleep 1
done
die "the node did not come up; see $state/log/slurmctld.log and slurmd.log"
