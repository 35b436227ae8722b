#!/usr/bin/env bash
# Builds the fuzz preset (clang, libFuzzer + ASan + UBSan; only the fuzz targets and the libraries
# they read with) and runs every target of tests/fuzz for a bounded number of inputs, starting
# from its seed corpus tests/fuzz/corpus/<name>/ (if any; with tests/fuzz/dict/<name>.dict if
# there is one) and replaying
# tests/fuzz/regressions/<name>/. Exits non-zero when a target
# crashes, leaks, or lets anything but InputError escape; the input that did it is saved under
# build/fuzz/artifacts/ and belongs in tests/fuzz/regressions/<name>/ once fixed.
#
# Usage: scripts/fuzz.sh [RUNS] [MAX_SECONDS]   (defaults 100000 inputs, at most 600 s a target)
#   FINGERING_FUZZ_TARGETS="dump_custom hdf5_snapshots" limits the targets run.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-100000}
max_time=${2:-600}
build=build/fuzz

echo "== build: fuzz (clang, libFuzzer + ASan + UBSan)"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake --preset fuzz "${launcher[@]}" >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target fuzz_all

work=$(mktemp -d "${TMPDIR:-/tmp}/fingering-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$build/artifacts"

# Every tests/fuzz/fuzz_<name>.cpp is a target (fingering_fuzz_target in tests/fuzz/CMakeLists.txt).
targets=${FINGERING_FUZZ_TARGETS:-$(cd tests/fuzz && ls fuzz_*.cpp | sed 's/^fuzz_//; s/\.cpp$//')}
# The slowest target (hdf5_snapshots, ~1 ms an input: libhdf5 creates and opens a file per
# input) starts first, so that the quicker ones share the other cores meanwhile.
targets=$(for t in $targets; do [[ $t == hdf5_snapshots ]] && echo "0 $t" || echo "1 $t"; done |
  sort | cut -d' ' -f2)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# One target: replays its regressions, then fuzzes; writes "<target> <inputs> <seconds> <rate>"
# or FAILED lines to $work/<target>.result.
run_target() {
  local t=$1 n=$runs
  local bin="$build/tests/fuzz/fuzz_$t" corpus="$work/corpus/$t" result="$work/$t.result"
  mkdir -p "$corpus"
  local seeds=()
  [[ -d tests/fuzz/corpus/$t ]] && seeds+=("tests/fuzz/corpus/$t")
  # Tokens the mutator would rarely assemble byte by byte (TOML's inf/nan, brackets, quotes).
  local dict=()
  [[ -f tests/fuzz/dict/$t.dict ]] && dict+=("-dict=tests/fuzz/dict/$t.dict")
  if [[ -d tests/fuzz/regressions/$t ]]; then
    # Inputs that once crashed: replayed one by one, each must pass.
    if ! "$bin" tests/fuzz/regressions/"$t"/* >"$work/$t.replay.log" 2>&1; then
      { echo "FAILED $t: a regression input fails again:"; tail -n 40 "$work/$t.replay.log"; } >"$result"
      return
    fi
  fi
  local start end
  start=$(date +%s.%N)
  if ! "$bin" -runs="$n" -max_total_time="$max_time" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "${dict[@]}" "$corpus" "${seeds[@]}" \
      >"$work/$t.log" 2>&1; then
    { echo "FAILED $t (input saved as $build/artifacts/$t-*):"; grep -v '^#' "$work/$t.log" | tail -n 60; } >"$result"
    return
  fi
  end=$(date +%s.%N)
  local done_runs secs rate units rss
  done_runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t.log")
  units=$(sed -n 's/^stat::new_units_added: *//p' "$work/$t.log")
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$work/$t.log")
  secs=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
  rate=$(awk -v n="$done_runs" -v s="$secs" 'BEGIN { printf "%.0f", n / (s > 0 ? s : 1) }')
  # A slow machine may reach the time cap first: that is a note, not a failure (no timing
  # thresholds in tests); crashes are what fails.
  local note=""
  (( done_runs < n )) && note="  (time cap ${max_time} s reached before $n inputs)"
  printf '%-16s %10s %8s %10s %10s %8s%s\n' "$t" "$done_runs" "$secs" "$rate" "$units" "$rss" "$note" \
    >"$result"
}

# The targets run side by side, one per core.
slots=$(nproc)
for t in $targets; do
  while (( $(jobs -rp | wc -l) >= slots )); do wait -n; done
  run_target "$t" &
done
wait
status=0
printf '%-16s %10s %8s %10s %10s %8s\n' target inputs seconds inputs/s new_units rss_mb
for t in $targets; do
  cat "$work/$t.result"
  grep -q '^FAILED' "$work/$t.result" && status=1
done
exit $status
