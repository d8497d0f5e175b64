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
# Every parser's fuzzer for 20,000 inputs (a few seconds each), on its seeds and the
# project's data files. A fixed seed and count make the inputs the same on every run,
# so that the outcome does not hang on the machine's speed; the long runs are
# tools/fuzz.sh SECONDS RUNS.
SENSABLE_FUZZ_SEED=1 bash tools/fuzz.sh 300 20000
