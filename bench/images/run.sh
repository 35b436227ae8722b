#!/usr/bin/env bash
# Frames per second of `fingering images` beside the decode-only floor and a Python/OpenCV
# pipeline (issue 3). See bench/README.md and docs/performance.md.
#
#   bash bench/images/run.sh [BUILD_DIR]      (default build/bench, a Release build)
#
# Environment: FRAMES_DIR (default /tmp/bench_frames; generated with `fingering synth frames`
# when it does not hold FRAMES frames), FRAMES (500), THREADS (2), REPEAT (3).
# Every contender is timed as a whole process (start-up included; /usr/bin/time: wall and CPU),
# the contenders interleaved
# (A B C ... A B C ...), and the best of REPEAT runs is reported. Needs /usr/bin/python3 with
# python3-opencv python3-numpy python3-scipy (bash scripts/setup.sh --bench).
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build/bench}
frames_dir=${FRAMES_DIR:-/tmp/bench_frames}
frames=${FRAMES:-500}
threads=${THREADS:-2}
repeat=${REPEAT:-3}
fingering=$build/apps/fingering/fingering
decode=$build/bench/fingering_bench_decode_only
stages=$build/bench/fingering_bench_extract_stages
py=/usr/bin/python3
# A newcomer's machine: say what is missing and how to get it, instead of failing on it later.
need() { echo "run.sh: $1" >&2; exit 2; }
[[ -x /usr/bin/time ]] || need "/usr/bin/time not found (bash scripts/setup.sh --bench installs the Debian package time)"
command -v bc >/dev/null || need "bc not found (bash scripts/setup.sh --bench installs the Debian package bc)"
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$py" -c "import cv2, numpy, scipy" 2>/dev/null ||
  need "$py cannot import cv2, numpy, scipy (bash scripts/setup.sh --bench installs python3-opencv python3-numpy python3-scipy)"
for exe in "$fingering" "$decode"; do
  [[ -x $exe ]] || need "$exe not built; configure and build first (bench/README.md): cmake -S $root -B $build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFINGERING_PYTHON=/usr/bin/python3 && cmake --build $build --target fingering fingering_bench_decode_only fingering_bench_extract_stages"
done

# A frames folder that does not exist yet holds 0 frames (find would fail under pipefail).
have=0
[[ -d $frames_dir ]] && have=$(find "$frames_dir" -maxdepth 1 -name 'frame_*.png' | wc -l)
if [[ $have -ne $frames ]]; then
  echo "generating $frames frames of 1024x1024 px in $frames_dir ..." >&2
  "$fingering" synth frames --out "$frames_dir" --frames "$frames" --width-px 1024 --height-px 1024 \
    --px-per-mm 5 --fps 50 --quiet --force --threads "$threads"
fi
cat "$frames_dir"/frame_*.png > /dev/null   # page cache: every contender reads from memory

work=$(mktemp -d /tmp/fingering_bench_images.XXXXXX)
trap 'rm -rf "$work"' EXIT
images_args=(--px-per-mm 5 --fps 50 --roi 4,0,1016,1024 --force --quiet)
py_args=(--px-per-mm 5 --fps 50 --roi 4,0,1016,1024)

names=(decode fingering fingering_column fingering_1 python python_pool)
declare -A label=(
  [decode]="decode only (cv::imread, $threads threads)"
  [fingering]="fingering images ($threads threads)"
  [fingering_column]="fingering images --rule column ($threads threads)"
  [fingering_1]="fingering images (1 thread)"
  [python]="Python OpenCV/NumPy/SciPy, 1 process"
  [python_pool]="Python, multiprocessing Pool($threads)"
)
# The command of one contender, in the array `cmd`.
command_of() {
  # OPENBLAS_* tuning variables of this machine are for another BLAS build: not for Debian's NumPy.
  local pyenv=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$py" "$root/bench/images/pipeline.py" "$frames_dir" "${py_args[@]}")
  case $1 in
    decode) cmd=("$decode" "$frames_dir" --threads "$threads") ;;
    fingering) cmd=("$fingering" images "$frames_dir" "${images_args[@]}" --threads "$threads" --out "$work/a.h5" --summary "$work/a.json") ;;
    fingering_column) cmd=("$fingering" images "$frames_dir" "${images_args[@]}" --threads "$threads" --rule column --out "$work/c.h5" --summary "$work/c.json") ;;
    fingering_1) cmd=("$fingering" images "$frames_dir" "${images_args[@]}" --threads 1 --out "$work/b.h5") ;;
    python) cmd=("${pyenv[@]}") ;;
    python_pool) cmd=("${pyenv[@]}" --processes "$threads") ;;
  esac
}

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
declare -A best cpu
for ((r = 1; r <= repeat; ++r)); do
  for n in "${names[@]}"; do
    command_of "$n"
    out=$(/usr/bin/time -f '%e %U %S' -o "$work/time" "${cmd[@]}")
    read -r s user sys < "$work/time"
    printf '  run %d %-17s %7.2f s wall %7.2f s cpu  %s\n' "$r" "$n" "$s" "$(echo "$user + $sys" | bc -l)" "$out" >&2
    if [[ -z ${best[$n]:-} ]] || (( $(echo "$s < ${best[$n]}" | bc -l) )); then
      best[$n]=$s
      cpu[$n]=$(echo "$user + $sys" | bc -l)
    fi
    [[ $n == python ]] && py_out=$out
  done
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
stage_report=""
[[ -x $stages ]] && stage_report=$("$stages" "$frames_dir" --frames 40 --px-per-mm 5 --roi 4,0,1016,1024)

fps() { echo "$frames / $1" | bc -l; }
echo
echo "images benchmark: $frames frames of 1024x1024 px PNG ($(du -sh "$frames_dir" | cut -f1)), best of $repeat, wall time of the whole process"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); load average before $load_before, after $load_after"
printf '| %-46s | %8s | %7s | %10s | %10s | %13s |\n' "contender" "seconds" "fps" "vs decode" "vs Python" "CPU ms/frame"
printf '| %-46s | %8s | %7s | %10s | %10s | %13s |\n' "---" "---:" "---:" "---:" "---:" "---:"
for n in "${names[@]}"; do
  printf '| %-46s | %8.2f | %7.1f | %9.2fx | %9.2fx | %13.1f |\n' "${label[$n]}" "${best[$n]}" "$(fps "${best[$n]}")" \
    "$(echo "${best[decode]} / ${best[$n]}" | bc -l)" "$(echo "${best[python]} / ${best[$n]}" | bc -l)" \
    "$(echo "1000 * ${cpu[$n]} / $frames" | bc -l)"
done
echo "(seconds: wall time of the whole process; CPU: user + system of that run, all threads)"
echo
ratio_decode=$(echo "${best[decode]} / ${best[fingering]}" | bc -l)
ratio_python=$(echo "${best[python]} / ${best[fingering]}" | bc -l)
ratio_pool=$(echo "${best[python_pool]} / ${best[fingering]}" | bc -l)
cpu_decode=$(echo "${cpu[decode]} / ${cpu[fingering]}" | bc -l)
# fingering's frames split evenly over its threads (its 1-thread run does the same CPU work), so
# on free cores its rate is `threads` times its per-thread rate; the Python process uses one.
cpu_python=$(echo "$threads * ${cpu[python]} / ${cpu[fingering]}" | bc -l)
verdict() { (( $(echo "$1 >= $2" | bc -l) )) && echo met || echo MISSED; }
printf 'target fingering >= 0.8x decode-only:   wall %.2fx %s;  CPU per frame %.2fx %s\n' "$ratio_decode" \
  "$(verdict "$ratio_decode" 0.8)" "$cpu_decode" "$(verdict "$cpu_decode" 0.8)"
printf 'target fingering >= 2x Python (1 proc): wall %.2fx %s (vs Pool(%d): %.2fx);  from CPU per frame on %d free cores %.2fx %s\n' \
  "$ratio_python" "$(verdict "$ratio_python" 2)" "$threads" "$ratio_pool" "$threads" "$cpu_python" "$(verdict "$cpu_python" 2)"
printf 'cores actually obtained (CPU / wall): decode %.2f, fingering %.2f, Python %.2f\n' \
  "$(echo "${cpu[decode]} / ${best[decode]}" | bc -l)" "$(echo "${cpu[fingering]} / ${best[fingering]}" | bc -l)" \
  "$(echo "${cpu[python]} / ${best[python]}" | bc -l)"
growth() { "$py" -c 'import json,sys; d=json.load(open(sys.argv[1])); print("n = %.3f /s at k = %.4f /mm" % (d.get("growth_rate_per_s") or float("nan"), d.get("k_c_per_mm") or float("nan")))' "$1" 2>/dev/null || echo "no growth rate"; }
[[ -n $stage_report ]] && { echo; echo "$stage_report"; }
echo "results: fingering $(growth "$work/a.json"); --rule column $(growth "$work/c.json"); Python: ${py_out#* dominant_m=}"
