#!/usr/bin/env bash
# Builds the libFuzzer targets (build-fuzz/: clang, ASan + UBSan, only the SystemC-free libraries)
# and runs each for SECONDS (default 60) on a copy of its seed corpus, tests/fuzz/corpus/<target>/,
# which is left as it is. Prints executions per second and the corpus size per target; exits
# non-zero if a target crashed, leaked, timed out or ran out of memory (the input that did it is
# kept in build-fuzz/run/<target>/crashes/). docs/fuzzing.md.
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (targets: config calibration image pcap)
# BINOFEAT_FUZZ_SEED=N fixes libFuzzer's random seed (CI does, so that a run is reproducible; the
# default is a new seed each run, to explore).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(config calibration image pcap)
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number" >&2; exit 2 ;; esac

CC=clang CXX=clang++ cmake -S . -B build-fuzz -DBINOFEAT_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBINOFEAT_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"${BINOFEAT_FUZZ_BUILD_JOBS:-2}" >/dev/null

# Largest input per target: a config or a calibration is text of a few KB; images are capped so
# that one input never decodes for long (the target also caps their pixels).
declare -A max_len=([config]=8192 [calibration]=16384 [image]=65536 [pcap]=16384)
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:abort_on_error=0:symbolize=1"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-}:print_stacktrace=1:halt_on_error=1"

status=0
summary=()
for t in "${targets[@]}"; do
  [ -n "${max_len[$t]:-}" ] || { echo "fuzz.sh: unknown target '$t'" >&2; exit 2; }
  work=build-fuzz/run/$t
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/crashes"
  cp tests/fuzz/corpus/"$t"/* "$work/corpus/"
  seeds=$(find "$work/corpus" -type f | wc -l)
  rc=0
  ./build-fuzz/fuzz_"$t" "$work/corpus" -max_total_time="$seconds" -max_len="${max_len[$t]}" \
    -timeout=25 -rss_limit_mb=2048 -artifact_prefix="$work/crashes/" -print_final_stats=1 \
    ${BINOFEAT_FUZZ_SEED:+-seed="$BINOFEAT_FUZZ_SEED"} \
    >"$work/log.txt" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/log.txt" | tail -1)
  files=$(find "$work/corpus" -type f | wc -l)
  kb=$(find "$work/corpus" -type f -printf '%s\n' | awk '{ s += $1 } END { printf "%.1f", s / 1024 }')
  result=ok
  if [ "$rc" -ne 0 ]; then
    result="FAILED (exit $rc; $work/log.txt, inputs in $work/crashes/)"
    status=1
    echo "--- fuzz_$t failed; the end of its log:" >&2
    tail -n 40 "$work/log.txt" >&2
  fi
  summary+=("$(printf '%-18s %4ss %10s exec/s %12s runs   corpus %3s -> %5s files (%s KB)   %s' \
    "fuzz_$t" "$seconds" "${speed:-?}" "${runs:-?}" "$seeds" "$files" "$kb" "$result")")
done
printf '%s\n' "${summary[@]}" | tee build-fuzz/run/summary.txt
exit $status
