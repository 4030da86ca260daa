#!/usr/bin/env bash
# binofeat-explore end to end: a match-core sweep on the paper preset through the local engine
# (three rows, fps rising with the cores until the matcher stops being the bottleneck, an
# index.html, a second run that skips every point), the same sweep through GNU parallel on an
# ssh login to this machine (an sshd started and stopped here; skipped only if it cannot
# start), and through a single-node Slurm (munge, slurmctld, slurmd started and stopped here;
# skipped only if Slurm cannot start). Every engine must give the same table.
# usage: test_explore.sh BUILD_DIR [local|parallel|slurm]...
set -uo pipefail
build=$1
shift
engines=("$@")
[ ${#engines[@]} -gt 0 ] || engines=(local parallel slurm)
src=$(cd "$(dirname "$0")/.." && pwd)
explore="$build/binofeat-explore"
tmp=$(mktemp -d /tmp/binofeat_explore.XXXXXX)
pids=()
started_munge=0
cleanup() {
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
    sleep 1
    for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
    [ "$started_munge" = 1 ] && pkill -x munged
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
rows = json.load(open(sys.argv[1] + "/results.json"))
for r in rows:
    r.pop("point", None)
print(json.dumps(rows, sort_keys=True))
PY
}

for engine in "${engines[@]}"; do
    case $engine in
    local)
        "$explore" "${sweep[@]}" --out "$tmp/local" >"$tmp/local.txt" 2>&1
        check "local engine exits 0" test $? -eq 0
        check "three rows" test "$(($(wc -l <"$tmp/local/results.csv") - 1))" -eq 3
        /usr/bin/python3 - "$tmp/local" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1] + "/results.json"))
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
        table "$tmp/local" >"$tmp/local.table"
        # A bad axis is one line naming it, before anything runs.
        "$explore" --sweep me.coresx=1,2 --out "$tmp/bad" >/dev/null 2>"$tmp/bad.txt"
        check "an unknown parameter is an error" test $? -ne 0
        check "the error names it" grep -q "me.coresx" "$tmp/bad.txt"
        check "nothing was run" test ! -e "$tmp/bad/points"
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
            runuser -u munge -- /usr/sbin/munged 2>"$tmp/munge.txt" && started_munge=1
        fi
        if ! munge -n </dev/null | unmunge >/dev/null 2>&1; then
            echo "SKIPPED: slurm engine: munge cannot start ($(head -1 "$tmp/munge.txt" 2>/dev/null))"
            continue
        fi
        host=$(hostname -s)
        s=$tmp/slurm
        mkdir -p "$s/state" "$s/spool"
        port=$((20000 + RANDOM % 20000))
        cat >"$s/slurm.conf" <<CFG
ClusterName=binofeat
SlurmctldHost=$host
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
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=explore Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CFG
        export SLURM_CONF=$s/slurm.conf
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
