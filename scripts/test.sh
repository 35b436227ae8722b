#!/usr/bin/env bash
# Sets up a fresh machine, checks the C++ formatting (.clang-format), builds, and runs the whole
# test suite twice: once in the optimised CI
# build (warnings are errors) and once under AddressSanitizer + UndefinedBehaviorSanitizer; then
# builds the libFuzzer targets (clang) and runs each for 1e5 inputs (scripts/fuzz.sh).
# This is README's test command; .ci/run runs it verbatim.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc)

echo "== format: clang-format --dry-run --Werror on every tracked C++ file"
git ls-files -z '*.cpp' '*.hpp' | xargs -0 clang-format --dry-run --Werror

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

if [[ "${FINGERING_SKIP_FUZZ:-0}" != 1 ]]; then
  echo "== fuzz: libFuzzer + ASan + UBSan, 1e5 inputs per target (scripts/fuzz.sh)"
  bash scripts/fuzz.sh 100000 600
fi
