#!/usr/bin/env bash
# The evaluation in one command: builds binofeat-eval and binofeat-sim if needed (Release), runs
# the accuracy evaluation into OUT/eval and a 10-frame paper-preset simulation with a VCD into
# OUT/sim, turns both into pictures and pages (tools/report.py) and writes OUT/index.html linking
# them. docs/report.md describes the files.
#   bash scripts/evaluate.sh OUT
# Environment: BINOFEAT_BUILD (build directory, default build), BINOFEAT_NO_BUILD=1 (use the
# programs already in the build directory), BINOFEAT_EVAL_ARGS (extra binofeat-eval options,
# e.g. --quick).
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: scripts/evaluate.sh OUT" >&2
  exit 2
fi
mkdir -p "$1"
out="$(cd "$1" && pwd)"
cd "$(dirname "$0")/.."
build="${BINOFEAT_BUILD:-build}"
py=/usr/bin/python3
t0=$SECONDS
step() { echo "== [$((SECONDS - t0)) s] $*"; }

if [ "${BINOFEAT_NO_BUILD:-0}" != 1 ]; then
  if ! grep -qs '^CMAKE_BUILD_TYPE:STRING=Release$' "$build/CMakeCache.txt"; then
    step "configure $build (Release)"
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
  fi
  step "build binofeat-eval and binofeat-sim"
  cmake --build "$build" -j2 --target binofeat-eval binofeat-sim
fi
for prog in binofeat-eval binofeat-sim; do
  if [ ! -x "$build/$prog" ]; then
    echo "evaluate.sh: $build/$prog not found" >&2
    exit 1
  fi
done

rm -rf "$out/eval" "$out/sim"
step "binofeat-eval --out $out/eval ${BINOFEAT_EVAL_ARGS:-}"
# shellcheck disable=SC2086  # the extra options are meant to split into words
"$build/binofeat-eval" --out "$out/eval" ${BINOFEAT_EVAL_ARGS:-}
step "binofeat-sim --config configs/paper.cfg --frames 10 --vcd --out $out/sim"
"$build/binofeat-sim" --config configs/paper.cfg --frames 10 --vcd --out "$out/sim" --quiet \
  >"$out/sim.log" 2>&1 || { cat "$out/sim.log" >&2; exit 1; }
step "reports"
"$py" tools/report.py eval "$out/eval"
"$py" tools/report.py run "$out/sim"

commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [ -n "$(git status --porcelain 2>/dev/null | head -1)" ]; then commit="$commit (with local changes)"; fi
thumbs() {  # thumbs DIR PNG...: linked thumbnails of the pictures that exist
  local d="$1" f
  shift
  for f in "$@"; do
    [ -f "$out/$d/$f" ] && echo "<a href=\"$d/$f\"><img src=\"$d/$f\" alt=\"$f\"></a>"
  done
  return 0
}
eval_pngs=()
for f in "$out"/eval/curve_*.png "$out"/eval/stereo_*.png "$out"/eval/repeatability.png \
         "$out"/eval/error_analysis.png; do
  [ -f "$f" ] && eval_pngs+=("$(basename "$f")")
done
cat >"$out/index.html" <<EOF
<!DOCTYPE html><html><head><meta charset="utf-8"><title>BinoFeat evaluation</title>
<style>body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em}
img{height:180px;border:1px solid #ddd;margin:4px}</style></head><body>
<h1>BinoFeat evaluation</h1>
<p>Commit $commit, $(date -u '+%Y-%m-%d %H:%M UTC'), $((SECONDS - t0)) s.</p>
<h2><a href="eval/report.html">Accuracy: binofeat-eval</a></h2>
<p>Recall vs 1-precision of trace matching, stereo precision and recall with and without the
parallel check, repeatability, the fixed-point error analysis and match pictures.</p>
<p>$(thumbs eval "${eval_pngs[@]}")</p>
<h2><a href="sim/report.html">Performance: binofeat-sim, configs/paper.cfg, 10 frames</a></h2>
<p>Schedule of the stages (paper Figure 4), buffer occupancy, DDR bandwidth, latency, fps.</p>
<p>$(thumbs sim timeline.png buffers.png ddr_bandwidth.png latency.png)</p>
</body></html>
EOF
step "done: $out/index.html"
if [ $((SECONDS - t0)) -ge 600 ]; then
  echo "evaluate.sh: warning: took $((SECONDS - t0)) s, over the ten-minute budget" >&2
fi
