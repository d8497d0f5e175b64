#!/usr/bin/env bash
# Set-up, release build, then the whole test suite on lavapipe with the Khronos
# validation layer on (any validation error fails the test that caused it), then a
# few seconds of each parser's fuzzer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-debian.sh
cmake --preset release
cmake --build --preset release
# Lavapipe needs a runtime dir only to silence a warning; keep the run hermetic.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
ctest --preset release "$@"
# Every parser's fuzzer for a few seconds, on its seeds and the project's data files
# (the long runs are tools/fuzz.sh SECONDS).
bash tools/fuzz.sh "${SENSABLE_FUZZ_SECONDS:-5}"
