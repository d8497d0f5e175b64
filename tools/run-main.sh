#!/usr/bin/env bash
# Set-up, release build, then the main job on bundled data: the benchmark suite
# bench/suites/default.yaml (ours beside ViSP; report and summary in out/bench), the
# tracker on the real visp-images-data mbt/cube sequence (poses, overlay frames,
# report in out/), then the front-end benchmark on its frame and a textured image.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup-debian.sh
cmake --preset release
cmake --build --preset release
mkdir -p out
mbt=/usr/share/visp-images-data/ViSP-images/mbt
./build/release/tools/sensable bench run bench/suites/default.yaml -o out/bench
rm -rf out/cube_overlay out/cube_poses.txt
./build/release/tools/sensable track --model "$mbt/cube.cao" --init-pose "$mbt/cube.0.pos" --camera "$mbt/cube.xml" \
  --images "$mbt/cube/image%04d.pgm" --poses-out out/cube_poses.txt --overlay out/cube_overlay --report out/cube_track.json
./build/release/tools/sensable bench frontend --json out/frontend_bench.json "$@"
