#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, the `fuzz` preset: clang with ASan and
# UBSan) and runs each for SECONDS (default 60), or until it has made RUNS
# executions if that comes first, two at a time. The corpus of each
# target starts from its seeds (tests/fuzz/seeds/TARGET), the project's own data files
# of that format and the bundled ViSP sequence's; it grows in build/fuzz/corpus/TARGET
# and is kept between runs. A crash, leak, UB report or stray exception stops the
# target with the input saved in build/fuzz/findings/TARGET; the script then exits 1.
# Prints one line per target: executions, corpus size, verdict.
#   bash tools/fuzz.sh [SECONDS [RUNS]]      needs tools/setup-debian.sh's clang
#   SENSABLE_FUZZ_TARGETS="camera suite" bash tools/fuzz.sh 600    some targets only
#   SENSABLE_FUZZ_SEED=1 bash tools/fuzz.sh 120 20000    the same inputs on every run (CI)
#   SENSABLE_FUZZ_MAX_LEN=65536 bash tools/fuzz.sh 600    longer inputs (default 8192 bytes)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
runs=${2:--1}
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: SECONDS: '$seconds': expected a whole number of seconds" >&2; exit 2 ;; esac
case "$runs" in -1) ;; '' | *[!0-9]*) echo "fuzz.sh: RUNS: '$runs': expected a whole number of executions" >&2; exit 2 ;; esac

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

visp=/usr/share/visp-images-data/ViSP-images
work=build/fuzz
# SENSABLE_FUZZ_TARGETS="camera suite" runs only those.
# Inputs up to 8 KiB by default: the largest real file of any format here is under
# 3 KiB, and libFuzzer's growing length limit otherwise drifts towards 64 KiB inputs
# whose parse takes several times longer: a long run slowed to a sixth of its
# starting rate.
max_len=${SENSABLE_FUZZ_MAX_LEN:-8192}
case "$max_len" in '' | *[!0-9]*) echo "fuzz.sh: SENSABLE_FUZZ_MAX_LEN: '$max_len': expected a whole number of bytes" >&2; exit 2 ;; esac
read -r -a targets <<<"${SENSABLE_FUZZ_TARGETS:-cao wrl gltf camera pose suite walk_scenario robot colour_classes scene tracker_config}"

# The files of each format the project and its data already have.
data_files() {
  case "$1" in
    cao) ls "$visp"/mbt/*.cao 2>/dev/null ;;
    wrl) ls "$visp"/mbt/*.wrl 2>/dev/null ;;
    camera) ls "$visp"/mbt/*.xml 2>/dev/null ;;
    pose) ls "$visp"/mbt/*.pos 2>/dev/null ;;
    suite) ls bench/suites/*.yaml ;;
    walk_scenario) ls scenes/walk/*.yaml ;;
    robot) ls robots/*.yaml ;;
    scene) ls scenes/*.json ;;
    tracker_config) ls tools/tracker_defaults.yaml ;;
  esac
}

fuzz_one() {
  local target=$1 corpus=$work/corpus/$1 findings=$work/findings/$1 log=$work/logs/$1.log
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  [ -d "tests/fuzz/seeds/$target" ] && cp -n tests/fuzz/seeds/"$target"/* "$corpus"/ 2>/dev/null || true
  local f
  for f in $(data_files "$target"); do cp -n "$f" "$corpus"/ 2>/dev/null || true; done
  # TMPDIR: the targets write each input to a file there; one folder per target,
  # in memory where /dev/shm allows (three times the executions of a disk).
  local tmp
  if [ -w /dev/shm ]; then tmp=$(mktemp -d -p /dev/shm); else tmp=$(mktemp -d); fi
  local status=0
  # libFuzzer purges the allocator every second once RSS passes half of -rss_limit_mb.
  # The YAML targets pass 1 GiB (ASan's quarantine, caches and stack records) after
  # about 600,000 inputs; with a 2 GiB limit the purges' page faults then cut the rate
  # from 1,100 to 430 a second, so the limit is 8 GiB. ASan records 10 frames per
  # allocation instead of 30: recording stacks took 13-20 % of the time, and ten
  # frames still name the allocation site.
  TMPDIR=$tmp ASAN_OPTIONS=detect_leaks=1:malloc_context_size=10 UBSAN_OPTIONS=print_stacktrace=1 \
    "$work/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -runs="$runs" -seed="${SENSABLE_FUZZ_SEED:-0}" -max_len="$max_len" -timeout=10 -rss_limit_mb=8192 \
    -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1 || status=$?
  rm -rf "$tmp"
  local execs units
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  units=$(ls "$corpus" | wc -l)
  if [ "$status" -eq 0 ]; then
    printf '%-16s %12s executions  %6s inputs in the corpus  ok\n' "$target" "${execs:-?}" "$units"
  else
    printf '%-16s %12s executions  %6s inputs in the corpus  FAILED (exit %s): %s\n' "$target" "${execs:-?}" "$units" "$status" "$log"
    grep -m 3 -E "ERROR|runtime error|fuzz:" "$log" | sed 's/^/    /'
    return 1
  fi
}

# Two at a time; the next target starts as soon as either one ends.
failed=0
running=0
for target in "${targets[@]}"; do
  if [ "$running" -ge 2 ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
  fuzz_one "$target" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
if [ "$failed" -ne 0 ]; then
  echo "fuzz.sh: a target failed; the inputs are under $work/findings (add each to tests/fuzz/regressions/TARGET)"
  exit 1
fi
echo "fuzz.sh: every target ran without a finding (${seconds} s or ${runs/#-1/unlimited} executions each, whichever came first)"
