#!/usr/bin/env bash
# binofeat-explore end to end: a match-core sweep on the paper preset through the local engine
# (three rows, fps rising with the cores until the matcher stops being the bottleneck, an
# index.html, a second run that skips every point), the same sweep through GNU parallel on an
# ssh login to this machine (an sshd started and stopped here; skipped only if it cannot
# start), and through a single-node Slurm (munge, slurmctld, slurmd started and stopped here;
# skipped only if Slurm cannot start). Every engine must give the same table. With the local
# engine also: SIGINT stops a sweep (exit 130, the points marked interrupted, a resume runs them
# again) and a second signal at once; every value, the grid's size, --out, the sweep file and the
# engine are checked before anything is made; a failed point makes exit 5; the result files and
# the page are written whole (a full disk is a one-line error that leaves them as they were).
# Only processes this script started are stopped, by their PIDs.
# usage: test_explore.sh BUILD_DIR [local|parallel|slurm]...
set -uo pipefail
build=$1
shift
engines=("$@")
[ ${#engines[@]} -gt 0 ] || engines=(local parallel slurm)
src=$(cd "$(dirname "$0")/.." && pwd)
explore="$build/binofeat-explore"
tmp=$(mktemp -d /tmp/binofeat_explore.XXXXXX)
pids=()    # daemons this script started (sshd, munged, slurmctld, slurmd)
groups=()  # process groups of the sweeps started in the background (setsid)
mounted=""
cleanup() {
    for g in "${groups[@]}"; do kill -KILL -- "-$g" 2>/dev/null; done
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
    sleep 1
    for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
    [ -n "$mounted" ] && umount "$mounted"
    rm -rf "$tmp"
}
trap cleanup EXIT
fail=0
check() {  # check NAME CONDITION...
    local name=$1
    shift
    if "$@"; then echo "ok: $name"; else echo "FAILED: $name"; fail=1; fi
}
sweep=(--config "$src/configs/paper.cfg" --sweep me.cores=1,2,4 --set algo.threshold=5 --frames 8
       --jobs 2)

# The table without the folder names (which hold the output paths) and wall-clock figures.
table() {
    /usr/bin/python3 - "$1" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1] + "/results.json"))["points"]
for r in rows:
    r.pop("point", None)
print(json.dumps(rows, sort_keys=True))
PY
}

# One figure of every row of DIR/results.json, space-separated: rows DIR FIELD.
rows() {
    /usr/bin/python3 -c 'import json, sys
print(" ".join(str(r.get(sys.argv[2])) for r in json.load(open(sys.argv[1] + "/results.json"))["points"]))' "$1" "$2"
}
# One field of DIR/results.json's object, as JSON with sorted keys: result DIR FIELD.
result() {
    /usr/bin/python3 -c 'import json, sys
print(json.dumps(json.load(open(sys.argv[1] + "/results.json")).get(sys.argv[2]), sort_keys=True))' "$1" "$2"
}
# The file is one line, "binofeat-explore: error: ..." matching the pattern.
one_error_line() {  # one_error_line FILE PATTERN
    [ "$(wc -l <"$1")" -eq 1 ] && grep -q "^binofeat-explore: error: .*$2" "$1"
}
# The file (after the progress lines of a sweep) has one error line and it matches the pattern.
ends_in_error_line() {  # ends_in_error_line FILE PATTERN
    [ "$(grep -c '^binofeat-explore: error: ' "$1")" -eq 1 ] && tail -1 "$1" | grep -q "^binofeat-explore: error: .*$2"
}
# refused NAME PATTERN OUT ARGS...: exit 2, one line matching PATTERN, OUT not made. The
# explore's environment gets the assignments in the array explore_env, if any.
explore_env=()
refused() {
    local name=$1 pattern=$2 out=$3
    shift 3
    env "${explore_env[@]}" "$explore" "$@" --out "$out" >/dev/null 2>"$tmp/refused.txt"
    local rc=$?
    check "$name: exit 2" test "$rc" -eq 2
    check "$name: one line saying so" one_error_line "$tmp/refused.txt" "$pattern"
    [ "$rc" -eq 2 ] && one_error_line "$tmp/refused.txt" "$pattern" || sed 's/^/    /' "$tmp/refused.txt"
    check "$name: --out not made" test ! -e "$out"
}

# A slow sweep (two points of 5000 frames) started in the background in a session of its own
# (so the script can stop whatever it left); returns once both points run.
slow=(--config "$src/configs/paper.cfg" --sweep me.cores=1,2 --jobs 2 --no-report)
start_slow_sweep() {  # start_slow_sweep OUT; sets sweep_pid
    setsid "$explore" "${slow[@]}" --frames 5000 --out "$1" >"$1.out" 2>"$1.err" &
    sweep_pid=$!
    groups+=("$sweep_pid")
    for _ in $(seq 1 100); do
        [ "$(ls "$1/points" 2>/dev/null | wc -l)" -ge 2 ] && break
        sleep 0.2
    done
    sleep 2  # into their frame loops
}
wait_sweep() {  # wait_sweep SECONDS: sets sweep_rc, 124 if the sweep did not end in time
    for _ in $(seq 1 $(($1 * 5))); do
        kill -0 "$sweep_pid" 2>/dev/null || break
        sleep 0.2
    done
    if kill -0 "$sweep_pid" 2>/dev/null; then
        kill -KILL -- "-$sweep_pid" 2>/dev/null
        wait "$sweep_pid" 2>/dev/null
        sweep_rc=124
    else
        wait "$sweep_pid"
        sweep_rc=$?
    fi
    groups=()  # ended: its number may be reused, so it is not signalled again
}

# The question of issue 19: which design keeps 162 fps at algo.threshold=5 with room for 4096
# records a multi-buffer section? The fewest match cores that do: 8 (1, 2 and 4 cores give
# about 30, 59 and 118 fps at 4 frames, as at 8).
question_checks() {
    local q=(--config "$src/configs/paper.cfg" --set algo.threshold=5 --set algo.max_records=4096
             --sweep me.cores=1,2,4,8,16 --sweep eth.rate_mbps=100,1000 --goal 'fps>=162'
             --minimize me.cores --frames 4 --jobs 2 --no-report)
    "$explore" "${q[@]}" --out "$tmp/question" >"$tmp/question.out" 2>"$tmp/question.err"
    check "the question: exit 0" test $? -eq 0
    check "the question: one line answers me.cores=8" test "$(grep -c '^answer: me.cores=8, eth.rate_mbps=100: fps 162.76, me.cores 8 ' "$tmp/question.out")" -eq 1
    /usr/bin/python3 - "$tmp/question" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1] + "/results.json"))
a = d["answer"]
ok = a["point"] == "0006_me.cores=8_eth.rate_mbps=100" and a["values"] == {"me.cores": 8, "eth.rate_mbps": 100}
ok = ok and a["figures"]["fps"] >= 162 and a["figures"]["me.cores"] == 8 and d["answer_reason"] is None
ok = ok and d["goals"] == [{"goal": "fps>=162", "figure": "fps", "op": ">=", "value": 162}]
ok = ok and d["minimize"] == "me.cores" and len(d["points"]) == 10 and d["nearest"] == []
sys.exit(0 if ok else 1)
EOF
    check "the question: results.json holds the answer, the goals and the rows" test $? -eq 0
    # A goal no point meets: no answer, the nearest points and what they missed. The goals are
    # not part of a point's key: nothing runs again.
    "$explore" "${q[@]}" --goal 'fps>=170' --out "$tmp/question" >"$tmp/none.out" 2>"$tmp/none.err"
    check "no answer: exit 0" test $? -eq 0
    check "no answer: nothing runs again" grep -q "10 already done, 0 to run" "$tmp/none.err"
    check "no answer: one line saying the nearest and what they missed" grep -q "^answer: none: no point is ok and meets fps>=162, fps>=170; the nearest: 0006_me.cores=8_eth.rate_mbps=100 (fps 162.76, not >=170)" "$tmp/none.out"
    /usr/bin/python3 - "$tmp/question" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1] + "/results.json"))
n = d["nearest"]
ok = d["answer"] is None and "fps>=170" in d["answer_reason"] and len(n) == 3
ok = ok and n[0]["point"] == "0006_me.cores=8_eth.rate_mbps=100" and n[0]["status"] == "ok"
ok = ok and [m["goal"] for m in n[0]["missed"]] == ["fps>=170"] and 162 < n[0]["missed"][0]["value"] < 163
sys.exit(0 if ok else 1)
EOF
    check "no answer: results.json says why (answer null, answer_reason, nearest)" test $? -eq 0
    # A degraded point never qualifies (a wrapper marks the 8-core point degraded): 16 cores.
    cat >"$tmp/sim_degraded" <<SH
#!/bin/bash
args=("\$@")
"$build/binofeat-sim" "\$@"
rc=\$?
for ((i = 0; i < \${#args[@]}; i++)); do [ "\${args[i]}" = --out ] && out=\${args[i + 1]}; done
case " \$* " in
*" me.cores=8 "*) sed -i '0,/"status": "ok"/s//"status": "degraded"/' "\$out/stats.json" ;;
esac
exit \$rc
SH
    chmod +x "$tmp/sim_degraded"
    "$explore" --config "$src/configs/paper.cfg" --set algo.threshold=5 --set algo.max_records=4096 \
        --sweep me.cores=4,8,16 --goal 'fps>=162' --goal 'drops.records==0' --minimize me.cores \
        --frames 2 --jobs 2 --no-report --sim "$tmp/sim_degraded" --out "$tmp/degraded" >"$tmp/degraded.out" 2>&1
    check "a degraded point: counted" grep -q "3 points: 2 ok, 1 degraded" "$tmp/degraded.out"
    check "a degraded point never qualifies" grep -q "^answer: me.cores=16: fps 162.76, drops.records 0, me.cores 16 " "$tmp/degraded.out"
    # The figures are checked before anything runs.
    local one=(--config "$src/configs/paper.cfg" --frames 2 --sweep me.cores=1)
    refused "an unknown figure in --goal, with close names" "--goal 'fsp>=162': unknown figure 'fsp' (close names: fps" \
        "$tmp/r_goal" "${one[@]}" --goal 'fsp>=162'
    refused "an unknown per-block figure" "unknown figure 'utilisation.match_exec' (close names: utilisation.match_executor" \
        "$tmp/r_block" "${one[@]}" --goal 'utilisation.match_exec<=0.5'
    refused "an unknown figure in --minimize" "--minimize resources.lutt: unknown figure 'resources.lutt' (close names: resources.lut" \
        "$tmp/r_minimize" "${one[@]}" --minimize resources.lutt
    refused "a goal that is not FIGURE OP NUMBER" "--goal 'fps': expected FIGURE OP NUMBER" "$tmp/r_syntax" "${one[@]}" --goal fps
    refused "a goal whose number is not one" "'fast' is not a number" "$tmp/r_number" "${one[@]}" --goal 'fps>=fast'
    refused "a goal on a column that is not a number" "'bottleneck' is not a number" "$tmp/r_text" "${one[@]}" --goal 'bottleneck==1'
}

# Resuming never reuses results of another configuration: a point is done only if its
# point.json (every effective parameter, --frames, --sim-args, input files, the simulator's
# hash) is what would run now.
resume_checks() {
    cp -a "$tmp/local" "$tmp/resume"
    "$explore" "${sweep[@]}" --set algo.threshold=6 --no-report --out "$tmp/resume" >/dev/null 2>"$tmp/resume.err"
    check "a resume with another --set: exit 0" test $? -eq 0
    check "a resume with another --set runs every point again" grep -q "0 already done, 3 to run" "$tmp/resume.err"
    check "and says why in one line" grep -qx "binofeat-explore: 3 points re-run: the configuration changed (algo.threshold 5 -> 6)" "$tmp/resume.err"
    /usr/bin/python3 - "$tmp/resume" "$tmp/local" <<'EOF'
import json, sys
new, old = (json.load(open(d + "/results.json"))["points"] for d in sys.argv[1:3])
ok = len(new) == 3
for r in new:
    stats = json.load(open(sys.argv[1] + "/points/" + r["point"] + "/stats.json"))
    ok = ok and stats["config"]["algo.threshold"] == 6
ok = ok and [r["matches"] for r in new] != [r["matches"] for r in old]
sys.exit(0 if ok else 1)
EOF
    check "no row is from the old configuration" test $? -eq 0
    "$explore" "${sweep[@]}" --set algo.threshold=6 --no-report --out "$tmp/resume" >/dev/null 2>"$tmp/resume2.err"
    check "the same command again runs nothing" grep -q "3 already done, 0 to run" "$tmp/resume2.err"
    "$explore" "${sweep[@]}" --set algo.threshold=6 --frames 4 --no-report --out "$tmp/resume" >/dev/null 2>"$tmp/resume3.err"
    check "another --frames runs every point again" grep -qx "binofeat-explore: 3 points re-run: --frames changed (8 -> 4)" "$tmp/resume3.err"
    rm "$(ls -d "$tmp"/resume/points/0001*)/point.json"
    "$explore" "${sweep[@]}" --set algo.threshold=6 --frames 4 --no-report --out "$tmp/resume" >/dev/null 2>"$tmp/resume4.err"
    check "a point without point.json (an older sweep) runs again" grep -qx "binofeat-explore: 1 point re-run: no point.json (made by an older binofeat-explore)" "$tmp/resume4.err"
    # Another simulator binary (a wrapper edited), an input file that changed (a DDR timing file).
    printf '#!/bin/bash\nexec "%s/binofeat-sim" "$@"\n' "$build" >"$tmp/sim_wrapper" && chmod +x "$tmp/sim_wrapper"
    cp "$src/configs/ddr3/zc706_ddr3_1066_x32.cfg" "$tmp/timing.cfg"
    local small=(--config "$src/configs/paper.cfg" --sweep me.cores=4 --frames 2 --no-report
                 --sim "$tmp/sim_wrapper" --set ddr.timing="$tmp/timing.cfg" --out "$tmp/rebuilt")
    "$explore" "${small[@]}" >/dev/null 2>&1
    echo "# rebuilt" >>"$tmp/sim_wrapper"
    "$explore" "${small[@]}" >/dev/null 2>"$tmp/rebuilt.err"
    check "another simulator binary runs the point again" grep -qx "binofeat-explore: 1 point re-run: the simulator binary changed" "$tmp/rebuilt.err"
    echo "# edited" >>"$tmp/timing.cfg"
    "$explore" "${small[@]}" >/dev/null 2>"$tmp/input.err"
    check "an input file that changed runs the point again" grep -qx "binofeat-explore: 1 point re-run: an input file changed ($tmp/timing.cfg)" "$tmp/input.err"
}

# Progress: a plain line at most every 5 seconds and no carriage return when stderr is not a
# terminal; on a terminal one line rewritten in place, the ETA only once a point has finished.
progress_checks() {
    check "progress in a log: no carriage return" test "$(grep -c $'\r' "$tmp/local.txt")" -eq 0
    # At most one line per 5 s of the sweep's own time (its last line says how long it took; a
    # sanitized or loaded run is slower), plus the last one.
    local took
    took=$(sed -n 's/^binofeat-explore: 3 done (0 skipped) in \([0-9]*\) s$/\1/p' "$tmp/local.txt")
    check "progress in a log: one line a 5 s, and the last" test "$(grep -c '^binofeat-explore: .* done (' "$tmp/local.txt")" -le $(( ${took:-0} / 5 + 2 ))
    check "progress in a log: the last line" grep -q "^binofeat-explore: 3 done (0 skipped) in [0-9]* s$" "$tmp/local.txt"
    if script -qec true /dev/null >/dev/null 2>&1; then
        script -qec "$(printf '%q ' "$explore" "${slow[@]}" --frames 2 --out "$tmp/tty")" /dev/null >"$tmp/tty.txt" 2>&1
        check "progress on a terminal: the line is rewritten" grep -q $'\rbinofeat-explore: 1 done (0 skipped), 1 running, 0 left, ETA' "$tmp/tty.txt"
        check "progress on a terminal: no ETA before a point finished" test "$(tr '\r' '\n' <"$tmp/tty.txt" | grep -c '^binofeat-explore: 0 done.*ETA')" -eq 0
    else
        echo "SKIPPED: progress on a terminal: 'script' cannot make one here"
    fi
}

local_checks() {
    # SIGINT: the running points stop at a frame boundary, the results are written, exit 130.
    start_slow_sweep "$tmp/int"
    kill -INT "$sweep_pid"
    wait_sweep 60
    check "SIGINT stops the sweep with exit 130" test "$sweep_rc" -eq 130
    check "the results are written" test -s "$tmp/int/results.json"
    check "both points are marked interrupted" test "$(rows "$tmp/int" status 2>/dev/null)" = "interrupted interrupted"
    check "with binofeat-sim's exit code 130" test "$(rows "$tmp/int" exit_code 2>/dev/null)" = "130 130"
    check "the summary counts them" grep -q "2 interrupted" "$tmp/int.out"
    "$explore" "${slow[@]}" --frames 2 --out "$tmp/int" >"$tmp/int2.out" 2>"$tmp/int2.err"
    check "a resume exits 0" test $? -eq 0
    check "a resume runs the interrupted points again" grep -q "0 already done, 2 to run" "$tmp/int2.err"
    check "and they are ok" test "$(rows "$tmp/int" status)" = "ok ok"
    # A second signal: the points stop at once, the sweep ends at once, nothing is gathered.
    start_slow_sweep "$tmp/twice"
    kill -INT "$sweep_pid"
    kill -TERM "$sweep_pid"
    wait_sweep 10
    check "a second signal ends the sweep at once with 128 + it" test "$sweep_rc" -eq 143
    check "nothing is gathered then" test ! -e "$tmp/twice/results.json"
    for _ in $(seq 1 50); do
        [ "$(cat "$tmp"/twice/points/*/exit_code 2>/dev/null | wc -l)" -eq 2 ] && break
        sleep 0.2
    done
    check "the points stopped too" test "$(cat "$tmp"/twice/points/*/exit_code 2>/dev/null | grep -cE '^(130|143)$')" -eq 2

    # Everything is checked before anything is made.
    local paper=(--config "$src/configs/paper.cfg" --frames 2)
    refused "every value of an axis is checked" "'abc'" "$tmp/r_value" "${paper[@]}" --sweep me.cores=1,abc
    refused "a range with more values than --max-points" "8 values, more than --max-points 5" \
        "$tmp/r_range" "${paper[@]}" --max-points 5 --sweep me.cores=1:8:+1
    # (From -1, which binofeat-sim refuses: a check that missed the range would stop there
    # rather than run 10000 points.)
    refused "a range above the default limit of 10000" "20000 values, more than --max-points 10000" \
        "$tmp/r_range2" "${paper[@]}" --sweep me.cores=-1:19998:+1
    refused "a grid with more points than --max-points" "6 points (3 x 2), more than --max-points 5" \
        "$tmp/r_grid" "${paper[@]}" --max-points 5 --sweep me.cores=1,2,3 --sweep algo.threshold=5,6
    mkdir -p "$tmp/a_folder"
    refused "a value given twice on an axis" "'2' is given twice" "$tmp/r_twice" "${paper[@]}" --sweep me.cores=1,2,2
    refused "--jobs that is not a whole number" "--jobs needs a whole number" "$tmp/r_jobs" "${paper[@]}" --sweep me.cores=1 --jobs 2x
    refused "a sweep file that is a folder" "is a folder" "$tmp/r_file" "${paper[@]}" --sweep-file "$tmp/a_folder"
    refused "a missing parent of --out" "does not exist" "$tmp/no_such/sweep" "${paper[@]}" --sweep me.cores=1
    mkdir -p "$tmp/foreign" && echo "mine" >"$tmp/foreign/notes.txt"
    "$explore" "${paper[@]}" --sweep me.cores=1 --out "$tmp/foreign" >/dev/null 2>"$tmp/refused.txt"
    check "a folder that is neither empty nor a sweep: exit 2" test $? -eq 2
    check "a folder that is neither empty nor a sweep: one line" one_error_line "$tmp/refused.txt" "neither empty nor a sweep"
    check "a folder that is neither empty nor a sweep: left alone" test "$(ls -A "$tmp/foreign")" = notes.txt
    mkdir -p "$tmp/empty_path" && : >"$tmp/logins"
    explore_env=(PATH="$tmp/empty_path")
    refused "the parallel engine without GNU parallel" "GNU parallel is not installed" \
        "$tmp/r_parallel" "${paper[@]}" --sweep me.cores=1 --engine parallel --sshloginfile "$tmp/logins"
    explore_env=()

    # A failed point (binofeat-sim exits 2: a wrapper makes one) gives exit 5; an unsustainable
    # one is a point that ran (exit 0 without the failure).
    cat >"$tmp/sim_failing" <<SH
#!/bin/bash
case " \$* " in
*" --list-params "*) ;;
*" ddr.bytes_per_cycle=16 "*) echo "binofeat-sim: error: injected failure" >&2; exit 2 ;;
esac
exec "$build/binofeat-sim" "\$@"
SH
    chmod +x "$tmp/sim_failing"
    local ddr=("${paper[@]}" --set ddr.model=ideal --no-report --sim "$tmp/sim_failing")
    "$explore" "${ddr[@]}" --sweep ddr.bytes_per_cycle=1,8,16 --out "$tmp/failing" >"$tmp/failing.out" 2>&1
    check "a failed point makes exit 5" test $? -eq 5
    check "the summary counts every status" grep -q "3 points: 1 ok, 0 degraded, 1 failed, 0 interrupted, 1 other (1 unsustainable)" "$tmp/failing.out"
    check "the failed point is a row saying why" test "$(rows "$tmp/failing" reason | grep -c 'injected failure')" -eq 1
    "$explore" "${ddr[@]}" --sweep ddr.bytes_per_cycle=1,8 --out "$tmp/unsustainable" >/dev/null 2>&1
    check "an unsustainable point still exits 0" test $? -eq 0

    # The result files are written whole: one that cannot be replaced is an error naming it.
    rm -f "$tmp/local/results.csv" && mkdir -p "$tmp/local/results.csv/x"
    "$explore" "${sweep[@]}" --out "$tmp/local" >/dev/null 2>"$tmp/blocked.txt"
    check "a result file that cannot be written: exit 2" test $? -eq 2
    check "a result file that cannot be written: one line naming it" ends_in_error_line "$tmp/blocked.txt" "cannot write '.*results.csv'"
    rm -rf "$tmp/local/results.csv"
    # A full disk (a small tmpfs; skipped if this machine cannot mount one) leaves the table and
    # the page as they were.
    mkdir -p "$tmp/small_disk"
    if mount -t tmpfs -o size=16m tmpfs "$tmp/small_disk" 2>/dev/null; then
        mounted=$tmp/small_disk
        "$explore" "${paper[@]}" --sweep me.cores=1,2 --jobs 2 --out "$tmp/small_disk/s" >/dev/null 2>&1
        cp "$tmp/small_disk/s/results.json" "$tmp/results.before"
        cp "$tmp/small_disk/s/index.html" "$tmp/index.before"
        dd if=/dev/zero of="$tmp/small_disk/filler" bs=64k 2>/dev/null
        "$explore" "${paper[@]}" --sweep me.cores=1,2 --jobs 2 --out "$tmp/small_disk/s" >/dev/null 2>"$tmp/full.txt"
        check "a full disk: exit 2" test $? -eq 2
        check "a full disk: one line naming the file" ends_in_error_line "$tmp/full.txt" "cannot write '.*results.json': the disk is full"
        check "a full disk: results.json as it was" cmp -s "$tmp/results.before" "$tmp/small_disk/s/results.json"
        /usr/bin/python3 "$src/tools/report.py" sweep "$tmp/small_disk/s" >/dev/null 2>"$tmp/full_page.txt"
        check "a full disk: the page cannot be drawn" grep -q "cannot write '$tmp/small_disk/s/.*': the disk is full" "$tmp/full_page.txt"
        check "a full disk: index.html as it was" cmp -s "$tmp/index.before" "$tmp/small_disk/s/index.html"
        check "a full disk: no temporary file left" test -z "$(ls -A "$tmp/small_disk/s" | grep tmp)"
        umount "$tmp/small_disk" && mounted=""
    else
        echo "SKIPPED: the full-disk checks: cannot mount a tmpfs here"
    fi
}

for engine in "${engines[@]}"; do
    case $engine in
    local)
        "$explore" "${sweep[@]}" --out "$tmp/local" >"$tmp/local.txt" 2>&1
        check "local engine exits 0" test $? -eq 0
        check "three rows" test "$(($(wc -l <"$tmp/local/results.csv") - 1))" -eq 3
        /usr/bin/python3 - "$tmp/local" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1] + "/results.json"))["points"]
fps = [r["fps"] for r in sorted(rows, key=lambda r: r["me.cores"])]
bott = [r["bottleneck"] for r in sorted(rows, key=lambda r: r["me.cores"])]
print("fps", fps, "bottlenecks", bott)
# fps rises with the cores while the matcher limits, and stays once it no longer does.
ok = bott[0] == "match_executor" and all(b >= a * 0.999 for a, b in zip(fps, fps[1:]))
ok = ok and fps[1] > fps[0] * 1.2
sys.exit(0 if ok else 1)
PY
        check "fps rises with the cores until the matcher stops limiting" test $? -eq 0
        check "index.html written" test -s "$tmp/local/index.html"
        check "a point's own folder is kept" test -s "$(ls -d "$tmp"/local/points/0000*)/stats.json"
        "$explore" "${sweep[@]}" --out "$tmp/local" >"$tmp/local2.txt" 2>&1
        check "a second run skips every point" grep -q "3 already done, 0 to run" "$tmp/local2.txt"
        # --reports: every point's run report, linked from the page.
        "$explore" "${sweep[@]}" --reports --out "$tmp/local" >/dev/null 2>&1
        check "--reports: a run report per point" test "$(ls "$tmp"/local/points/*/report.html 2>/dev/null | wc -l)" -eq 3
        check "--reports: the page links them" grep -q "report.html" "$tmp/local/index.html"
        table "$tmp/local" >"$tmp/local.table"
        # A bad axis is one line naming it, before anything runs.
        "$explore" --sweep me.coresx=1,2 --out "$tmp/bad" >/dev/null 2>"$tmp/bad.txt"
        check "an unknown parameter is an error" test $? -ne 0
        check "the error names it" grep -q "me.coresx" "$tmp/bad.txt"
        check "nothing was run" test ! -e "$tmp/bad"
        progress_checks
        question_checks
        resume_checks
        local_checks
        ;;
    parallel)
        if ! command -v parallel >/dev/null || ! [ -x /usr/sbin/sshd ]; then
            echo "SKIPPED: parallel engine: GNU parallel or sshd is not installed"
            continue
        fi
        mkdir -p "$tmp/ssh"
        ssh-keygen -q -t ed25519 -N '' -f "$tmp/ssh/host" && ssh-keygen -q -t ed25519 -N '' -f "$tmp/ssh/id"
        cp "$tmp/ssh/id.pub" "$tmp/ssh/authorized_keys"
        chmod 600 "$tmp/ssh/authorized_keys"
        port=$((20000 + RANDOM % 20000))
        cat >"$tmp/ssh/sshd_config" <<CFG
Port $port
ListenAddress 127.0.0.1
HostKey $tmp/ssh/host
AuthorizedKeysFile $tmp/ssh/authorized_keys
PidFile $tmp/ssh/sshd.pid
PermitRootLogin yes
PasswordAuthentication no
StrictModes no
UsePAM no
CFG
        mkdir -p /run/sshd
        /usr/sbin/sshd -f "$tmp/ssh/sshd_config" -E "$tmp/ssh/sshd.log"
        sleep 1
        [ -s "$tmp/ssh/sshd.pid" ] && pids+=("$(cat "$tmp/ssh/sshd.pid")")
        ssh_cmd="ssh -p $port -i $tmp/ssh/id -o StrictHostKeyChecking=no -o UserKnownHostsFile=/dev/null -o BatchMode=yes -o LogLevel=ERROR"
        if ! $ssh_cmd "$(id -un)@127.0.0.1" true 2>"$tmp/ssh/login.txt"; then
            echo "SKIPPED: parallel engine: no ssh login to this machine ($(head -1 "$tmp/ssh/login.txt"))"
            continue
        fi
        echo "2/$ssh_cmd $(id -un)@127.0.0.1" >"$tmp/ssh/logins"
        "$explore" "${sweep[@]}" --engine parallel --sshloginfile "$tmp/ssh/logins" --out "$tmp/parallel" \
            >"$tmp/parallel.txt" 2>&1
        check "parallel engine exits 0" test $? -eq 0
        check "the points ran over ssh" grep -q "127.0.0.1" "$tmp/parallel/parallel.log"
        table "$tmp/parallel" >"$tmp/parallel.table"
        [ -s "$tmp/local.table" ] && check "parallel gives the local table" cmp -s "$tmp/local.table" "$tmp/parallel.table"
        ;;
    slurm)
        if ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
            echo "SKIPPED: slurm engine: slurm-wlm or munge is not installed"
            continue
        fi
        if ! pgrep -x munged >/dev/null; then
            mkdir -p /run/munge && chown munge:munge /run/munge 2>/dev/null
            if [ ! -s /etc/munge/munge.key ]; then
                dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
                chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
            fi
            rm -f /run/munge/munged.pid
            if runuser -u munge -- /usr/sbin/munged 2>"$tmp/munge.txt"; then
                # The daemon's own PID (it forks), so that only it is stopped at the end.
                munged_pid=$(cat /run/munge/munged.pid 2>/dev/null)
                [ -n "$munged_pid" ] && [ "$(cat "/proc/$munged_pid/comm" 2>/dev/null)" = munged ] &&
                    pids+=("$munged_pid")
            fi
        fi
        if ! munge -n </dev/null | unmunge >/dev/null 2>&1; then
            echo "SKIPPED: slurm engine: munge cannot start ($(head -1 "$tmp/munge.txt" 2>/dev/null))"
            continue
        fi
        host=$(hostname -s)
        s=$tmp/slurm_daemons  # not the sweep's --out: that must be new, empty or a sweep
        mkdir -p "$s/state" "$s/spool"
        port=$((20000 + RANDOM % 20000))
        cat >"$s/slurm.conf" <<CFG
ClusterName=binofeat
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmctldLogFile=$s/slurmctld.log
SlurmdLogFile=$s/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=explore Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CFG
        export SLURM_CONF=$s/slurm.conf
        # Its controller is not started yet: refused before anything is submitted or made.
        refused "a Slurm controller that does not answer" "engine slurm: the Slurm controller does not answer" \
            "$tmp/r_slurm" "${sweep[@]}" --engine slurm
        slurmctld -f "$SLURM_CONF" && sleep 1 && [ -s "$s/slurmctld.pid" ] && pids+=("$(cat "$s/slurmctld.pid")")
        slurmd -f "$SLURM_CONF" && sleep 2 && [ -s "$s/slurmd.pid" ] && pids+=("$(cat "$s/slurmd.pid")")
        up=0
        for _ in $(seq 1 20); do
            sinfo -h -o %T 2>/dev/null | grep -q idle && { up=1; break; }
            sleep 1
        done
        if [ "$up" != 1 ]; then
            echo "SKIPPED: slurm engine: the single-node Slurm did not come up ($(tail -1 "$s/slurmctld.log" 2>/dev/null))"
            continue
        fi
        "$explore" "${sweep[@]}" --engine slurm --out "$tmp/slurm" >"$tmp/slurm.txt" 2>&1
        check "slurm engine exits 0" test $? -eq 0
        check "one array task per point" test "$(ls "$tmp"/slurm/points/slurm-*.log 2>/dev/null | wc -l)" -eq 3
        table "$tmp/slurm" >"$tmp/slurm.table"
        [ -s "$tmp/local.table" ] && check "slurm gives the local table" cmp -s "$tmp/local.table" "$tmp/slurm.table"
        ;;
    esac
done
[ "$fail" = 0 ] && echo "all checks passed"
exit "$fail"
