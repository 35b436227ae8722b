#!/usr/bin/env bash
# Reproduce Liu et al.'s figures with the toolkit's own generator, in one command
# (docs/paper-reproduction.md; the workflow is workflows/paper/Snakefile).
#
#   scripts/reproduce-paper.sh --scale tiny|small|paper --out DIR [--slurm] [--cores N]
#                              [--bin FINGERING] [-- any snakemake option]
#
#   --scale   tiny: every rule in minutes (CI); small: the reduced-scale reproduction (aimed at <= 2 h on
#             2 cores); paper: the paper's sizes (a cluster)
#   --out     the folder of the runs, results, DIR/paper_comparison.json and DIR/report/index.html
#   --slurm   submit each rule with sbatch (workflows/profiles/slurm; edit its config.yaml for
#             your partition and account)
#   --cores   local cores (default: all)
#   --bin     the fingering executable (default: $FINGERING_BIN, else `fingering` on PATH, else
#             the build tree's build/release or build/ci)
#
# A second invocation redoes nothing that is complete; a killed run resumes from its checkpoint
# (`fingering simulate --resume`). `-- --dry-run` lists what is left. Bad input (an unknown scale,
# a DIR made with another scale or with other parameters, no snakemake, --slurm without sbatch):
# one line, exit 2, nothing started.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
me="reproduce-paper.sh"
die() { echo "$me: error: $*" >&2; exit 2; }

scale="" out="" slurm=0 cores="" bin="${FINGERING_BIN:-}"
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scale) [[ $# -ge 2 ]] || die "--scale needs a value (tiny, small or paper)"; scale=$2; shift 2 ;;
    --out) [[ $# -ge 2 ]] || die "--out needs a folder"; out=$2; shift 2 ;;
    --slurm) slurm=1; shift ;;
    --cores) [[ $# -ge 2 ]] || die "--cores needs a number"; cores=$2; shift 2 ;;
    --bin) [[ $# -ge 2 ]] || die "--bin needs the fingering executable"; bin=$2; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    *) die "unknown argument '$1' (expected --scale, --out, --slurm, --cores, --bin, or -- before snakemake options)" ;;
  esac
done
[[ -n "$scale" ]] || die "--scale is required (tiny, small or paper)"
case "$scale" in tiny|small|paper) ;; *) die "--scale '$scale' is unknown (expected tiny, small or paper)" ;; esac
[[ -n "$out" ]] || die "--out DIR is required"
[[ -z "$cores" || "$cores" =~ ^[1-9][0-9]*$ ]] || die "--cores '$cores' is not a positive whole number"
snakemake=${SNAKEMAKE:-snakemake}  # the snakemake to run (env SNAKEMAKE; tests name a missing one)
command -v "$snakemake" >/dev/null || die "snakemake is not installed (Debian: apt-get install snakemake, or run scripts/setup.sh)"
sbatch=${SBATCH:-sbatch}  # likewise (env SBATCH)
if [[ $slurm == 1 ]] && ! command -v "$sbatch" >/dev/null; then
  die "--slurm: sbatch is not on PATH (run on a Slurm login node, or leave out --slurm to run here)"
fi
if [[ -z "$bin" ]]; then
  if command -v fingering >/dev/null; then bin=$(command -v fingering)
  else
    for b in "$repo/build/release/apps/fingering/fingering" "$repo/build/ci/apps/fingering/fingering"; do
      [[ -x "$b" ]] && { bin=$b; break; }
    done
  fi
fi
[[ -n "$bin" && -x "$bin" ]] || die "no fingering executable (build it: cmake --preset release && cmake --build --preset release; or give --bin or FINGERING_BIN)"
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")

scales="$repo/workflows/paper/scales"
# The parameters that make a DIR: the scale's files, the paper's values and the presets as this
# executable prints them. A DIR made with other parameters is refused (its runs would be mixed).
params=$( { cat "$scales/$scale.yaml" "$scales/"*.toml "$repo/data/paper/liu.json";
            "$bin" simulate --print-config --preset small; "$bin" simulate --print-config --preset paper; } \
          | sha256sum | cut -c1-16)
stamp="$out/.reproduce-paper"
if [[ -e "$out" ]]; then
  [[ -d "$out" ]] || die "--out $out exists and is not a folder"
  if [[ -f "$stamp" ]]; then
    read -r old_scale old_params < "$stamp" || true
    [[ "$old_scale" == "$scale" ]] || die "$out was made with --scale $old_scale, not $scale (use another --out)"
    [[ "$old_params" == "$params" ]] || die "$out was made with other parameters ($old_params, now $params: another commit's scales, paper values or presets); use another --out"
  elif [[ -n "$(ls -A "$out")" ]]; then
    die "--out $out is not empty and was not made by $me (use an empty or new folder)"
  fi
fi
mkdir -p "$out"
[[ -f "$stamp" ]] || echo "$scale $params" > "$stamp"

args=(--snakefile "$repo/workflows/paper/Snakefile" --directory "$out"
      --configfile "$scales/$scale.yaml" --config "repo=$repo" "bin=$bin"
      --rerun-triggers mtime)
if [[ $slurm == 1 ]]; then
  args+=(--profile "$repo/workflows/profiles/slurm")
else
  args+=(--cores "${cores:-$(nproc)}")
fi
exec "$snakemake" "${args[@]}" "${extra[@]}"
