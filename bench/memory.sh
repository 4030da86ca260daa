#!/usr/bin/env bash
# Peak memory (RSS) of binofeat-sim against the number of frames, with and without a windowed
# trace: memory must stay flat in the run's length (issue 10: 5000 frames within 1.2x of 500).
# usage: bench/memory.sh [BUILD_DIR=build] [SHORT=500] [LONG=5000]
# Prints one row per run and the long / short ratios. Runs the paper preset on the built-in
# scene; the long run takes a few minutes.
set -euo pipefail
build=${1:-build}
short=${2:-500}
long=${3:-5000}
src=$(cd "$(dirname "$0")/.." && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
rss() {  # frames, extra args...: peak RSS in KB
  local n=$1
  shift
  /usr/bin/time -f "%M" -o "$out/rss" "$build/binofeat-sim" --quiet --config "$src/configs/paper.cfg" \
    --frames "$n" --out "$out/run" "$@" >/dev/null
  cat "$out/rss"
}
printf '%-28s %8s %12s\n' "run" "frames" "peak RSS MB"
declare -A kb
for variant in plain vcd; do
  args=()
  [ "$variant" = vcd ] && args=(--vcd --vcd-frames 2:3)
  for n in "$short" "$long"; do
    kb[$variant$n]=$(rss "$n" "${args[@]}")
    printf '%-28s %8d %12.1f\n' "$variant${args:+ ${args[*]}}" "$n" "$(awk "BEGIN{print ${kb[$variant$n]} / 1024}")"
  done
  printf '%-28s %8s %12.3f\n' "$variant: $long / $short" "" "$(awk "BEGIN{print ${kb[$variant$long]} / ${kb[$variant$short]}}")"
done
