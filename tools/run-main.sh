#!/usr/bin/env bash
# Set-up, release build, then the main job on bundled data: the front-end benchmark
# on the visp-images-data mbt/cube frame and a textured image (table + JSON).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-debian.sh
cmake --preset release
cmake --build --preset release
mkdir -p out
./build/release/tools/sensable bench frontend --json out/frontend_bench.json "$@"
