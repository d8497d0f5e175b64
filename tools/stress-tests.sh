#!/usr/bin/env bash
# The suite's determinism check: the whole test suite, run ROUNDS times (default 5)
# with `ctest -j2` while a CPU-burning process competes for the cores. A test whose
# outcome depends on the wall clock or on machine load fails here. Builds first (the
# release preset); exits non-zero if any round failed.
#   bash tools/stress-tests.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds="${1:-5}"
bash tools/setup-debian.sh
cmake --preset release
cmake --build --preset release
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"

# One busy loop per core: the two ctest jobs then share the machine with it.
burners=()
for _ in $(seq "$(nproc)"); do
  (while :; do :; done) &
  burners+=("$!")
done
trap 'kill "${burners[@]}" 2>/dev/null || true' EXIT

failed=0
for round in $(seq "$rounds"); do
  echo "stress: round $round of $rounds, $(nproc) busy loops beside ctest -j2"
  if ctest --preset release -j2 > "build/release/stress-round-$round.log" 2>&1; then
    echo "stress: round $round passed ($(grep -E 'tests passed' "build/release/stress-round-$round.log" | tail -1))"
  else
    failed=$((failed + 1))
    echo "stress: round $round FAILED; the log is build/release/stress-round-$round.log:"
    grep -E '\*\*\*Failed|Failed  |Timeout' "build/release/stress-round-$round.log" || true
  fi
done
echo "stress: $((rounds - failed)) of $rounds rounds passed"
[ "$failed" -eq 0 ]
