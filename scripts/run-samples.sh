#!/usr/bin/env bash
# README's main command: sets up a fresh machine, builds the release preset, and runs the main
# analyses on data_samples/: theory, the image front end on the sample frames, the dump front end
# on the LIGGGHTS sample and on the generator's own sample, then the report. Outputs go to out/ (ignored by git).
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
echo
echo "== images: data_samples/frames (synthetic, truth in data_samples/frames/truth.json)"
# The sample's modes are box modes k = m/L with random phases (made before the side-wall basis
# existed), so it is analysed in the box basis; real beds between walls get --basis auto (wall).
"$bin" images data_samples/frames --px-per-mm 2 --fps 10 --roi 4,0,400,240 --max-k-per-mm 0.05 --basis box \
  --out out/images.h5 --summary out/images.json --force --quiet
/usr/bin/python3 -c 'import json; s=json.load(open("out/images.json")); print("k_c %.4g 1/mm, n(k_c) %.3f +- %.3f 1/s, onset %.2f s, eta %.3g Pa s (Eq. 12) / %.3g Pa s (fit)" % (s["k_c_per_mm"], s["growth_rate_per_s"], s["growth_rate_stderr_per_s"], s["onset_s"], s["eta_from_lambda_pa_s"], s["eta_from_dispersion_fit_pa_s"]))'
echo
echo "== dumps: data_samples/liggghts (a real LIGGGHTS run of a shaken layered bed)"
"$bin" dumps data_samples/liggghts/dump.vibrated.txt --dt 1e-5 \
  --contacts data_samples/liggghts/pair.vibrated.local --contact-layout "pos id force" \
  --wall-contacts data_samples/liggghts/wall.vibrated.local \
  --heavy-type 2 --light-type 1 --lambda-c-mm 20 \
  --out out/dumps.h5 --summary out/dumps.json --force
echo
echo "== dumps: data_samples/generated (the toolkit's own coupled generator, preset small: fingers grow)"
# Modes with lambda < 20 mm are the fingers' harmonics (data_samples/generated/README.md).
"$bin" dumps data_samples/generated/particles.h5 --heavy-type 2 --light-type 1 --max-k-per-mm 0.05 \
  --out out/generated.h5 --summary out/generated.json --force --quiet
/usr/bin/python3 -c 'import json; s=json.load(open("out/generated.json")); print("k_c %.4g 1/mm, n(k_c) %.3f +- %.3f 1/s, onset %.2f s, largest mode k %.4g 1/mm" % (s["k_c_per_mm"], s["growth_rate_per_s"], s["growth_rate_stderr_per_s"], s["onset_s"], s["dominant_k_per_mm"]))'
echo
echo "== report: figures and a self-contained HTML report of the three analyses"
"$bin" report out/images.h5 out/dumps.h5 out/generated.h5 --out out/report --force
