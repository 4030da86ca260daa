#!/usr/bin/env bash
# Tests the Wireshark dissector tools/wireshark/binofeat.lua against real simulator runs:
# runs binofeat-sim for a few frames into a temporary directory, at the default 640x480 (payload
# version 1, 10-bit coordinates) and at 1280x720 with soc.coordinate_bits=11 (version 2), decodes
# each ethernet.pcap with tshark and the dissector and checks that
#   (a) every packet has exactly one binofeat.count, its UDP length fits it, the counts add up
#       to the data rows of matches.csv, per frame seq runs 0..n-1 with last on n-1, and every
#       packet has the run's version and coordinate width;
#   (b) the decoded results (frame, kind as its value string, x0, y0, x1, y1, distance) equal
#       the rows of matches.csv as a multiset (columns found by matches.csv's header);
#   (c) hand-made bad payloads (count too big or too small, shorter than the header, bad magic,
#       snapped captures, version 2 with a width it cannot have, undefined flag bits, reserved
#       bits set) give the expected expert infos and never a Lua error, words at every field's
#       extremes decode at 8, 10 and 13 bits, and a pcap cut in the middle of a packet neither
#       crashes tshark nor raises a Lua error.
# Prints "SKIPPED: ..." and exits 0 when tshark is missing or has no Lua. Last line:
# "N passed, M failed"; exit status 1 when something failed. KEEP=1 keeps the temp folder.
#   bash tests/test_wireshark.sh BINOFEAT_SIM SOURCE_DIR
set -uo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 BINOFEAT_SIM SOURCE_DIR" >&2
  exit 2
fi
sim="$1"
src="$2"
lua="$src/tools/wireshark/binofeat.lua"
py=/usr/bin/python3 # not the python3 on PATH (a different build)
frames=4

if ! command -v tshark >/dev/null 2>&1; then
  echo "SKIPPED: tshark not found"
  exit 0
fi
# tshark -v wraps its lines ("... with Lua\n5.2.4, ..."); builds without it say "without Lua".
if ! tshark -v 2>/dev/null | tr -s ' \n' '  ' | grep -Eqi '(^|[^t]) with lua [0-9]'; then
  echo "SKIPPED: tshark has no Lua support ($(tshark -v 2>/dev/null | head -1))"
  exit 0
fi

tmp="$(mktemp -d /tmp/test_wireshark.XXXXXX)"
trap '[ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
mkdir -p "$tmp/home"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() {
  fail=$((fail + 1))
  echo "FAIL: $*"
}
finish() {
  for log in a_run b_run a_run_hd b_run_hd c2; do
    [ -s "$tmp/$log.log" ] && [ "$fail" -eq 0 ] && cat "$tmp/$log.log"
  done
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
  exit
}
# tshark with only our dissector: an empty HOME, so a copy of binofeat.lua in the personal
# plugins folder cannot clash with -X lua_script ("two protocols with the same name").
ts() { HOME="$tmp/home" XDG_CONFIG_HOME="$tmp/home/.config" tshark -n -X lua_script:"$lua" "$@"; }
# ts_checked NAME ARGS...: runs ts, stdout to $tmp/NAME.out; fails (and says so) on a non-zero
# exit status or a Lua message on stderr (a load error of the script).
ts_checked() {
  local name="$1" rc=0
  shift
  ts "$@" >"$tmp/$name.out" 2>"$tmp/$name.err" || rc=$?
  if [ "$rc" -ne 0 ]; then
    bad "$name: tshark exit status $rc: $(grep -v 'Running as user' "$tmp/$name.err" | head -3)"
    return 1
  fi
  if grep -qi 'lua' "$tmp/$name.err"; then
    bad "$name: Lua message on stderr: $(grep -i lua "$tmp/$name.err" | head -3)"
    return 1
  fi
  return 0
}
# Errors of the dissector itself. (_ws.malformed alone is none: every expert info of group
# Malformed adds it.)
crash_filter='_ws.lua.error || _ws.malformed.expert || _ws.malformed.dissector_bug'

[ -f "$lua" ] || { bad "no dissector at $lua"; finish; }
if ! "$sim" --quiet --frames "$frames" --out "$tmp/run" >"$tmp/sim.log" 2>&1; then
  bad "binofeat-sim failed: $(tail -3 "$tmp/sim.log")"
  finish
fi
# The HD design point: 11-bit coordinates, version 2 payloads (room for every record, so that
# the points reach the image's far corner).
if ! "$sim" --quiet --frames 2 --set soc.width=1280 --set soc.height=720 \
  --set soc.coordinate_bits=11 --set algo.max_records=4096 --out "$tmp/run_hd" \
  >"$tmp/sim_hd.log" 2>&1; then
  bad "binofeat-sim at 1280x720 failed: $(tail -3 "$tmp/sim_hd.log")"
  finish
fi
pcap="$tmp/run/ethernet.pcap"

for run in run run_hd; do
run_pcap="$tmp/$run/ethernet.pcap"
csv="$tmp/$run/matches.csv"
version=1 width=10
[ "$run" = run_hd ] && version=2 width=11

# --- (a) one count per packet, the sum is the number of matches.csv rows -----------------------
# The simulator's packets carry no expert info at all (and so no Lua error).
if ts_checked "real_expert_$run" -r "$run_pcap" -Y "$crash_filter || _ws.expert" -T fields \
  -e frame.number -e _ws.expert.message; then
  if [ -s "$tmp/real_expert_$run.out" ]; then
    bad "expert infos on the real pcap ($run): $(head -3 "$tmp/real_expert_$run.out" | cut -c1-200)"
  else ok; fi
fi
if ts_checked "counts_$run" -r "$run_pcap" -T fields -E occurrence=a -E aggregator=, \
  -e frame.number -e udp.length -e binofeat.frame -e binofeat.seq -e binofeat.last \
  -e binofeat.count -e binofeat.version -e binofeat.coordinate_bits; then
  if "$py" - "$tmp/counts_$run.out" "$csv" "$version" "$width" >"$tmp/a_$run.log" 2>&1 <<'EOF'; then ok; else bad "(a) $run: $(cat "$tmp/a_$run.log")"; fi
import csv, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if l.strip()]
with open(sys.argv[2], newline="") as f:
    n_csv = sum(1 for _ in csv.DictReader(f))
assert rows, "no packets decoded"
errors, total, frames = [], 0, {}
for number, udp_len, frame, seq, last, count, version, width in rows:
    if not count.isdigit():  # missing, or more than one (aggregated with ',')
        errors.append(f"packet {number}: binofeat.count is {count!r}")
        continue
    if (version, width) != (sys.argv[3], sys.argv[4]):
        errors.append(f"packet {number}: version {version}, {width}-bit coordinates")
    total += int(count)
    if int(udp_len) != 8 + 10 + 8 * int(count):
        errors.append(f"packet {number}: UDP length {udp_len} for count {count}")
    frames.setdefault(int(frame), []).append((int(seq), last in ("1", "True")))
for frame, pkts in frames.items():
    seqs = [s for s, _ in pkts]
    if sorted(seqs) != list(range(len(pkts))):
        errors.append(f"frame {frame}: sequences {seqs}")
    lasts = [s for s, l in pkts if l]
    if lasts != [len(pkts) - 1]:
        errors.append(f"frame {frame}: last flag on sequences {lasts} of {len(pkts)}")
if total != n_csv:
    errors.append(f"sum of binofeat.count {total} != {n_csv} matches.csv rows")
if errors:
    sys.exit("; ".join(errors[:5]))
print(f"(a) version {sys.argv[3]} ({sys.argv[4]}-bit): {len(rows)} packets, {len(frames)} frames, "
      f"one count each, sum {total} = matches.csv rows")
EOF
fi

# --- (b) decoded results == matches.csv rows, as a multiset ------------------------------------
if ts_checked "pdml_$run" -r "$run_pcap" -T pdml; then
  if "$py" - "$tmp/pdml_$run.out" "$csv" "$width" >"$tmp/b_$run.log" 2>&1 <<'EOF'; then ok; else bad "(b) $run: $(cat "$tmp/b_$run.log")"; fi
import collections, csv, re, sys
import xml.etree.ElementTree as ET

keys = ("frame", "kind", "x0", "y0", "x1", "y1", "distance")
def key(row):
    return tuple(row[k] if k == "kind" else int(row[k]) for k in keys)

decoded = collections.Counter()
for _, packet in ET.iterparse(sys.argv[1]):
    if packet.tag != "packet":
        continue
    for proto in packet.iter("proto"):
        if proto.get("name") != "binofeat":
            continue
        frame = proto.find("field[@name='binofeat.frame']").get("show")
        for result in proto.findall("field[@name='binofeat.result']"):
            sub = {f.get("name")[len("binofeat."):]: f for f in result.findall("field")}
            m = re.search(r"Kind: (\w+) \((\d+)\)", sub["kind"].get("showname"))
            assert m, sub["kind"].get("showname")
            row = {"frame": frame, "kind": m.group(1)}
            row.update({k: sub[k].get("show") for k in keys[2:]})
            decoded[key(row)] += 1
    packet.clear()
with open(sys.argv[2], newline="") as f:
    reader = csv.DictReader(f)
    missing = [k for k in keys if k not in (reader.fieldnames or [])]
    assert not missing, f"matches.csv has no column(s) {missing}: {reader.fieldnames}"
    expected = collections.Counter(key(r) for r in reader)
if decoded != expected:
    only_pcap = list((decoded - expected).elements())[:3]
    only_csv = list((expected - decoded).elements())[:3]
    sys.exit(f"{sum(decoded.values())} decoded vs {sum(expected.values())} rows; "
             f"only in the pcap {only_pcap}, only in matches.csv {only_csv}")
kinds = collections.Counter(k[1] for k in decoded.elements())
widest = max(max(k[2], k[4]) for k in decoded.elements())
if int(sys.argv[3]) > 10:
    assert widest >= 1024, f"no x needs the 11th bit (at most {widest})"
print(f"(b) {sum(decoded.values())} decoded results = matches.csv rows as a multiset "
      f"({', '.join(f'{n} {k}' for k, n in sorted(kinds.items()))}; x up to {widest})")
EOF
fi
done

# --- (c) malformed payloads: expert infos, no Lua error ----------------------------------------
# bad.pcap: 1 count too big, 2 count too small (8 bytes after the last word), 3 a 3-byte
# payload, 4 magic "XY", 5 snapped inside the 4th word, 6 a valid empty packet (count 0, last),
# 7 a 9-byte payload (one short of the header), 8 snapped inside the header, 9 valid words with
# every field at 0, all ones and alternating bits (the run's y < 480 never sets y's bit 9),
# 10 a word with only the reserved bits 14..0 set; version 2: 11 and 12 words at every field's
# extremes with 8- and 13-bit coordinates, 13 and 14 a width of 10 (version 1's) and of 14
# (neither decodes its words), 15 an undefined flag bit (bit 1) at 11 bits, 16 the reserved bits
# 2..0 set at 13 bits; 17 version 1 with the upper nibble set (undefined there), 18 version 3.
# (A 0-byte UDP payload never reaches a UDP subdissector, so it is not tried.)
if "$py" - "$pcap" "$tmp/bad.pcap" >"$tmp/c.log" 2>&1 <<'EOF'; then ok; else bad "(c) building bad.pcap: $(cat "$tmp/c.log")"; fi
import json, struct, sys
data = open(sys.argv[1], "rb").read()
head = data[:24]
incl, = struct.unpack_from("<I", data, 24 + 8)
frame0 = data[40:40 + incl]
eth, payload = frame0[:14], frame0[42:]
count, = struct.unpack_from(">H", payload, 8)
assert payload[:3] == b"BF\x01" and len(payload) == 10 + 8 * count and count >= 4, (payload[:10], len(payload))

def udp_frame(p):  # as results.cpp udp_frame: IPv4 header checksum filled in, UDP checksum 0
    ip = bytearray(struct.pack(">BBHHHBBH4s4s", 0x45, 0, 28 + len(p), 1, 0x4000, 64, 17, 0,
                               bytes([10, 0, 0, 1]), bytes([10, 0, 0, 2])))
    s = sum(struct.unpack(">10H", ip))
    while s >> 16:
        s = (s & 0xFFFF) + (s >> 16)
    struct.pack_into(">H", ip, 10, ~s & 0xFFFF)
    return eth + bytes(ip) + struct.pack(">HHHH", 40000, 40001, 8 + len(p), 0) + p

def with_count(n):
    return payload[:8] + struct.pack(">H", n) + payload[10:]

def pack(kind, x0, y0, x1, y1, distance, reserved=0, c=10):  # as results.cpp pack_result
    return struct.pack(">Q", kind << 63 | x0 << (63 - c) | y0 << (63 - 2 * c) |
                       x1 << (63 - 3 * c) | y1 << (63 - 4 * c) | distance << (55 - 4 * c) |
                       reserved)

def words_payload(words, version=1, flags=1):
    return (b"BF" + bytes([version, flags]) + struct.pack(">HHH", 7, 0, len(words)) +
            b"".join(words))

def extremes(c):  # every field at 0 and at all ones, alone and together
    top = (1 << c) - 1
    return [(1, top, top, top, top, 255), (0, 0, 0, 0, 0, 0), (1, top, 0, 0, 0, 0),
            (0, 0, top, 0, 0, 0), (0, 0, 0, top, 0, 0), (0, 0, 0, 0, top, 0),
            (0, 0, 0, 0, 0, 255), (1, 0, top, 0, top, 255)]

def wide(c, words, flags=1):
    return udp_frame(words_payload(words, 2, c << 4 | flags))

patterns = [(1, 1023, 1023, 1023, 1023, 255), (0, 0, 1023, 0, 1023, 0),
            (1, 1023, 0, 1023, 0, 255), (0, 0x2AA, 0x155, 0x2AA, 0x155, 0xAA),
            (1, 0x155, 0x2AA, 0x155, 0x2AA, 0x55), (0, 512, 512, 512, 512, 128),
            (0, 1, 1, 1, 1, 1)]

records = [  # (frame, captured length or None for all of it)
    (udp_frame(with_count(count + 5)), None),
    (udp_frame(with_count(count - 1)), None),
    (udp_frame(b"BF\x01"), None),
    (udp_frame(b"XY" + payload[2:]), None),
    (frame0, 42 + 10 + 8 * 3 + 5),
    (udp_frame(payload[:3] + b"\x01" + payload[4:8] + b"\x00\x00"), None),
    (udp_frame(payload[:9]), None),
    (frame0, 42 + 6),
    (udp_frame(words_payload([pack(*p) for p in patterns])), None),
    (udp_frame(words_payload([pack(0, 0, 0, 0, 0, 0, 0x7FFF)])), None),
    (wide(8, [pack(*p, c=8) for p in extremes(8)]), None),
    (wide(13, [pack(*p, c=13) for p in extremes(13)]), None),
    (wide(10, [pack(*p) for p in patterns[:2]]), None),
    (wide(14, [pack(*p, c=13) for p in extremes(13)[:2]]), None),
    (wide(11, [pack(1, 2047, 3, 1024, 719, 9, c=11)], flags=0x03), None),
    (wide(13, [pack(0, 8191, 1, 2, 8190, 128, 0x7, c=13)]), None),
    (udp_frame(words_payload([pack(*patterns[3])], 1, 0xB1)), None),
    (udp_frame(words_payload([pack(*patterns[3])], 3, 0x01)), None),
]
out = bytearray(head)
for i, (f, snap) in enumerate(records):
    cap = f if snap is None else f[:snap]
    out += struct.pack("<IIII", 0, 1000 * i, len(cap), len(f)) + cap
open(sys.argv[2], "wb").write(out)
print(json.dumps({"count": count, "patterns": patterns, "extremes8": extremes(8),
                  "extremes13": extremes(13)}))
EOF
if [ -s "$tmp/bad.pcap" ] && ts_checked bad -r "$tmp/bad.pcap" -T pdml; then
  if "$py" - "$tmp/bad.out" "$(cat "$tmp/c.log")" >"$tmp/c2.log" 2>&1 <<'EOF'; then ok; else bad "(c): $(cat "$tmp/c2.log")"; fi
import json, sys
import xml.etree.ElementTree as ET
made = json.loads(sys.argv[2])
count = made["count"]
kinds = {0: "stereo", 1: "trace"}
def results(patterns):
    return [(kinds[p[0]],) + tuple(p[1:]) + (0,) for p in patterns]
values = {  # packet: the results, (kind, x0, y0, x1, y1, distance, reserved)
    9: results(made["patterns"]),
    10: [("stereo", 0, 0, 0, 0, 0, 0x7FFF)],
    11: results(made["extremes8"]),
    12: results(made["extremes13"]),
    15: [("trace", 2047, 3, 1024, 719, 9, 0)],
    16: [("stereo", 8191, 1, 2, 8190, 128, 7)],
    17: results(made["patterns"][3:4]),
    18: results(made["patterns"][3:4]),
}
messages = {16: "Reserved bits 2..0 are not zero", 10: "Reserved bits 14..0 are not zero"}
E, W = "8388608", "6291456"  # PI_ERROR, PI_WARN
expected = {  # packet: ({(expert, severity)}, result subtrees, binofeat.count)
    1: ({("binofeat.bad_count", E)}, count, count + 5),
    2: ({("binofeat.bad_count", E)}, count - 1, count - 1),
    3: ({("binofeat.short", E)}, 0, None),
    4: ({("binofeat.bad_magic", E)}, count, count),
    5: ({("binofeat.snapped", W)}, 3, count),
    6: (set(), 0, 0),
    7: ({("binofeat.short", E)}, 0, None),
    8: ({("binofeat.snapped", W)}, 0, None),
    9: (set(), len(values[9]), len(values[9])),
    10: ({("binofeat.reserved_nonzero", W)}, 1, 1),
    11: (set(), 8, 8),
    12: (set(), 8, 8),
    13: ({("binofeat.bad_width", E)}, 0, 2),
    14: ({("binofeat.bad_width", E)}, 0, 2),
    15: ({("binofeat.bad_flags", W)}, 1, 1),
    16: ({("binofeat.reserved_nonzero", W)}, 1, 1),
    17: ({("binofeat.bad_flags", W)}, 1, 1),
    18: ({("binofeat.bad_version", E)}, 1, 1),
}
crash = ("_ws.lua.error", "_ws.malformed.expert", "_ws.malformed.dissector_bug")
errors, n = [], 0
for _, packet in ET.iterparse(sys.argv[1]):
    if packet.tag != "packet":
        continue
    n += 1
    names = [f.get("name") for f in packet.iter("field")]
    errors += [f"packet {n}: {c}" for c in crash if c in names]
    protos = [p for p in packet.iter("proto") if p.get("name") == "binofeat"]
    if len(protos) != 1:
        errors.append(f"packet {n}: {len(protos)} binofeat trees")
        continue
    proto = protos[0]
    experts, texts = set(), set()
    for ex in proto.iter("field"):
        if ex.get("name") != "_ws.expert":
            continue
        kids = {k.get("name"): k for k in ex.findall("field")}
        name = [k for k in kids if k.startswith("binofeat.")]
        experts.add((name[0] if name else "?", kids["_ws.expert.severity"].get("show")))
        texts.add(kids["_ws.expert.message"].get("show") if "_ws.expert.message" in kids else
                  (kids[name[0]].get("showname") if name else ""))
    if n in messages and messages[n] not in texts:
        errors.append(f"packet {n}: expert texts {texts}, expected {messages[n]!r}")
    results = proto.findall("field[@name='binofeat.result']")
    if n in values:
        got = []
        for r in results:
            sub = {f.get("name")[len("binofeat."):]: f for f in r.findall("field")}
            kind = sub["kind"].get("showname").split("Kind: ")[1].split(" ")[0]
            got.append((kind,) + tuple(int(sub[k].get("show"), 0) for k in
                                       ("x0", "y0", "x1", "y1", "distance", "reserved")))
        if got != values[n]:
            errors.append(f"packet {n}: results {got}, expected {values[n]}")
    results = len(results)
    c = proto.find("field[@name='binofeat.count']")
    got = (experts, results, int(c.get("show")) if c is not None else None)
    if got != expected.get(n):
        errors.append(f"packet {n}: got {got}, expected {expected.get(n)}")
    packet.clear()
if n != len(expected):
    errors.append(f"{n} packets decoded, expected {len(expected)}")
if errors:
    sys.exit("; ".join(errors))
print(f"(c) {n} crafted packets: bad count/short/bad magic/bad version/bad width -> expert "
      "errors, snapped, undefined flags and reserved bits -> warnings, edge-value words decode "
      "at 8, 10 and 13 bits, no Lua error")
EOF
fi
# A pcap cut in the middle of its last packet: tshark complains (status 2) but neither crashes
# nor raises a Lua error, and the whole packets before the cut still decode.
size="$(stat -c %s "$pcap")"
head -c $((size - 20)) "$pcap" >"$tmp/cut.pcap"
rc=0
ts -r "$tmp/cut.pcap" -T fields -e binofeat.count -e _ws.lua.error -e _ws.malformed.expert \
  >"$tmp/cut.out" 2>"$tmp/cut.err" || rc=$?
whole="$(ts -r "$pcap" -T fields -e frame.number 2>/dev/null | wc -l)"
if [ "$rc" -ge 128 ] || grep -qi 'lua' "$tmp/cut.err"; then
  bad "(c) cut pcap: tshark status $rc, $(grep -v 'Running as user' "$tmp/cut.err" | head -2)"
elif [ "$(grep -c . "$tmp/cut.out")" -ne $((whole - 1)) ] ||
  awk -F'\t' '$1 == "" || $2 != "" || $3 != "" { found = 1 } END { exit !found }' "$tmp/cut.out"; then
  bad "(c) cut pcap: $(grep -c . "$tmp/cut.out") packets decoded, expected $((whole - 1)) without errors"
else
  ok
fi

finish
