#!/usr/bin/env bash
# binofeat-sim --ddr-trace FILE on small runs (160x120, 3 frames) with both DDR models: FILE is a
# CSV of every transaction (the header, one row each, in the documented format), FILE.stl holds
# the same requests in DRAMSys's trace-player format (two comment lines, then one line per row,
# the same cycle, command and address), the run's other outputs are the same as without the
# trace, and binofeat-ddr-replay plays the CSV back into the model's DDR with every response at
# its recorded time (exit 0). A trace with one response time changed, or replayed with another
# DDR model, fails the replay (exit 1, the line named); bad --ddr-trace files and bad traces are
# one line and exit 2, with nothing written, and a run that fails leaves no trace
# (docs/formats.md, docs/ddr.md).
# usage: test_ddr_trace.sh SIM REPLAY SOURCE_DIR
set -uo pipefail
sim=$1 replay=$2 src=$3
tmp=$(mktemp -d /tmp/binofeat_ddr_trace.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {  # check NAME COMMAND...
    local name=$1
    shift
    if "$@"; then echo "ok: $name"; else echo "FAILED: $name"; fail=1; fi
}
small=(--quiet --config "$src/configs/small.cfg" --frames 3)
row='^[0-9]+,[0-9]+,[0-9]+,(S_AXI_HP[0-3],(capture_L|capture_R|rectifier|dma)|cpu,arm),[0-9]*,(read|write),0x[0-9a-f]{8,},[0-9]+,([0-9]+,[0-9]+|,)$'
header='cycle,time_ps,delta,port,master,id,command,address,bytes,response_cycle,response_ps'

for model in ddr3 ideal; do
    dir=$tmp/$model
    mkdir -p "$dir/plain"
    "$sim" "${small[@]}" --set ddr.model=$model --ddr-trace "$dir/trace.csv" --out "$dir/out" \
        >"$dir/summary.txt" 2>"$dir/err.txt"
    check "$model: the run exits 0" test $? -eq 0
    csv=$dir/trace.csv stl=$dir/trace.stl
    check "$model: trace.csv and trace.stl exist" test -s "$csv" -a -s "$stl"
    check "$model: no temporary file left" test -z "$(ls -A "$dir" | grep tmp)"
    check "$model: the CSV's header" test "$(head -1 "$csv")" = "$header"
    rows=$(($(wc -l <"$csv") - 1))
    check "$model: over 1000 transactions ($rows)" test "$rows" -gt 1000
    check "$model: every row in the format" test "$(tail -n +2 "$csv" | grep -Ecv "$row")" -eq 0
    check "$model: every response after its request" \
        test "$(awk -F, 'NR > 1 && $10 != "" && $10 < $1' "$csv" | wc -l)" -eq 0
    check "$model: the summary counts them" grep -q "ddr trace .*: $rows transactions" "$dir/summary.txt"
    check "$model: the STL's two comment lines" test "$(grep -c '^#' "$stl")" -eq 2
    check "$model: the STL states the clock" grep -q '^# .*PL clock, 100 MHz.*clkMhz 100' "$stl"
    check "$model: one STL line per transaction" test "$(grep -vc '^#' "$stl")" -eq "$rows"
    check "$model: every STL line in the format" \
        test "$(grep -v '^#' "$stl" | grep -Pcv '^[0-9]+:\t(read|write)\t0x[0-9a-f]+$')" -eq 0
    awk -F, 'NR > 1 {h = substr($8, 3); sub(/^0+/, "", h); printf "%s:\t%s\t0x%s\n", $1, $7, h == "" ? "0" : h}' \
        "$csv" >"$dir/from_csv.stl"
    check "$model: the STL is the CSV's requests" cmp -s <(grep -v '^#' "$stl") "$dir/from_csv.stl"
    "$sim" "${small[@]}" --set ddr.model=$model --out "$dir/plain" >/dev/null 2>&1
    for file in features.csv matches.csv ethernet.pcap; do
        check "$model: $file as without --ddr-trace" cmp -s "$dir/out/$file" "$dir/plain/$file"
    done
    "$replay" "$csv" --config "$dir/out/config.cfg" >"$dir/replay.txt" 2>&1
    check "$model: the replay exits 0" test $? -eq 0
    check "$model: the replay says so" \
        grep -q "^$rows transactions replayed, every response at its recorded time" "$dir/replay.txt"
    sed 's/^/    /' "$dir/replay.txt"
    # One response one cycle later, on the 101st row (line 102).
    awk -F, -v OFS=, 'NR == 102 {$10 += 1; $11 += 10000} {print}' "$csv" >"$dir/altered.csv"
    "$replay" "$dir/altered.csv" --config "$dir/out/config.cfg" >"$dir/altered.txt" 2>&1
    check "$model: an altered response fails the replay (exit 1)" test $? -eq 1
    check "$model: the difference names its line" grep -q "altered.csv:102: .*the trace says" \
        "$dir/altered.txt"
    sed 's/^/    /' "$dir/altered.txt"
done

other=ideal
"$replay" "$tmp/ddr3/trace.csv" --config "$tmp/ddr3/out/config.cfg" --set ddr.model=$other \
    >"$tmp/other.txt" 2>&1
check "a ddr3 trace replayed with ideal fails (exit 1)" test $? -eq 1

# refused NAME ARGS...: binofeat-sim exits 2 with one line on stderr and writes nothing.
refused() {
    local name=$1
    shift
    rm -rf "$tmp/refused"
    mkdir "$tmp/refused"
    "$sim" "${small[@]}" --out "$tmp/refused/out" "$@" >"$tmp/refused.out" 2>"$tmp/refused.err"
    check "$name: exit 2" test $? -eq 2
    check "$name: one line on stderr" test "$(wc -l <"$tmp/refused.err")" -eq 1
    check "$name: names --ddr-trace" grep -q "binofeat-sim: error: --ddr-trace" "$tmp/refused.err"
    check "$name: nothing written" test -z "$(ls -A "$tmp/refused")"
    sed 's/^/    /' "$tmp/refused.err"
}
refused "a trace in a folder that does not exist" --ddr-trace "$tmp/refused/no/trace.csv"
refused "a trace that names a folder" --ddr-trace "$tmp/refused"
refused "a trace ending in .stl" --ddr-trace "$tmp/refused/trace.stl"
mkdir -p "$tmp/stl_folder/trace.stl"
refused "a trace whose .stl is a folder" --ddr-trace "$tmp/stl_folder/trace.csv"

# A run that fails after its simulation (a --vcd-start past its end) leaves no trace, and an
# earlier trace as it was.
mkdir -p "$tmp/failed"
echo earlier >"$tmp/failed/trace.csv"
"$sim" "${small[@]}" --vcd --vcd-start 100000000 --ddr-trace "$tmp/failed/trace.csv" \
    --out "$tmp/failed/out" >/dev/null 2>"$tmp/failed.err"
check "a failed run: exit 2" test $? -eq 2
check "a failed run: the earlier trace as it was" test "$(cat "$tmp/failed/trace.csv")" = earlier
check "a failed run: no STL, no temporary file" test "$(ls -A "$tmp/failed")" = trace.csv

# The replay refuses what is not a trace in one line, exit 2.
printf 'not,a,trace\n' >"$tmp/bad.csv"
"$replay" "$tmp/bad.csv" >/dev/null 2>"$tmp/bad.err"
check "the replay refuses a file that is not a trace (exit 2)" test $? -eq 2
check "in one line" test "$(wc -l <"$tmp/bad.err")" -eq 1
sed 's/^/    /' "$tmp/bad.err"
"$replay" "$tmp/none.csv" >/dev/null 2>"$tmp/none.err"
check "the replay refuses a missing file (exit 2)" test $? -eq 2
{ head -1 "$tmp/ddr3/trace.csv"; echo "1,2,3"; } >"$tmp/short.csv"
"$replay" "$tmp/short.csv" >/dev/null 2>"$tmp/short.err"
check "the replay refuses a short row (exit 2)" test $? -eq 2
check "naming its line" grep -q "short.csv:2: " "$tmp/short.err"
exit $fail
