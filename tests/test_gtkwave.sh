#!/usr/bin/env bash
# Tests the GTKWave views traces/soc.gtkw and traces/soc_monocular.gtkw in a real GTKWave under
# Xvfb, on short runs of configs/paper.cfg and configs/paper_mono.cfg (3 frames each):
#   (a) each view is what traces/make_gtkw.py writes for that run's trace (not stale), and
#       every filter file it names exists;
#   (b) through GTKWave's Tcl interface (-S), started away from the repository root so the
#       filters must be found beside the save file: the view opens at the trace's first time
#       stamp and spans 15..21 ms (the first two frames of the paper preset), also on a
#       --vcd-frames window that starts late; and every value each translated signal takes
#       (FSM state, multi-buffer section, frame bank, DDR port) shows as the name its filter
#       file gives it, each value probed in the middle of its longest interval — a value
#       without a name in its filter fails;
#   (c) GTKWave started from the repository root as README says (gtkwave TRACE
#       traces/soc.gtkw) maps a window named after the trace, at least 1000x700, and a
#       screenshot of the screen is not flat: many colours, and the wave area is at least 8 %
#       waveform green in at least 20 distinct columns (changing waveforms, not the flat lines
#       of a view zoomed on 3 ps).
# The screenshot is left as test_gtkwave.png in the working directory. Prints "SKIPPED: ..."
# and exits 0 only when Xvfb is missing or cannot start. Last line: "N passed, M failed";
# exit status 1 when something failed. KEEP=1 keeps the temp folder.
#   bash tests/test_gtkwave.sh BINOFEAT_SIM SOURCE_DIR
set -uo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 BINOFEAT_SIM SOURCE_DIR" >&2
  exit 2
fi
sim="$(realpath "$1")"
src="$(realpath "$2")"
py=/usr/bin/python3 # not the python3 on PATH (a different build)
export PYTHONPATH="$src/traces" # check.py reads the traces with traces/vcd.py
shot_out="$PWD/test_gtkwave.png"

if ! command -v Xvfb >/dev/null 2>&1; then
  echo "SKIPPED: Xvfb not found (Debian package xvfb; scripts/setup.sh installs it)"
  exit 0
fi
for tool in gtkwave xwd xwininfo; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "FAIL: $tool not found (scripts/setup.sh installs gtkwave, x11-apps and x11-utils)"
    echo "0 passed, 1 failed"
    exit 1
  fi
done

tmp="$(mktemp -d /tmp/test_gtkwave.XXXXXX)"
xvfb_pid=""
gtkwave_pid=""
# shellcheck disable=SC2317  # called by the trap
cleanup() {
  [ -n "$gtkwave_pid" ] && kill "$gtkwave_pid" 2>/dev/null && wait "$gtkwave_pid" 2>/dev/null
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null && wait "$xvfb_pid" 2>/dev/null
  [ -n "${KEEP:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT
mkdir -p "$tmp/home" "$tmp/elsewhere"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() {
  fail=$((fail + 1))
  echo "FAIL: $*"
}
finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
  exit
}

# The runs.
run() {
  local name="$1"
  shift
  if ! "$sim" --quiet --vcd --out "$tmp/$name" "$@" >"$tmp/$name.log" 2>&1; then
    bad "binofeat-sim $* failed:"
    cat "$tmp/$name.log"
    finish
  fi
}
run paper --config "$src/configs/paper.cfg" --frames 3
run mono --config "$src/configs/paper_mono.cfg" --frames 3
run late --config "$src/configs/paper.cfg" --frames 5 --vcd-frames 2:3

# The X server: -displayfd lets it pick a free display and say which.
Xvfb -displayfd 3 -screen 0 1600x1000x24 -nolisten tcp 3>"$tmp/display" >"$tmp/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 100); do
  grep -q . "$tmp/display" 2>/dev/null && break
  kill -0 "$xvfb_pid" 2>/dev/null || break
  sleep 0.1
done
if ! grep -q . "$tmp/display" 2>/dev/null; then
  echo "SKIPPED: Xvfb did not start: $(tail -3 "$tmp/xvfb.log" | tr '\n' ' ')"
  exit 0
fi
DISPLAY=":$(head -1 "$tmp/display")"
export DISPLAY
# A GTKWave of its own: no user rc file, no accessibility bus.
export HOME="$tmp/home" NO_AT_BRIDGE=1
unset XDG_CONFIG_HOME

cat >"$tmp/check.py" <<'EOF'
"""check.py plan VCD GTKW TCL EXPECT | check.py verify EXPECT OUTPUT LABEL | check.py shot XWD PNG"""
import struct, sys, zlib

import vcd as vcdlib  # traces/vcd.py (PYTHONPATH)


def vcd(path):
    """{full name with [msb:0]: [(time, value)]}, min and max time (traces/vcd.py)."""
    trace = vcdlib.read(path)
    changes = {trace.full_name(sid, with_width=True): [] for sid in trace.signals}
    for t, sid, value in trace.changes:
        if value in ("x", "z", "X", "Z"):
            continue
        changes[trace.full_name(sid, with_width=True)].append((t, int(value, 2)))
    return changes, trace.first, trace.last if trace.last is not None else 0


def translated(gtkw):
    """{signal: filter path} for the signals the save file translates through a filter file."""
    flags, filt, out = 0, None, {}
    for line in open(gtkw):
        line = line.rstrip("\n")
        if line.startswith("@"):
            flags, filt = int(line[1:], 16), None
        elif line.startswith("^") and line[1].isdigit():
            filt = line.split(None, 1)[1]
        elif line.startswith("soc.") and flags & 0x2000:
            out[line] = filt
    return out


def names(path):
    table = {}
    for line in open(path):
        w = line.strip().split(None, 1)
        if len(w) == 2 and not w[0].startswith("#"):
            table[int(w[0])] = w[1]
    return table


def plan(trace, gtkw, tcl, expect, root):
    changes, tmin, tmax = vcd(trace)
    # Signal names hold brackets: they go through Tcl variables, never into a quoted string.
    lines = ["proc probe {t n} {", "  gtkwave::setMarker $t",
             '  puts "value $t $n =[gtkwave::getTraceValueAtMarkerFromName $n]="', "}",
             "if {[catch {",
             'puts "window [gtkwave::getWindowStartTime] [gtkwave::getWindowEndTime] '
             '[gtkwave::getMinTime]"',
             "# Zoomed far in, a marker's redraw costs nothing (at 18 ms it takes 0.3 s).",
             "gtkwave::setZoomRangeTimes [gtkwave::getMinTime] [expr {[gtkwave::getMinTime] + 1000}]"]
    rows, problems = [], []
    for sig, filt in translated(gtkw).items():
        if filt is None:
            problems.append(f"{sig}: flagged as translated but no ^N filter line")
            continue
        table = names(f"{root}/{filt}")
        ch = changes.get(sig)
        if ch is None:
            problems.append(f"{sig}: not in the trace")
            continue
        best = {}
        for i, (t, v) in enumerate(ch):
            end = ch[i + 1][0] if i + 1 < len(ch) else tmax
            if end - t >= 2 and (v not in best or end - t > best[v][1] - best[v][0]):
                best[v] = (t, end)
        for v, (t0, t1) in sorted(best.items()):
            if v not in table:
                problems.append(f"{sig}: value {v} has no name in {filt}")
                continue
            mid = (t0 + t1) // 2
            rows.append(f"{mid}\t{sig}\t{table[v]}")
            lines.append(f"probe {mid} {{{sig}}}")
    lines += ['} err]} { puts "error $err" }', "gtkwave::/File/Quit"]
    open(tcl, "w").write("\n".join(lines) + "\n")
    open(expect, "w").write(f"{tmin}\n" + "\n".join(rows) + "\n")
    for p in problems:
        print("FAIL:", p)
    print(f"planned {len(rows)} probes")
    return 1 if problems else 0


def verify(expect, output, label):
    exp = open(expect).read().splitlines()
    tmin, rows = int(exp[0]), [r.split("\t") for r in exp[1:] if r]
    got, window = {}, None
    for line in open(output):
        w = line.rstrip("\n").split(" ", 3)
        if w[0] == "window" and len(w) == 4:
            window = (int(w[1]), int(w[2]), int(w[3]))
        elif w[0] == "value" and len(w) == 4:
            got[(w[1], w[2])] = w[3].strip("=")
        elif w[0] == "error":
            print(f"FAIL: {label}: the Tcl script failed: {line.strip()}")
            return 1
    fails = 0
    if window is None:
        print(f"FAIL: {label}: no window line from GTKWave's Tcl script")
        return 1
    start, end, first = window
    if not (start == first == tmin):
        print(f"FAIL: {label}: view starts at {start} ps, trace at {first} (VCD: {tmin})")
        fails += 1
    span_ms = (end - start) / 1e9
    if not 15 <= span_ms <= 21:
        print(f"FAIL: {label}: view spans {span_ms:.2f} ms, not 15..21 ms")
        fails += 1
    for t, sig, name in rows:
        shown = got.get((t, sig))
        if shown != name:
            print(f"FAIL: {label}: {sig} at {t} ps shows {shown!r}, its filter says {name!r}")
            fails += 1
    print(f"{label}: view {start}..{end} ps ({span_ms:.2f} ms), {len(rows)} values named")
    return 1 if fails else 0


def shot(xwd, png):
    data = open(xwd, "rb").read()
    h = struct.unpack(">25I", data[:100])
    hsize, w, hgt, order, bpp, bpl, ncolors = h[0], h[4], h[5], h[7], h[11], h[12], h[19]
    if bpp != 32:
        print(f"FAIL: screenshot has {bpp} bits per pixel, expected 32")
        return 1
    off = hsize + ncolors * 12
    fmt = ("<" if order == 0 else ">") + f"{w}I"
    pixels = [struct.unpack(fmt, data[off + y * bpl: off + y * bpl + 4 * w]) for y in range(hgt)]
    raw = b"".join(b"\0" + b"".join(bytes(((p >> 16) & 255, (p >> 8) & 255, p & 255)) for p in row)
                   for row in pixels)

    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body
                + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
    open(png, "wb").write(b"\x89PNG\r\n\x1a\n"
                          + chunk(b"IHDR", struct.pack(">IIBBBBB", w, hgt, 8, 2, 0, 0, 0))
                          + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))
    colours = len({p & 0xFFFFFF for row in pixels for p in row})

    def green(p):  # GTKWave draws waves in green (lines, and filled where they change fast)
        return (p >> 8) & 255 >= 128 and (p >> 16) & 255 < 100 and p & 255 < 100
    # The wave area: the right 60 % of the screen below the toolbar. A view zoomed on 3 ps has
    # only flat lines there: about 3 % green, 5 distinct columns; the first frames about 20 %
    # and 60 columns.
    x0, y0 = int(w * 0.4), int(hgt * 0.15)
    masks = [tuple(green(pixels[y][x]) for y in range(y0, hgt)) for x in range(x0, w)]
    share = sum(map(sum, masks)) / ((w - x0) * (hgt - y0))
    columns = len(set(masks))
    print(f"screenshot {w}x{hgt}: {colours} colours; wave area {100 * share:.1f} % green, "
          f"{columns} distinct columns")
    fails = 0
    if colours < 32:
        print(f"FAIL: the screenshot is flat: {colours} colours")
        fails += 1
    if share < 0.08 or columns < 20:
        print("FAIL: the wave area shows no changing waveforms")
        fails += 1
    return 1 if fails else 0


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "plan":
        sys.exit(plan(*sys.argv[2:7]))
    if cmd == "verify":
        sys.exit(verify(*sys.argv[2:5]))
    sys.exit(shot(*sys.argv[2:4]))
EOF

# (a) The shipped views are the generator's output for these runs.
while read -r run view; do
  set -- "$run" "$view"
  if ! "$py" "$src/traces/make_gtkw.py" "$tmp/$1/trace.vcd" "$tmp/$2" 2>"$tmp/make_$1.err"; then
    bad "make_gtkw.py on the $1 trace: $(cat "$tmp/make_$1.err")"
  elif ! diff -q "$tmp/$2" "$src/traces/$2" >/dev/null; then
    bad "traces/$2 is stale: regenerate it with traces/make_gtkw.py (see its header):"
    diff "$src/traces/$2" "$tmp/$2" | head -20
  else
    ok
  fi
  missing=$(sed -n 's/^\^[1-9][0-9]* //p' "$src/traces/$2" | sort -u | while read -r f; do
    [ -f "$src/$f" ] || echo "$f"
  done)
  if [ -n "$missing" ]; then bad "traces/$2 names missing filter files: $missing"; else ok; fi
done <<<"paper soc.gtkw
mono soc_monocular.gtkw"

# (b) The view's window and the names, read back from GTKWave itself.
gtkwave_tcl() { # LABEL TRACE VIEW: runs the planned script in GTKWave, from $tmp/elsewhere
  local label="$1" trace="$2" view="$3"
  if ! "$py" "$tmp/check.py" plan "$trace" "$src/traces/$view" "$tmp/$label.tcl" \
    "$tmp/$label.expect" "$src" >"$tmp/$label.plan"; then
    cat "$tmp/$label.plan"
    bad "$label: the trace takes values its filters do not name"
  fi
  (cd "$tmp/elsewhere" && timeout 60 gtkwave -S "$tmp/$label.tcl" "$trace" "$src/traces/$view" \
    >"$tmp/$label.out" 2>&1)
  if "$py" "$tmp/check.py" verify "$tmp/$label.expect" "$tmp/$label.out" "$label"; then
    ok
  else
    bad "$label: GTKWave's view (output in $tmp/$label.out)"
    tail -5 "$tmp/$label.out"
  fi
}
gtkwave_tcl binocular "$tmp/paper/trace.vcd" soc.gtkw
gtkwave_tcl monocular "$tmp/mono/trace.vcd" soc_monocular.gtkw
gtkwave_tcl late_window "$tmp/late/trace.vcd" soc.gtkw

# (c) The window as a user opens it, and a screenshot. Under a full ctest -j2 GTKWave once
# exited at start without a window (printing its usage, CI); a second start is allowed, and the
# failure quotes the log's first lines, where GTKWave says why.
geometry=""
for attempt in 1 2; do
  (cd "$src" && exec gtkwave "$tmp/paper/trace.vcd" traces/soc.gtkw >"$tmp/gui.log" 2>&1) &
  gtkwave_pid=$!
  for _ in $(seq 200); do
    geometry=$(xwininfo -root -tree 2>/dev/null | grep -F '"GTKWave - ' | grep -F 'trace.vcd"' |
      grep -oE '[0-9]+x[0-9]+\+' | head -1)
    [ -n "$geometry" ] && break
    kill -0 "$gtkwave_pid" 2>/dev/null || break
    sleep 0.1
  done
  [ -n "$geometry" ] && break
  kill "$gtkwave_pid" 2>/dev/null
  wait "$gtkwave_pid" 2>/dev/null
  echo "attempt $attempt: no GTKWave window: $(head -3 "$tmp/gui.log" | tr '\n' ' ')"
done
if [ -z "$geometry" ]; then
  bad "no GTKWave window appeared: $(head -3 "$tmp/gui.log" | tr '\n' ' ')"
else
  w=${geometry%%x*}
  h=${geometry#*x}
  h=${h%+}
  if [ "$w" -ge 1000 ] && [ "$h" -ge 700 ]; then ok; else bad "GTKWave window is ${w}x$h"; fi
  # Let it draw the waves; a loaded machine gets a few more tries.
  drawn=""
  for _ in 1 2 3 4 5; do
    sleep 2
    if xwd -root -silent >"$tmp/shot.xwd" &&
      "$py" "$tmp/check.py" shot "$tmp/shot.xwd" "$shot_out" >"$tmp/shot.log"; then
      drawn=1
      break
    fi
  done
  cat "$tmp/shot.log"
  if [ -n "$drawn" ]; then
    ok
    echo "screenshot: $shot_out"
  else
    bad "the screenshot (see $shot_out)"
  fi
fi
finish
