#!/usr/bin/env bash
# binofeat-compare: exit 0 when every figure is within its tolerance and 4 when one moved (the
# codes of binofeat-sim --baseline), for two runs, a baseline and a run either way round, and a
# baseline whose loosened tolerances let a moved run pass; every file that is not a run or a
# baseline is refused in one line with exit 2 (docs/baselines.md).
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

[ "$fail" = 0 ] && echo "all checks passed"
exit "$fail"
