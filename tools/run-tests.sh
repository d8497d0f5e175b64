#!/usr/bin/env bash
# Set-up, release build, then the whole test suite on lavapipe with the Khronos
# validation layer on (any validation error fails the test that caused it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-debian.sh
cmake --preset release
cmake --build --preset release
# Lavapipe needs a runtime dir only to silence a warning; keep the run hermetic.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
ctest --preset release "$@"
