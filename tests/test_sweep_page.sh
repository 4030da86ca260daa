#!/usr/bin/env bash
# Tests the sweep page (tools/report.py sweep, docs/report.md) in a real browser: three sweeps
# made by hand from two binofeat-sim runs (results.json as an object with goals in explore's
# form, an answer, a degraded, a failed, an unsustainable and an interrupted point, with
# --reports; the same with no answer and its reason and goals as text; the old plain array) and a
# small real sweep of binofeat-explore (two points, three frames). Each page is rendered by
# headless Chromium at 1400x900: from the rendered DOM (a copy of the page with a checking script
# added) the table (a row per point, the status colours, the loss columns, one number format per
# column, a sticky header, no sideways scrolling, links), the answer at the top and every image
# (naturalWidth > 0) are checked; the page itself must log nothing on the console; a screenshot
# must not be blank. Two twins prove the checks catch a broken image and a script error.
# Skipped (exit 0, "SKIPPED: ...") only if Chromium cannot start.
#   bash tests/test_sweep_page.sh [BUILD_DIR]      KEEP=1 keeps the temporary folder
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$here/build}" && pwd)"
py=/usr/bin/python3
report="$here/tools/report.py"
browser="${CHROMIUM:-chromium}"
tmp="$(mktemp -d /tmp/test_sweep_page.XXXXXX)"
trap '[ -n "${KEEP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"' EXIT
pass=0
fail=0

check() {  # check DESCRIPTION COMMAND...
  local what="$1"
  shift
  if "$@" >"$tmp/check.out" 2>&1; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL: $what"
    sed 's/^/    /' "$tmp/check.out" | head -20
  fi
}

# chrome LOG ARGS...: headless Chromium with a profile of its own, its log (console messages
# included: Debian 12's chromium prints them as "INFO:CONSOLE(...)" lines) in LOG.
chrome() {
  local log="$1"
  shift
  timeout 120 "$browser" --headless --no-sandbox --disable-gpu --user-data-dir="$tmp/profile" \
    --no-first-run --enable-logging=stderr --v=0 --window-size=1400,900 "$@" 2>"$log"
}

# --- can Chromium start? ------------------------------------------------------------------------
echo '<!DOCTYPE html><html><body><p id="alive">alive</p></body></html>' >"$tmp/alive.html"
if ! command -v "$browser" >/dev/null 2>&1; then
  echo "SKIPPED: $browser not installed (scripts/setup.sh installs Debian's chromium)"
  exit 0
fi
if ! chrome "$tmp/alive.log" --dump-dom "file://$tmp/alive.html" 2>/dev/null | grep -q 'id="alive"'; then
  echo "SKIPPED: $browser cannot start: $(grep -v -e dbus -e 'unexpected operator' "$tmp/alive.log" | tail -1)"
  exit 0
fi

# --- two binofeat-sim runs: the points of three sweeps made by hand ------------------------------
# (rows as binofeat-explore writes them, docs/explore.md; the runs made ok and lossless and four
# made-up points added, so that what the page must show does not depend on binofeat-explore's or
# binofeat-sim's state)
mkdir -p "$tmp/runs"
for n in 1 2; do
  check "sim: me.cores=$n runs" "$build/binofeat-sim" --quiet --config "$here/configs/paper.cfg" \
    --set me.cores=$n --set algo.max_records=4096 --frames 3 --out "$tmp/runs/me.cores=$n"
done
"$py" - "$tmp" >"$tmp/fixture.log" 2>&1 <<'EOF'
import copy, json, os, shutil, sys
tmp = sys.argv[1]
real = []
for i, n in enumerate((1, 2)):
    src = os.path.join(tmp, "runs", f"me.cores={n}")
    s = json.load(open(os.path.join(src, "stats.json")))
    sec = s["simulated_cycles"] / (s["config"]["soc.pl_clock_mhz"] * 1e6)
    r = {"point": f"{i:04d}_me.cores={n}", "me.cores": float(n), "exit_code": 0, "status": "ok",
         "reason": f"{s['frames_processed']} frames processed", "fps": s["fps"],
         "exit_fps": s["exit_fps"], "bottleneck": s["bottleneck"],
         "steady_state": s["steady_state"], "frames_processed": s["frames_processed"],
         "matches": s.get("matches"), "latency_p50_cycles": s["latency_cycles"]["p50"],
         "latency_p99_cycles": s["latency_cycles"]["p99"]}
    r.update({f"drops.{k}": 0 for k in s["drops"]})
    r["ddr.MBps"] = (s["ddr"]["bytes_read"] + s["ddr"]["bytes_written"]) / sec / 1e6
    r.update({f"resources.{k}": v for k, v in s["resources"]["total"].items()})
    real.append((src, r))
base = real[-1][1]

def sweep(name, extra_points):
    d = os.path.join(tmp, name)
    os.makedirs(os.path.join(d, "points"))
    rows = []
    for src, r in real:
        shutil.copytree(src, os.path.join(d, "points", r["point"]))
        rows.append(dict(r))
    for i, (cores, kw) in enumerate(extra_points):
        r = copy.deepcopy(base)
        r.update({"point": f"{len(real) + i:04d}_me.cores={cores}", "me.cores": float(cores)}, **kw)
        p = os.path.join(d, "points", r["point"])
        os.makedirs(p)
        shutil.copy(os.path.join(real[-1][0], "config.cfg"), p)
        rows.append(r)
    return d, rows

none_ = {k: None for k in ("fps", "exit_fps", "bottleneck", "latency_p50_cycles",
                           "latency_p99_cycles", "ddr.MBps", "resources.lut", "resources.bram",
                           "resources.dsp", "resources.ff")}
extra = [(4, {"status": "degraded", "reason": "lost data: 14745 key-point records (multi buffer full)",
              "drops.records": 14745, "drops.results": 3, "resources.lut": 40000}),
         (8, dict(none_, status="failed", exit_code=2,
                  reason="binofeat-sim: error: parameter 'me.cores': out of range")),
         (16, {"status": "unsustainable", "reason": "the multi buffer never drained", "fps": 40.5,
               "resources.lut": 90000}),
         (32, dict(none_, status="interrupted", exit_code=130, reason="stopped by SIGINT"))]
goals = [{"goal": "fps>=90", "figure": "fps", "op": ">=", "value": 90.0},  # as explore writes them
         {"goal": "latency_cycles.p99<=2000000", "figure": "latency_cycles.p99", "op": "<=",
          "value": 2000000.0}]
d, rows = sweep("answer", extra)
ans = min((r for r in rows if r["status"] == "ok"), key=lambda r: r["resources.lut"])
json.dump({"points": rows, "goals": goals, "minimize": "resources.lut",
           "answer": {"point": ans["point"], "values": {"me.cores": ans["me.cores"]},
                      "figures": {"fps": ans["fps"], "resources.lut": ans["resources.lut"]}},
           "answer_reason": ""}, open(os.path.join(d, "results.json"), "w"), indent=1)
d, rows = sweep("noanswer", extra[:2])
json.dump({"points": rows, "goals": ["fps>=500"], "minimize": None, "answer": None,
           "answer_reason": "no point meets every goal: nearest 0001_me.cores=2 missed fps>=500"},
          open(os.path.join(d, "results.json"), "w"))
d, rows = sweep("array", extra[:1])
json.dump(rows, open(os.path.join(d, "results.json"), "w"))
EOF
if [ $? -ne 0 ]; then
  cat "$tmp/fixture.log"
  echo "FAIL: the hand-made sweeps could not be made from the two runs"
  echo "$pass passed, $((fail + 1)) failed"
  exit 1
fi
check "answer: report.py sweep --reports exits 0 and counts the reports" bash -c \
  "'$py' '$report' sweep '$tmp/answer' --reports | grep -q ', 2 run reports'"
for p in 0000_me.cores=1 0001_me.cores=2; do
  check "answer: run report of $p" test -s "$tmp/answer/points/$p/report.html"
done
for s in noanswer array; do
  check "$s: report.py sweep exits 0" "$py" "$report" sweep "$tmp/$s"
done
check "report.py sweep: an unknown flag is exit 2" bash -c "'$py' '$report' sweep '$tmp/array' --bogus; [ \$? -eq 2 ]"
check "report.py run: --reports is exit 2" bash -c "'$py' '$report' run '$tmp/runs/me.cores=1' --reports; [ \$? -eq 2 ]"

# --- a real small sweep: binofeat-explore draws its page, then every point's run report ----------
pages="answer noanswer array"
check "explore: a two-point sweep runs" "$build/binofeat-explore" --config "$here/configs/paper.cfg" \
  --set algo.max_records=4096 --sweep me.cores=1,2 --frames 3 --jobs 2 --out "$tmp/real"
if [ -f "$tmp/real/results.json" ]; then
  check "real: report.py sweep --reports" bash -c \
    "'$py' '$report' sweep '$tmp/real' --reports | grep -q ', 2 run reports'"
  pages="real $pages"
fi

# The checking script: added before </body> of a copy of the page, in the same folder (so the
# pictures' relative paths hold); it writes what the browser rendered into <pre id="page-check">.
cat >"$tmp/check.js" <<'EOF'
window.addEventListener('load', function () {
  var all = function (sel) { return Array.prototype.slice.call(document.querySelectorAll(sel)); };
  var box = document.querySelector('.tablebox');
  var th = document.querySelector('#results thead th');
  var ans = document.getElementById('answer');
  var r = {
    images: all('img').map(function (i) {
      return [i.getAttribute('src'), i.complete && i.naturalWidth > 0 ? i.naturalWidth : 0]; }),
    header: all('#results thead th').map(function (t) { return t.textContent; }),
    cells: all('#results tbody tr').map(function (tr) {
      return [tr.className].concat(Array.prototype.map.call(tr.cells, function (td) {
        return [td.textContent, td.className]; })); }),
    answer: ans ? [ans.className, ans.textContent, ans.getBoundingClientRect().bottom] : null,
    table_top: box ? box.getBoundingClientRect().top : null,
    box: box ? [box.scrollWidth, box.clientWidth, getComputedStyle(box).overflowY] : null,
    page: [document.documentElement.scrollWidth, window.innerWidth],
    sticky: th ? getComputedStyle(th).position : null,
    links: all('a').map(function (a) { return a.getAttribute('href'); }),
    table_links: all('#results a').map(function (a) { return a.getAttribute('href'); })};
  var pre = document.createElement('pre');
  pre.id = 'page-check';
  pre.textContent = JSON.stringify(r);
  document.body.appendChild(pre);
});
EOF
render() {  # render DIR PAGE NAME: DIR/NAME.dom (the checked copy's DOM) and DIR/NAME.log
  "$py" - "$1/$2" "$1/$3.html" "$tmp/check.js" <<'EOF'
import sys
page, out, js = sys.argv[1:]
doc = open(page).read()
open(out, "w").write(doc.replace("</body>", "<script>" + open(js).read() + "</script></body>"))
EOF
  chrome "$1/$3.log" --virtual-time-budget=10000 --dump-dom "file://$1/$3.html" >"$1/$3.dom"
}

# verify DIR NAME WHAT...: the rendered DOM against expectations (python, below).
verify() { "$py" "$tmp/verify.py" "$@"; }
cat >"$tmp/verify.py" <<'EOF'
import html, json, os, re, sys
from urllib.parse import unquote
d, name, what = sys.argv[1], sys.argv[2], sys.argv[3]
dom = open(os.path.join(d, name + ".dom")).read()
m = re.search(r'<pre id="page-check">(.*?)</pre>', dom, re.S)
if not m:
    sys.exit("no page-check output in the rendered DOM (the script did not run)")
r = json.loads(html.unescape(m.group(1)))
rows = json.load(open(os.path.join(d, "results.json")))
points = rows["points"] if isinstance(rows, dict) else rows
cols = r["header"]
def col(h):
    return [row[1 + cols.index(h)] for row in r["cells"]]
def status_of(p):  # the status cell of the point whose name has p, or None
    for row in r["cells"]:
        if p in row[1][0]:
            return row[1 + cols.index("status")]
    return None
def fail(msg):
    sys.exit(msg)
if what == "images":
    if len(r["images"]) < 2:
        fail(f"{len(r['images'])} images")
    broken = [s for s, w in r["images"] if not w]
    if broken:
        fail(f"broken images: {broken}")
elif what == "broken":  # the twin: its extra image must be reported broken
    if [s for s, w in r["images"] if not w] != ["no-such-picture.png"]:
        fail(f"the broken image was not caught: {r['images']}")
elif what == "table":
    if len(r["cells"]) != len(points):
        fail(f"{len(r['cells'])} table rows for {len(points)} points")
    for h in ("point", "status", "reason", "fps", "latency p50 [cycles]", "latency p99 [cycles]"):
        if h not in cols:
            fail(f"no column {h!r} in {cols}")
    if r["sticky"] != "sticky":
        fail(f"header position {r['sticky']}")
    sw, cw, oy = r["box"]
    if sw > cw:
        fail(f"the table scrolls sideways at 1400 px: {sw} > {cw}")
    if r["page"][0] > r["page"][1]:
        fail(f"the page scrolls sideways: {r['page']}")
    if oy not in ("auto", "scroll"):
        fail(f"the table does not scroll inside: overflow-y {oy}")
    for h in cols:  # one format per column: every number with the same count of decimals
        decs = {len(t.split(".")[1]) if "." in t else 0 for t, c in col(h) if "num" in c}
        if len(decs) > 1:
            fail(f"column {h}: numbers with {sorted(decs)} decimals")
    for href in r["links"]:  # every link leads to a file or folder of the sweep
        if not os.path.exists(os.path.join(d, unquote(href.split("#")[0]))):
            fail(f"link {href} leads nowhere")
    folders = [h for h in r["table_links"] if h.startswith("points/") and h.endswith("/")]
    reports = [h for h in r["table_links"] if h.endswith("/report.html")]
    made = [p["point"] for p in points
            if os.path.isfile(os.path.join(d, "points", p["point"], "report.html"))]
    if len(folders) != len(points):
        fail(f"{len(folders)} folder links in the table for {len(points)} points")
    if sorted(reports) != sorted(f"points/{p}/report.html" for p in made):
        fail(f"run report links {reports}, run reports made {made}")
elif what == "statuses":  # colour classes of the made-up points, the loss columns
    want = {"me.cores=4": "warn", "me.cores=8": "bad", "me.cores=16": "bad", "me.cores=32": "none"}
    for p, c in want.items():
        cell = status_of(p)
        if cell and c not in cell[1].split():
            fail(f"{p}: status cell {cell[0]!r} has classes {cell[1]!r}, not {c}")
    oks = [row for row in r["cells"] if row[1 + cols.index("status")][0] == "ok"]
    if not oks or any("ok" not in row[1 + cols.index("status")][1].split() for row in oks):
        fail("ok points are not green")
    for h in ("drops.records", "drops.results"):
        if h not in cols:
            fail(f"no loss column {h} in {cols}")
    if "drops.camera_frames_overflow" in cols:
        fail("a loss column that is zero everywhere is shown")
    if not any("loss" in c for t, c in col("drops.records")):
        fail("the loss is not marked")
elif what == "answer":
    cls, text, bottom = r["answer"] or (None, "", 0)
    best = [row for row in r["cells"] if row[0] == "best"]
    if cls != "answer" or "Answer:" not in text or "me.cores=" not in text:
        fail(f"answer box {cls!r}: {text!r}")
    if len(best) != 1 or best[0][1][0].split(" [")[0].lstrip("\u2605 ") not in text:
        fail(f"the answer row is not marked: {[row[0] for row in r['cells']]}")
    if bottom > 450 or r["table_top"] > 900:
        fail(f"the answer (bottom {bottom}) or the table (top {r['table_top']}) is not at the top")
    if not any("miss" in c for t, c in col("fps")):
        fail("the point that misses fps>=90 is not marked")
elif what == "noanswer":
    cls, text, _ = r["answer"] or (None, "", 0)
    if cls != "answer none" or "No answer" not in text or "missed fps>=500" not in text:
        fail(f"answer box {cls!r}: {text!r}")
elif what == "unasked":
    cls, text, _ = r["answer"] or (None, "", 0)
    if "unasked" not in cls or "No question asked" not in text:
        fail(f"answer box {cls!r}: {text!r}")
else:
    fail(f"unknown check {what}")
EOF

no_console() {  # no_console LOG: the page logged nothing on the console
  ! grep -E ':CONSOLE|Uncaught' "$1"
}

for s in $pages; do
  d="$tmp/$s"
  render "$d" index.html check
  check "$s: the rendered page has its check output" grep -q 'id="page-check"' "$d/check.dom"
  check "$s: every image loaded" verify "$d" check images
  check "$s: the table (rows, columns, fit, sticky header, formats, links)" verify "$d" check table
  [ "$s" = real ] || check "$s: statuses coloured, losses shown" verify "$d" check statuses
  check "$s: no console messages (with the checking script)" no_console "$d/check.log"
  chrome "$d/page.log" --virtual-time-budget=10000 --dump-dom "file://$d/index.html" >"$d/page.dom"
  check "$s: no console messages (the page itself)" no_console "$d/page.log"
  check "$s: the page renders its table" grep -q '<table id="results"' "$d/page.dom"
done
check "answer: the answer is at the top, its row marked" verify "$tmp/answer" check answer
check "noanswer: the reason is at the top" verify "$tmp/noanswer" check noanswer
check "array: the old results.json says no question was asked" verify "$tmp/array" check unasked
case " $pages " in
  *" real "*) check "real: a sweep without --goal says no question was asked" verify "$tmp/real" check unasked ;;
esac

# The twins: a broken picture and a script error must be caught by the same checks.
d="$tmp/answer"
sed 's|</body>|<img src="no-such-picture.png" alt="x"></body>|' "$d/index.html" >"$d/broken.html"
render "$d" broken.html broken_check
check "twin: a broken image is caught" verify "$d" broken_check broken
sed 's|</body>|<script>no_such_function();</script></body>|' "$d/index.html" >"$d/error.html"
chrome "$d/error.log" --virtual-time-budget=10000 --dump-dom "file://$d/error.html" >/dev/null
check "twin: a script error is caught on the console" grep -q 'Uncaught' "$d/error.log"

# The screenshot at 1400x900: a PNG that is not blank (the answer box, the table's colours).
shot="$tmp/answer/screenshot.png"
chrome "$tmp/shot.log" --screenshot="$shot" "file://$tmp/answer/index.html" >/dev/null
check "screenshot: written" test -s "$shot"
check "screenshot: 1400x900, not blank, colours of the statuses" "$py" - "$shot" <<'EOF'
import sys
import cv2
import numpy as np
img = cv2.imread(sys.argv[1])
assert img is not None, "unreadable"
h, w = img.shape[:2]
assert (w, h) == (1400, 900), f"{w}x{h}"
ink = (img.min(axis=2) < 200).mean()
assert ink > 0.03, f"only {ink:.1%} of the pixels are not white"
rgb = img[..., ::-1].reshape(-1, 3).astype(int)
def near(c):
    return (np.abs(rgb - np.array(c)).sum(axis=1) < 30).sum()
for name, c in (("green", (0xcd, 0xeb, 0xcd)), ("amber", (0xff, 0xd9, 0x8a)), ("red", (0xf3, 0xb3, 0xb3))):
    assert near(c) > 200, f"no {name} status cells in the screenshot"
EOF
[ -n "${KEEP:-}" ] && echo "screenshot: $shot"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
