#!/usr/bin/env bash
# binofeat-compare: exit 0 when every figure is within its tolerance and 4 when one moved (the
# codes of binofeat-sim --baseline), for two runs, a baseline and a run either way round, and a
# baseline whose loosened tolerances let a moved run pass; every file that is not a run or a
# baseline is refused in one line with exit 2. The parameters that differ come first, each
# figure with its change in %; baselines of chosen figures with tolerances (binofeat-sim
# --write-baseline --figures --tolerance, binofeat-compare's own --figures --tolerance) count
# only those figures, and every wrong pattern or tolerance is one line with exit 2
# (docs/baselines.md).
# usage: test_compare.sh BUILD_DIR
set -uo pipefail
build=$1
src=$(cd "$(dirname "$0")/.." && pwd)
compare="$build/binofeat-compare"
sim="$build/binofeat-sim"
tmp=$(mktemp -d /tmp/binofeat_compare.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check NAME CONDITION...
    local name=$1
    shift
    if "$@"; then echo "ok: $name"; else echo "FAILED: $name"; fail=1; fi
}
# exits NAME CODE A B: binofeat-compare A B exits CODE.
exits() {
    local name=$1 code=$2
    shift 2
    "$compare" "$@" >"$tmp/out.txt" 2>"$tmp/err.txt"
    local rc=$?
    check "$name: exit $code" test "$rc" -eq "$code"
    [ "$rc" -eq "$code" ] || sed 's/^/    /' "$tmp/out.txt" "$tmp/err.txt"
}
# refused NAME PATTERN FILE: exit 2, one line on stderr matching PATTERN, nothing on stdout.
refused() {
    exits "$1" 2 "$3" "$tmp/a"
    check "$1: one line saying so" test "$(wc -l <"$tmp/err.txt")" -eq 1
    check "$1: the line names it" grep -q "^binofeat-compare: error: .*$2" "$tmp/err.txt"
    check "$1: nothing on stdout" test ! -s "$tmp/out.txt"
}

small=(--quiet --config "$src/configs/small.cfg" --frames 3)
"$sim" "${small[@]}" --out "$tmp/a" --write-baseline "$tmp/a.baseline.json" >/dev/null &&
    "$sim" "${small[@]}" --out "$tmp/a2" >/dev/null &&
    "$sim" "${small[@]}" --set soc.pl_clock_mhz=99 --out "$tmp/b" >/dev/null
check "the runs to compare" test $? -eq 0

exits "two equal runs" 0 "$tmp/a" "$tmp/a2"
check "two equal runs: nothing differs" grep -q "no figure differs" "$tmp/out.txt"
exits "a run's stats.json and a folder" 0 "$tmp/a/stats.json" "$tmp/a2"
exits "two runs that differ" 4 "$tmp/a" "$tmp/b"
check "two runs that differ: the table says what moved" grep -q "^fps .*MOVED" "$tmp/out.txt"
exits "a baseline and its run" 0 "$tmp/a.baseline.json" "$tmp/a2"
exits "a run and its baseline" 0 "$tmp/a2" "$tmp/a.baseline.json"
exits "a baseline and a run that moved" 4 "$tmp/a.baseline.json" "$tmp/b"
exits "a run that moved and a baseline" 4 "$tmp/b" "$tmp/a.baseline.json"
exits "a baseline and itself" 0 "$tmp/a.baseline.json" "$tmp/a.baseline.json"
# Tolerances of 50 %: the 99 MHz run's figures are within them.
/usr/bin/python3 - "$tmp/a.baseline.json" "$tmp/loose.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
for f in b["figures"].values():
    f["tolerance"] = 0.5
json.dump(b, open(sys.argv[2], "w"))
PY
exits "a loosened baseline and a run within it" 0 "$tmp/loose.json" "$tmp/b"
exits "a run within a loosened baseline" 0 "$tmp/b" "$tmp/loose.json"
check "the same codes as binofeat-sim --baseline" \
    bash -c "'$sim' ${small[*]} --set soc.pl_clock_mhz=99 --out '$tmp/c' --baseline '$tmp/a.baseline.json' >/dev/null 2>&1; test \$? -eq 4"

echo '{}' >"$tmp/empty_object.json"
echo '[1, 2]' >"$tmp/array.json"
echo '42' >"$tmp/number.json"
echo '"a run"' >"$tmp/string.json"
echo 'status: ok' >"$tmp/not_json.txt"
echo '{"figures": {"fps": 3}}' >"$tmp/bad_baseline.json"
echo '{"figures": {"fps": {"value": 3, "tolerance": -1}}}' >"$tmp/negative_tolerance.json"
mkdir -p "$tmp/folder"
refused "{}" "neither a run's stats.json .* nor a baseline" "$tmp/empty_object.json"
refused "a JSON array" "is a JSON array, neither a run's stats.json nor a baseline" "$tmp/array.json"
refused "a bare number" "is a bare number, neither" "$tmp/number.json"
refused "a JSON string" "is a JSON string, neither" "$tmp/string.json"
refused "a file that is not JSON" "is not JSON" "$tmp/not_json.txt"
refused "a baseline figure without a value" "figure 'fps' has no \"value\"" "$tmp/bad_baseline.json"
refused "a negative tolerance" "figure 'fps' has a tolerance that is not a number >= 0" \
    "$tmp/negative_tolerance.json"
refused "a folder without stats.json" "is a folder without stats.json" "$tmp/folder"
refused "a missing file" "cannot read '.*missing.json': no such file" "$tmp/missing.json"
exits "one file" 2 "$tmp/a"
exits "--help" 0 --help
check "--help names the exit codes" grep -q "4 a figure moved" "$tmp/out.txt"
for option in --all --figures --tolerance --help; do
    check "--help names $option" grep -q -- "^ *\(-h, \)\?$option" "$tmp/out.txt"
done

# The parameters that differ, before the figures; a baseline stores none and says what made it.
exits "two runs that differ, their parameters" 4 "$tmp/a" "$tmp/b"
check "the parameters that differ: a heading" grep -q "^parameters that differ (A -> B):$" \
    "$tmp/out.txt"
check "the parameters that differ: the clock, A's value then B's" \
    grep -qE "^  soc\.pl_clock_mhz +100 -> 99$" "$tmp/out.txt"
check "the parameters that differ: only the clock" \
    test "$(grep -c "^  .* -> " "$tmp/out.txt")" -eq 1
check "the parameters come before the figures" bash -c \
    "test \$(grep -n '^parameters' '$tmp/out.txt' | cut -d: -f1) -lt \$(grep -n '^figure ' '$tmp/out.txt' | cut -d: -f1)"
exits "two equal runs, their parameters" 0 "$tmp/a" "$tmp/a2"
check "two equal runs: no parameter differs" grep -q "^parameters: none differ$" "$tmp/out.txt"
exits "a baseline's parameters" 0 "$tmp/a.baseline.json" "$tmp/a2"
check "a baseline stores no parameters and says what made it" grep -qF \
    "parameters: '$tmp/a.baseline.json' is a baseline and stores none; made by: binofeat-sim --quiet" \
    "$tmp/out.txt"
check "a baseline: one line for its parameters" test "$(grep -c '^parameters' "$tmp/out.txt")" -eq 1
/usr/bin/python3 - "$tmp/a/stats.json" "$tmp/old_run.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
del s["config"]
json.dump(s, open(sys.argv[2], "w"))
PY
exits "a stats.json without a config" 0 "$tmp/old_run.json" "$tmp/a2"
check "a stats.json without a config: says so" \
    grep -qF "parameters: '$tmp/old_run.json' has no \"config\"" "$tmp/out.txt"

# The change in %: 99 MHz instead of 100 is 1 % fewer frames a second.
exits "the change in %" 4 "$tmp/a" "$tmp/b"
check "the change in %: a column" grep -qE "^figure +baseline +actual +change +tolerance +verdict$" \
    "$tmp/out.txt"
check "the change in %: fps -1.0 %" grep -qE "^fps +[0-9.]+ +[0-9.]+ +-1\.0 % +exact +MOVED$" \
    "$tmp/out.txt"
check "the change in %: binofeat-sim --baseline's table too" bash -c \
    "'$sim' ${small[*]} --set soc.pl_clock_mhz=99 --out '$tmp/c' --baseline '$tmp/a.baseline.json' 2>/dev/null | grep -qE '^fps +[0-9.]+ +[0-9.]+ +-1\.0 % +exact +MOVED$'"
# --all: every figure, unchanged ones at 0 %.
exits "--all" 0 --all "$tmp/a" "$tmp/a2"
nfigures=$(/usr/bin/python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["figures"]))' \
    "$tmp/a.baseline.json")
check "--all: a row for every figure, each unchanged" \
    test "$(grep -cE " (0 %|-) +exact +ok$" "$tmp/out.txt")" -eq "$nfigures"
check "--all: an unchanged figure at 0 %" grep -qE "^fps +([0-9.]+) +\1 +0 % +exact +ok$" \
    "$tmp/out.txt"
check "--all: a string figure has no change" grep -qE "^status +ok +ok +- +exact +ok$" \
    "$tmp/out.txt"

# Baselines of chosen figures with tolerances, the issue's example: fps and the latency at 1 %
# hold when only the Ethernet rate halves, and not with one match core at threshold 5.
paper=(--quiet --config "$src/configs/paper.cfg")
chosen=(--figures 'fps,latency_cycles.*' --tolerance '*=0.01')
"$sim" "${paper[@]}" --out "$tmp/p" --write-baseline "$tmp/fps_latency.json" "${chosen[@]}" \
    >/dev/null &&
    "$sim" "${paper[@]}" --set eth.rate_mbps=500 --out "$tmp/p_eth" >/dev/null &&
    "$sim" "${paper[@]}" --set me.cores=1 --set algo.threshold=5 --out "$tmp/p_cores" >/dev/null
check "the paper runs to compare" test $? -eq 0
check "--figures: the baseline holds the chosen figures only" /usr/bin/python3 -c '
import json, sys
b = json.load(open(sys.argv[1]))
names = list(b["figures"])
assert names == ["fps", "latency_cycles.p50", "latency_cycles.p95", "latency_cycles.p99",
                 "latency_cycles.max"], names
assert all(f["tolerance"] == 0.01 for f in b["figures"].values()), b
assert b["figure_patterns"] == ["fps", "latency_cycles.*"], b' "$tmp/fps_latency.json"
check "binofeat-sim --baseline of chosen figures: Ethernet at 500 Mb/s within 1 %" bash -c \
    "'$sim' ${paper[*]} --set eth.rate_mbps=500 --out '$tmp/c' --baseline '$tmp/fps_latency.json' >/dev/null 2>&1"
check "binofeat-sim --baseline of chosen figures: one match core at threshold 5 exits 4" bash -c \
    "'$sim' ${paper[*]} --set me.cores=1 --set algo.threshold=5 --out '$tmp/c' --baseline '$tmp/fps_latency.json' >/dev/null 2>&1; test \$? -eq 4"
exits "a baseline of chosen figures and a run within them" 0 "$tmp/fps_latency.json" "$tmp/p_eth"
check "a baseline of chosen figures: the run's other figures are not compared" \
    grep -q "^every figure within its tolerance$" "$tmp/out.txt"
exits "a baseline of chosen figures and a run outside them" 4 "$tmp/fps_latency.json" "$tmp/p_cores"
check "a baseline of chosen figures: the moved ones listed, nothing else" \
    test "$(grep -cE " (ok|MOVED)$" "$tmp/out.txt")" -eq 5
check "a baseline of chosen figures: fps at 1 %" grep -qE "^fps .* % +1 % +MOVED$" "$tmp/out.txt"
exits "a run and a baseline of chosen figures" 0 "$tmp/p_eth" "$tmp/fps_latency.json"
# binofeat-compare's own --figures and --tolerance make the same baseline of A.
exits "compare --figures --tolerance within" 0 "${chosen[@]}" "$tmp/p" "$tmp/p_eth"
exits "compare --figures --tolerance outside" 4 "${chosen[@]}" "$tmp/p" "$tmp/p_cores"
check "compare --figures: only the chosen figures" test "$(grep -cE " (ok|MOVED)$" "$tmp/out.txt")" -eq 5
exits "compare --figures --all" 0 --all "${chosen[@]}" "$tmp/p" "$tmp/p_eth"
check "compare --figures --all: only the chosen figures" \
    test "$(grep -cE " (ok|MOVED)$" "$tmp/out.txt")" -eq 5
check "compare --tolerance: the latency within 1 %" \
    grep -qE "^latency_cycles\.p99 +[0-9.]+ +[0-9.]+ +\+0\.[0-9]+ % +1 % +ok$" "$tmp/out.txt"
exits "a later --tolerance overrides an earlier one" 4 "${chosen[@]}" --tolerance 'latency_cycles.*=0' \
    "$tmp/p" "$tmp/p_eth"
check "a later --tolerance overrides: the latency exact" \
    grep -qE "^latency_cycles\.p99 .* exact +MOVED$" "$tmp/out.txt"
exits "an earlier --tolerance is overridden" 0 --figures 'fps,latency_cycles.*' \
    --tolerance 'latency_cycles.*=0' --tolerance '*=0.01' "$tmp/p" "$tmp/p_eth"
exits "a tolerance on a string figure" 0 --all --figures status,fps --tolerance '*=0.5' "$tmp/p" "$tmp/p"
check "a tolerance on a string figure is ignored" grep -qE "^status +ok +ok +- +exact +ok$" \
    "$tmp/out.txt"
check "a tolerance on a number applies" grep -qE "^fps .* 0 % +50 % +ok$" "$tmp/out.txt"
# A hand-made baseline of chosen figures: the run's figures its patterns match and it lacks fail.
/usr/bin/python3 - "$tmp/fps_latency.json" "$tmp/lacks_p99.json" "$tmp/bad_patterns.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
del b["figures"]["latency_cycles.p99"]
json.dump(b, open(sys.argv[2], "w"))
b["figure_patterns"] = "fps"
json.dump(b, open(sys.argv[3], "w"))
PY
exits "a baseline of chosen figures that lacks one its patterns match" 4 "$tmp/lacks_p99.json" \
    "$tmp/p_eth"
check "a figure the patterns match and the baseline lacks: listed, and only it" bash -c \
    "grep -qE '^latency_cycles\.p99 +\(none\) .* MOVED$' '$tmp/out.txt' && test \$(grep -cE ' (ok|MOVED)$' '$tmp/out.txt') -eq 1"
refused "figure_patterns that are not a list" "\"figure_patterns\" are not an array of strings" \
    "$tmp/bad_patterns.json"

# wrong NAME PATTERN ARGS...: binofeat-compare ARGS exits 2 with one line matching PATTERN.
wrong() {
    local name=$1 pattern=$2
    shift 2
    exits "$name" 2 "$@"
    check "$name: one line saying so" test "$(wc -l <"$tmp/err.txt")" -eq 1
    check "$name: the line names it" grep -q "^binofeat-compare: error: $pattern" "$tmp/err.txt"
    check "$name: nothing on stdout" test ! -s "$tmp/out.txt"
}
wrong "--figures matching nothing" \
    "--figures: 'fsp' matches no figure (e.g. fps, latency_cycles.p99, ...)$" \
    --figures fps,fsp "$tmp/p" "$tmp/p_eth"
wrong "--figures with an empty pattern" "--figures: '' matches no figure" --figures 'fps,' \
    "$tmp/p" "$tmp/p_eth"
wrong "--tolerance without =" "--tolerance: 'fps' is not PATTERN=REL" --tolerance fps "$tmp/p" \
    "$tmp/p_eth"
for rel in -0.1 abc 1% '' nan inf 0.01x; do
    wrong "--tolerance fps=$rel" "--tolerance: 'fps=$rel': '$rel' is not a relative tolerance >= 0" \
        --tolerance "fps=$rel" "$tmp/p" "$tmp/p_eth"
done
wrong "--tolerance without a pattern" "--tolerance: '=0.01' has an empty pattern" \
    --tolerance =0.01 "$tmp/p" "$tmp/p_eth"
wrong "--tolerance matching nothing" "--tolerance: 'fsp=0.01': 'fsp' matches no figure" \
    --tolerance fsp=0.01 "$tmp/p" "$tmp/p_eth"
wrong "--tolerance matching no chosen figure" \
    "--tolerance: 'exit_fps=0.01': 'exit_fps' matches no figure that --figures keeps" \
    --figures fps --tolerance exit_fps=0.01 "$tmp/p" "$tmp/p_eth"
wrong "--figures of a baseline" "--figures and --tolerance make a baseline of A, which must be a run" \
    --figures fps "$tmp/fps_latency.json" "$tmp/p_eth"
wrong "--figures without a value" "option --figures needs a value" "$tmp/p" "$tmp/p_eth" --figures

[ "$fail" = 0 ] && echo "all checks passed"
exit "$fail"
