#!/usr/bin/env bash
# Runs the README's two commands (scripts/demo.sh, then scripts/test.sh) in a bare Debian 12 root
# made by debootstrap, as a new user would on a fresh machine, and reports each step's time.
# This is how a missing package in scripts/install-deps.sh is found (the project's usual machines
# have more installed than a bare system, so CI alone does not see it).
#
#   sudo scripts/check-fresh.sh [--configure-only] [ROOT]   (default ROOT: /var/tmp/linework-fresh)
#
# --configure-only stops after scripts/install-deps.sh and CMake's configure step: what a missing
# package breaks, in minutes instead of the hour the two full builds take on two cores. A ROOT that
# was made before is reused (only debootstrap is skipped).
#
# Needs root (debootstrap, chroot, mounts) and Debian's mirror (MIRROR, default deb.debian.org).
# The checkout is cloned into the root from this repository's HEAD, so commit first.
# LINEWORK_SKIP_SANITIZE=1 in the environment is passed on to scripts/test.sh.
set -euo pipefail
[ "$(id -u)" -eq 0 ] || { echo "check-fresh.sh: needs root (debootstrap, chroot)" >&2; exit 2; }
here=$(cd "$(dirname "$0")/.." && pwd)
configure_only=0
if [ "${1:-}" = --configure-only ]; then
  configure_only=1
  shift
fi
root=${1:-/var/tmp/linework-fresh}
mirror=${MIRROR:-http://deb.debian.org/debian}
log=${root}.log
: >"$log"
times=()

step() {  # step NAME COMMAND...: runs it, logs its output, records its time; stops on failure
  local name=$1 start end status=0
  shift
  echo "== $name" | tee -a "$log"
  start=$(date +%s)
  "$@" >>"$log" 2>&1 || status=$?
  end=$(date +%s)
  times+=("$(printf '%-34s %6d s  %s' "$name" $((end - start)) "$([ $status -eq 0 ] && echo ok || echo "FAILED ($status)")")")
  if [ $status -ne 0 ]; then
    echo "check-fresh.sh: '$name' failed; the last lines of $log:" >&2
    tail -n 30 "$log" >&2
    report
    exit 1
  fi
}

report() {
  echo
  echo "check-fresh.sh: a bare Debian 12 root at $root (log: $log)"
  printf '%s\n' "${times[@]}"
}

mounted=()
cleanup() {
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[$i]}" 2>/dev/null || true; done
}
trap cleanup EXIT

in_root() { chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin LANG=C.UTF-8 \
  LINEWORK_SKIP_SANITIZE="${LINEWORK_SKIP_SANITIZE:-0}" bash -c "$1"; }

if ! command -v debootstrap >/dev/null; then
  step "install debootstrap (host)" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap
fi
if [ ! -x "$root/usr/bin/apt-get" ]; then
  step "debootstrap bookworm minbase" debootstrap --variant=minbase bookworm "$root" "$mirror"
fi
for fs in proc sys dev dev/pts; do
  mkdir -p "$root/$fs"
  mount --bind "/$fs" "$root/$fs"
  mounted+=("$root/$fs")
done
cp /etc/resolv.conf "$root/etc/resolv.conf"
step "apt-get install git ca-certificates" in_root \
  "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq git ca-certificates"
rm -rf "$root/src/linework"
mkdir -p "$root/src"
step "clone the checkout" git clone -q "$here" "$root/src/linework"
if [ $configure_only = 1 ]; then
  step "scripts/install-deps.sh" in_root "cd /src/linework && scripts/install-deps.sh"
  step "cmake configure" in_root "cd /src/linework && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release"
  report
  exit 0
fi
step "scripts/demo.sh (deps, build, demo)" in_root "cd /src/linework && scripts/demo.sh"
step "scripts/test.sh (build, whole suite)" in_root "cd /src/linework && scripts/test.sh"
report
