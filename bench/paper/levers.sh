#!/bin/bash
# Issue 20's lever study: the narrow copy of the `paper` preset (20 mm wide, 300 mm domain,
# 19,156 particles), one setting changed per run, each from the same settled state, 1 s
# simulated with the gas, 1 thread (~15 min each on a quiet core, ~30 min beside other work).
#
#   bash bench/paper/levers.sh BIN WORK [LEVER...]      # default: every lever below
#   /usr/bin/python3 bench/paper/levers.py --bin BIN WORK/*/ --from 0.5
#
# WORK/headroom is the settled start: the preset poured and settled in the narrow container
# (made here when missing); WORK/pour-mu0 the same pour with frictionless particles and walls
# (a denser packing), whose settled state starts the `dense` lever with the preset's friction;
# WORK/pour-mu01 the pour with mu = 0.1 (the paper's solid fraction ~0.6) for `dense01`, and
# `dense01-t1` continues that run from its last snapshot (t = 1 s) for 2 s more.
# The headroom start is the preset as it was before it took insertion.friction = 0.1: the
# friction while settling is set to the run's 0.3 here.
set -euo pipefail
BIN=$1
WORK=$2
shift 2
LEVERS=("$@")
[ ${#LEVERS[@]} -gt 0 ] || LEVERS=(base limitforce u130 u145 ramp wallmu0 dense dense01)
NARROW=(--preset paper --set container.width_m=0.02 --set container.height_m=0.3 --set threads=1
  --set insertion.friction=-1)
mkdir -p "$WORK"

settled() {  # $1: folder, then extra settings; writes the settled state as snapshot 0
  local dir=$WORK/$1
  shift
  [ -e "$dir/complete" ] || "$BIN" simulate "${NARROW[@]}" "$@" --set duration_s=0.01 \
    --set snapshot_interval_s=0.01 --progress none --force --out "$dir"
}

lever() {  # $1: name, $2: start folder, then the one change
  local name=$1 start=$2
  shift 2
  [ -e "$WORK/$name/complete" ] && return
  if [ -e "$WORK/$name/checkpoint.bin" ]; then
    "$BIN" simulate --resume "$WORK/$name" --progress none
  else
    "$BIN" simulate "${NARROW[@]}" --initial "$WORK/$start/particles.h5" --initial-snapshot 0 \
      --set duration_s=1.0 --set snapshot_interval_s=0.05 "$@" --progress none --out "$WORK/$name"
  fi
}

settled headroom
for l in "${LEVERS[@]}"; do
  case $l in
    base) lever base headroom ;;
    limitforce) lever limitforce headroom --set contact.limit_force=true ;;
    u130) lever u130 headroom --set gas.inlet_velocity_m_per_s=1.30 ;;
    u145) lever u145 headroom --set gas.inlet_velocity_m_per_s=1.45 ;;
    ramp) lever ramp headroom --set vibration.ramp_s=0.5 ;;
    wallmu0) lever wallmu0 headroom --set wall.friction=0 ;;
    dense)
      settled pour-mu0 --set contact.friction=0 --set wall.friction=0
      lever dense pour-mu0
      ;;
    dense01)
      settled pour-mu01 --set contact.friction=0.1 --set wall.friction=0.1
      lever dense01 pour-mu01
      [ -e "$WORK/dense01-t1/complete" ] || "$BIN" simulate "${NARROW[@]}" \
        --initial "$WORK/dense01/particles.h5" --initial-snapshot -1 --set duration_s=2.0 \
        --set snapshot_interval_s=0.05 --progress none --out "$WORK/dense01-t1"
      ;;
    *) echo "levers.sh: unknown lever '$l' (expected base limitforce u130 u145 ramp wallmu0 dense dense01)" >&2; exit 2 ;;
  esac
done
