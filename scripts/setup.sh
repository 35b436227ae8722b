#!/usr/bin/env bash
# Installs the Debian packages fingering needs that are missing on this machine.
# Idempotent: prints nothing and changes nothing when everything is present.
# Usage: scripts/setup.sh            (build, test and report dependencies)
#        scripts/setup.sh --bench    (also the Python peers used by bench/)
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # libraries (find_package / pkg-config in CMakeLists.txt)
  libopencv-dev libfftw3-dev libgsl-dev libnlopt-cxx-dev libhdf5-dev libeigen3-dev
  libcli11-dev nlohmann-json3-dev libgtest-dev zlib1g-dev libzstd-dev libjpeg-dev
  libtomlplusplus-dev
  # the fuzz build (scripts/fuzz.sh): clang with libFuzzer and the sanitizer runtimes, and
  # LLVM's OpenMP runtime (clang's -fopenmp links libomp; lib/dem uses OpenMP)
  clang libomp-dev
  # the format check of scripts/test.sh (.clang-format)
  clang-format
  # pgrep, for the test that no report child outlives its parent
  procps
  # the external DEM engine whose dumps we read and whose decks we export
  liggghts
  # the paper workflow (scripts/reproduce-paper.sh, workflows/paper): Snakemake 7
  snakemake
  # report scripts (run under Debian's /usr/bin/python3)
  python3 python3-matplotlib python3-h5py python3-numpy
  # the Python package (python/, docs/python.md), its notebooks' test (examples/), the venv of
  # the install test, and the man page of `cmake --install`
  pybind11-dev python3-pybind11 python3-nbclient python3-nbformat python3-ipykernel python3-venv
  help2man
)
if [[ "${1:-}" == "--bench" ]]; then
  packages+=(python3-opencv python3-scipy python3-pandas hyperfine time bc)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
[[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done" >&2
