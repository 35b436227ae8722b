#!/usr/bin/env bash
# README's main command: sets up a fresh machine, builds the release preset, and runs the main
# analyses on data_samples/. Outputs go to out/ (ignored by git).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
bin=build/release/apps/fingering/fingering
mkdir -p out

echo "== theory: viscosity from the paper's characteristic wavelength (66.7 mm)"
"$bin" theory viscosity --lambda-mm 66.7
echo
echo "== theory: Eq. (8) dispersion curve with that viscosity"
eta=$("$bin" theory viscosity --lambda-mm 66.7 --json | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["eta_pa_s"])')
"$bin" theory dispersion --model eq8 --eta "$eta" --k-range-per-mm 0.005:0.1:20
