#!/usr/bin/env bash
# Sets up a fresh machine, builds, and runs the whole test suite twice: once in the optimised CI
# build (warnings are errors) and once under AddressSanitizer + UndefinedBehaviorSanitizer.
# This is README's test command; .ci/run runs it verbatim.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)

echo "== build and test: ci (RelWithDebInfo, -Werror)"
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
ctest --preset ci -j "$jobs"

if [[ "${FINGERING_SKIP_SANITIZERS:-0}" != 1 ]]; then
  echo "== build and test: ci-asan (ASan + UBSan, -Werror)"
  cmake --preset ci-asan >/dev/null
  cmake --build --preset ci-asan -j "$jobs"
  ctest --preset ci-asan -j "$jobs"
fi
