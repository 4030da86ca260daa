#!/usr/bin/env bash
# README's two commands the way a new machine sees them: a minimal Debian 12 root made with
# debootstrap, a clone of the current branch's last commit in it, and each of README's two
# commands run there as root with nothing of this machine's environment. Prints how long each
# took; exits non-zero if either fails. docs/fresh_root.md.
#
#   bash scripts/fresh-root.sh [--keep] [--dir DIR] [--mirror URL] [--offline]
#
# --keep leaves the root (and its build) in DIR for a look afterwards; --dir puts it there
# (default: a new folder under /var/tmp); --mirror is the Debian mirror (default: the first one
# this machine's apt sources name); --offline runs the second command in a network namespace of
# its own with only a loopback (nothing can be fetched; in a gVisor sandbox Slurm cannot bind
# there). Needs root. Each command has its own mount and PID namespaces.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)

keep=0
offline=0
dir=""
mirror=""
while [ $# -gt 0 ]; do
  case "$1" in
    --keep) keep=1 ;;
    --dir) dir="$2"; shift ;;
    --mirror) mirror="$2"; shift ;;
    --offline) offline=1 ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "fresh-root.sh: error: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

fail() { echo "fresh-root.sh: error: $*" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || fail "needs root (debootstrap, chroot and namespaces)"
for tool in debootstrap unshare chroot ip git; do
  command -v "$tool" >/dev/null || fail "'$tool' is missing: bash scripts/setup.sh installs it"
done
if [ -z "$mirror" ]; then
  mirror=$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.sources \
             /etc/apt/sources.list.d/*.list 2>/dev/null |
           grep -o -E '^(URIs:|deb) +[a-z]+://[^ ]+/debian/?( |$)' | head -n1 | awk '{print $2}' ||
           true)
  mirror=${mirror:-http://deb.debian.org/debian}
fi

# README's first code block: exactly two commands.
mapfile -t commands < <(awk '/^```/ { if (inside) exit; inside = 1; next } inside && NF' README.md)
[ "${#commands[@]}" -eq 2 ] ||
  fail "README.md's first code block holds ${#commands[@]} commands, not two"

if [ -z "$dir" ]; then
  dir=$(mktemp -d /var/tmp/binofeat-fresh-root.XXXXXX)
else
  mkdir -p "$dir"
  [ -z "$(ls -A "$dir")" ] || fail "--dir '$dir' is not empty"
fi
root="$dir/root"
logs="$dir/logs"
mkdir -p "$root" "$logs"
cleanup() {
  local rc=$?
  if [ "$keep" -eq 0 ]; then
    rm -rf --one-file-system "$root"
    echo "fresh-root.sh: the logs are in $logs"
  else
    echo "fresh-root.sh: the root is in $root, the logs in $logs"
  fi
  exit "$rc"
}
trap cleanup EXIT

seconds() { date +%s; }
t0=$(seconds)
echo "fresh-root.sh: debootstrap --variant=minbase bookworm from $mirror (log: $logs/debootstrap.log)"
if ! debootstrap --variant=minbase bookworm "$root" "$mirror" >"$logs/debootstrap.log" 2>&1; then
  tail -n 20 "$logs/debootstrap.log" >&2
  keep=1
  fail "debootstrap failed (log: $logs/debootstrap.log)"
fi
# The same suites a Debian 12 machine has: the release, its updates and its security updates.
cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb ${mirror%/debian*}/debian-security bookworm-security main
EOF
cp /etc/resolv.conf "$root/etc/resolv.conf"
# The machine's name resolves on the machine, as Debian's installer and cloud images set it up
# (debootstrap writes only localhost).
printf '127.0.0.1\tlocalhost\n127.0.1.1\t%s\n::1\t\tlocalhost ip6-localhost ip6-loopback\n' \
  "$(hostname)" >"$root/etc/hosts"
# The committed state of this branch, as a clone gets it.
git clone --quiet --no-hardlinks "$repo" "$root/root/binofeat"
echo "fresh-root.sh: root ready in $(( $(seconds) - t0 )) s ($(git -C "$repo" rev-parse --short HEAD))"

# Runs `$1` in the root: its own mount and PID namespaces (so /proc, /dev and /sys are the
# root's and go when it ends), and with `$2` = isolated its own network namespace too.
run_in_root() {
  local command="$1" network="$2" share=(--mount --pid --fork --propagation private)
  [ "$network" = isolated ] && share+=(--net)
  unshare "${share[@]}" /bin/bash -c '
    set -e
    root=$1 network=$2 command=$3
    mount -t proc proc "$root/proc"
    mount -t sysfs sysfs "$root/sys"
    mount --rbind /dev "$root/dev"
    mount -t tmpfs tmpfs "$root/dev/shm"
    mount -t tmpfs tmpfs "$root/run"
    mount -t tmpfs tmpfs "$root/tmp"
    [ "$network" = isolated ] && ip link set lo up
    exec chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      LANG=C.UTF-8 /bin/bash -c "cd /root/binofeat && $command"
  ' fresh-root "$root" "$network" "$command"
}

status=0
summary=()
for i in 0 1; do
  command=${commands[$i]}
  network=$([ "$i" -eq 1 ] && [ "$offline" -eq 1 ] && echo isolated || echo shared)
  log="$logs/command$((i + 1)).log"
  echo "fresh-root.sh: [$((i + 1))/2] $command (log: $log)"
  start=$(seconds)
  if run_in_root "$command" "$network" >"$log" 2>&1; then
    result=passed
  else
    result="FAILED (exit $?)"
    status=1
    keep=1
    tail -n 30 "$log" >&2
  fi
  summary+=("$(printf '%-28s %-16s %5d s' "$command" "$result" $(( $(seconds) - start )))")
done
echo "fresh-root.sh: on a fresh Debian 12 root ($(( $(seconds) - t0 )) s in all):"
printf '  %s\n' "${summary[@]}"
# What the tests said of themselves: ctest's verdict, and every test or check inside a test that
# was skipped (ctest keeps every test's output in LastTest.log, kept beside the logs).
cp "$root/root/binofeat/build/Testing/Temporary/LastTest.log" "$logs/ctest.log" 2>/dev/null || true
grep -h -E '^[0-9]+% tests passed' "$logs/command2.log" | sed 's/^/  /' || true
skips=$(grep -h -E 'SKIPPED|\[  SKIPPED \]' "$logs/ctest.log" 2>/dev/null | sort | uniq -c || true)
echo "  skipped inside the tests: ${skips:-nothing}"
exit "$status"
