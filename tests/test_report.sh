#!/usr/bin/env bash
# Tests tools/report.py: builds a fake binofeat-eval directory (and, given a real
# binofeat-sim --out directory as $1, a copy of it) in a temporary directory, runs both
# subcommands and checks that every picture and report.html exist and are non-empty, that
# missing optional inputs become notes, and that a missing directory or stats.json fails
# with one line on stderr and exit status 1. Last line: "N passed, M failed".
#   bash tests/test_report.sh [SIM_RUN_DIR]
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
py=/usr/bin/python3
report="$here/tools/report.py"
tmp="$(mktemp -d /tmp/test_report.XXXXXX)"
trap '[ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
pass=0
fail=0

check() {  # check DESCRIPTION COMMAND...
  local what="$1"
  shift
  if "$@" >/dev/null 2>&1; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: $what"
  fi
}
nonempty() { [ -s "$1" ]; }
png() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]; }
has() { grep -q -- "$2" "$1"; }
fails_one_line() {  # fails_one_line CMD...: exit 1 and exactly one line on stderr
  local rc=0
  "$@" >/dev/null 2>"$tmp/err" || rc=$?
  [ "$rc" -eq 1 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ]
}

# --- a fake evaluation directory, in the format binofeat-eval writes (docs/report.md) -------
ev="$tmp/eval"
mkdir -p "$ev/images"
"$py" - "$ev" <<'EOF'
import csv, json, os, sys
import numpy as np
import cv2
d = sys.argv[1]
rng = np.random.default_rng(7)
methods = ["fixed", "float", "ORB", "SIFT", "AKAZE", "BRISK"]
for k, cond in enumerate(["bikes", "boat", "wall", "ubc"]):
    with open(os.path.join(d, f"curves_{cond}.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["method", "threshold", "recall", "one_minus_precision", "correct", "false",
                    "correspondences"])
        for m_i, m in enumerate(methods):
            for t in range(8, 65, 8):
                corr, n = 400, int(30 + 5 * t + 20 * m_i)
                correct = int(min(corr, n) * (0.95 - 0.04 * m_i - 0.1 * k) * (1 - t / 150))
                false = n - correct
                w.writerow([m, t, correct / corr, false / n, correct, false, corr])
            w.writerow([m, 0, 0, "null", 0, 0, 400])  # no match at all: precision undefined
for ds in ("aloe", "teddy"):
    with open(os.path.join(d, f"stereo_{ds}.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["method", "parallel_check", "precision", "recall", "matches", "correct"])
        for m_i, m in enumerate(methods):
            for pc in (0, 1):
                prec = 0.99 - 0.01 * m_i if pc else 0.7 - 0.05 * m_i
                rec = 0.5 - 0.04 * m_i - (0.02 if pc else 0)
                n = 500 - 40 * m_i
                w.writerow([m, pc, prec, rec, n, int(n * prec)])
        w.writerow(["empty", 0, "null", 0, 0, 0])  # a method without matches
with open(os.path.join(d, "repeatability.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["condition", "method", "repeatability", "keypoints"])
    for k, cond in enumerate(["bikes", "boat", "wall", "ubc"]):
        for m_i, m in enumerate(methods):
            w.writerow([cond, m, 0.8 - 0.1 * k - 0.03 * m_i, 900 - 100 * m_i])
with open(os.path.join(d, "error_analysis.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["variant", "response_frac_bits", "keypoint_agreement",
                "descriptor_bit_agreement", "recall_fixed", "recall_float", "precision_fixed",
                "precision_float"])
    for b in (2, 4, 6, 8, 10):
        a = 1 - 0.5 ** b
        w.writerow([f"frac{b}", b, a, 0.99 + 0.01 * a, 0.5 * a, 0.5, 0.9 * a, 0.9])
base = cv2.GaussianBlur((rng.random((240, 320)) * 255).astype(np.uint8), (7, 7), 2)
cv2.imwrite(os.path.join(d, "images", "a.png"), base)
cv2.imwrite(os.path.join(d, "images", "b.png"), np.roll(base, 12, axis=1))
with open(os.path.join(d, "pairs.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["name", "kind", "image0", "image1"])
    w.writerow(["bikes12", "trace", "images/a.png", "images/b.png"])
    w.writerow(["aloe", "stereo", "images/a.png", "images/b.png"])
    w.writerow(["nomatches", "stereo", "images/a.png", "images/b.png"])
for name in ("bikes12", "aloe"):
    with open(os.path.join(d, f"matches_{name}.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["method", "x0", "y0", "x1", "y1", "correct"])
        for m in ("fixed", "ORB"):
            for _ in range(60):
                x, y = rng.uniform(20, 300), rng.uniform(20, 220)
                ok = rng.random() < 0.8
                dx = 12 if ok else rng.uniform(-40, 40)
                w.writerow([m, x, y, x + dx, y + (0 if ok else rng.uniform(-20, 20)), int(ok)])
with open(os.path.join(d, "summary.json"), "w") as f:
    json.dump({"images": 12, "recall": {"fixed": 0.41, "float": 0.42},
               "conditions": ["bikes", "boat"]}, f)
EOF

check "eval: report.py eval exits 0" "$py" "$report" eval "$ev"
for f in report.html curve_bikes.png curve_boat.png curve_wall.png curve_ubc.png \
         stereo_aloe.png stereo_teddy.png repeatability.png error_analysis.png \
         pair_bikes12_fixed.png pair_bikes12_ORB.png pair_aloe_fixed.png pair_aloe_ORB.png; do
  case "$f" in
    *.png) check "eval: $f is a non-empty PNG" png "$ev/$f"
           check "eval: report.html references $f" has "$ev/report.html" "src=\"$f\"" ;;
    *) check "eval: $f non-empty" nonempty "$ev/$f" ;;
  esac
done
check "eval: summary.json shown" has "$ev/report.html" "recall.fixed"
check "eval: missing matches file noted" has "$ev/report.html" "matches_nomatches.csv not found"

# An evaluation directory with nothing in it: a page of notes, no failure.
mkdir -p "$tmp/eval_empty"
check "eval: empty directory exits 0" "$py" "$report" eval "$tmp/eval_empty"
check "eval: empty directory page" nonempty "$tmp/eval_empty/report.html"
check "eval: empty directory notes summary.json" has "$tmp/eval_empty/report.html" \
  "summary.json not found"
# A broken CSV becomes a note, the rest of the page is still written.
mkdir -p "$tmp/eval_bad"
printf 'method,threshold\nfixed,3\n' >"$tmp/eval_bad/curves_bad.csv"
check "eval: bad CSV exits 0" "$py" "$report" eval "$tmp/eval_bad"
check "eval: bad CSV noted" has "$tmp/eval_bad/report.html" "curves_bad.csv skipped"

# --- error handling ---------------------------------------------------------------------------
check "missing DIR: exit 1, one line" fails_one_line "$py" "$report" run "$tmp/nonexistent"
check "missing eval DIR: exit 1, one line" fails_one_line "$py" "$report" eval "$tmp/nonexistent"
mkdir -p "$tmp/no_stats"
check "missing stats.json: exit 1, one line" fails_one_line "$py" "$report" run "$tmp/no_stats"
echo '{"fps": ' >"$tmp/no_stats/stats.json"
check "broken stats.json: exit 1, one line" fails_one_line "$py" "$report" run "$tmp/no_stats"
check "bad usage: non-zero exit" bash -c "! '$py' '$report' frobnicate '$tmp'"

# --- a real simulator run ---------------------------------------------------------------------
if [ $# -ge 1 ] && [ -f "$1/stats.json" ]; then
  run="$tmp/run"
  mkdir -p "$run"
  cp "$1/stats.json" "$1/stats_schema.json" "$run/"
  [ -f "$1/trace.vcd" ] && cp "$1/trace.vcd" "$run/"
  check "run: report.py run exits 0" "$py" "$report" run "$run"
  for f in report.html timeline.png buffers.png ddr_bandwidth.png latency.png; do
    case "$f" in
      *.png) check "run: $f is a non-empty PNG" png "$run/$f"
             check "run: report.html references $f" has "$run/report.html" "src=\"$f\"" ;;
      *) check "run: $f non-empty" nonempty "$run/$f" ;;
    esac
  done
  check "run: summary has fps" has "$run/report.html" "fps"
  check "run: summary has latency" has "$run/report.html" "latency mean"
  # The units and meanings come from the run's stats_schema.json (binofeat-sim --list-stats).
  check "run: a counter says what it counts" has "$run/report.html" \
    "camera frames that reached the frame buffers"
  check "run: the buffer table has units" has "$run/report.html" "<td>lines</td>"
  for w in status exit_fps bottleneck steady_state "latency p50" "latency p95" "latency p99" \
           "window utilisation" "rate fps" "capacity fps" "stalled cycles" feature_extractor \
           match_executor; do
    check "run: report.html shows $w" has "$run/report.html" "$w"
  done
  for old in rectify_L extract_L '>match<'; do
    check "run: report.html has no old stage name $old" bash -c "! grep -q -- '$old' '$run/report.html'"
  done
  # The same run as if it had stopped early: no frame done, nothing measured. The page is still
  # written; the pictures that need finished frames become notes.
  mkdir -p "$tmp/run_stopped"
  "$py" - "$1/stats.json" "$tmp/run_stopped/stats.json" <<'PYEOF'
import json, sys
s = json.load(open(sys.argv[1]))
s.update(status="unsustainable", reason="stopped early (test)", fps=0.0, exit_fps=0.0,
         bottleneck=None, measured_at=None, steady_state=False, frame_period_cycles=0.0,
         not_steady_because=["fewer than two frames left the SoC"], latency_cycles={"samples": 0},
         frames_processed=0, frames_in_flight=len(s.get("frames", [])))
for f in s.get("frames", []):
    f.update(done=False, done_cycle=None, latency_cycles=None)
json.dump(s, open(sys.argv[2], "w"))
PYEOF
  check "stopped run: exits 0" "$py" "$report" run "$tmp/run_stopped"
  check "stopped run: page" nonempty "$tmp/run_stopped/report.html"
  check "stopped run: status shown" has "$tmp/run_stopped/report.html" "unsustainable"
  check "stopped run: latency.png skipped with a note" has "$tmp/run_stopped/report.html" \
    "latency.png skipped"
  if [ -f "$run/trace.vcd" ]; then
    # The same run without its VCD: buffers.png falls back to stats.json, with a note.
    mkdir -p "$tmp/run_novcd"
    cp "$1/stats.json" "$tmp/run_novcd/"
    check "run without VCD: exits 0" "$py" "$report" run "$tmp/run_novcd"
    check "run without VCD: buffers.png" png "$tmp/run_novcd/buffers.png"
    check "run without VCD: noted" has "$tmp/run_novcd/report.html" "trace.vcd not found"
  fi
else
  echo "SKIP: run part (pass a binofeat-sim --out directory with stats.json as \$1)"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
