#!/usr/bin/env bash
# Runs the benches behind the speed targets (issue 23, part 2), each against its
# baseline in the same run, one after the other, and keeps their printed tables and
# JSON in OUTDIR (default build/speed-table). Run it on an idle machine: every bench
# alternates ours and the baseline frame by frame, but other load still adds noise.
#   bash tools/speed-table.sh [OUTDIR]        after building the release preset
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/speed-table}
cli=build/release/tools/sensable
[ -x "$cli" ] || { echo "speed-table.sh: $cli is missing: cmake --preset release && cmake --build --preset release" >&2; exit 2; }
mkdir -p "$out"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}

run() {
  local name=$1
  shift
  echo "== $name: sensable $*" | tee "$out/$name.txt"
  "$cli" "$@" --json "$out/$name.json" 2>/dev/null | tee -a "$out/$name.txt"
}

uptime | tee "$out/load.txt"
run frontend bench frontend --sizes 1024x768 --frames 50
run track bench track --frames 60 --sizes 640x480
run track_sweep bench track --frames 20 --sizes 640x480 --no-cube --sweep 100,350,1000
run sift bench init --runs 15 --trials 0 --sizes 640x480 1024x768
run overhead bench overhead --frames 30
run access bench access --frames 50
uptime | tee -a "$out/load.txt"
echo "speed-table.sh: tables and JSON in $out"
