#!/usr/bin/env bash
# Check the README's two commands on a fresh Debian, as a new user would meet them:
#
#   sudo bash tools/check_fresh_debian.sh RELEASE [WORKDIR]      # RELEASE: bookworm (12) or trixie (13)
#
# Makes a `debootstrap --variant=minbase RELEASE` chroot in WORKDIR (default /var/tmp/dd-fresh-RELEASE), adds
# only python3, python3-venv, git and make, clones this repository's HEAD into it and runs there:
#   1. `make setup` on the fresh system (apt, venv, pip, catkin_make), timed;
#   2. `make setup` again (nothing to do), timed;
#   3. `make clean-cache && make setup`: a new venv and workspace, with pip's wheel cache kept, timed (on a
#      Python without a pybullet wheel this shows the wheel built in step 1 being reused);
#   4. `make test`.
# Writes WORKDIR.log and a one-line result WORKDIR.result (release, Python, the three times, the test summary).
# Needs root, debootstrap, and access to Debian's archive and PyPI. The chroot shares the host's network and
# /dev, /proc and /sys (bind mounts, undone on exit). WORKDIR is made anew each time (an old one is deleted);
# delete it afterwards to free its ~2 GB.
set -euo pipefail
release=${1:?usage: $0 RELEASE [WORKDIR]  (RELEASE: bookworm or trixie)}
root=${2:-/var/tmp/dd-fresh-$release}
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)
log=$root.log
[ "$(id -u)" -eq 0 ] || { echo "$0: needs root (debootstrap, chroot, mounts)" >&2; exit 2; }
command -v debootstrap > /dev/null || { echo "$0: needs debootstrap (apt-get install debootstrap)" >&2; exit 2; }

say() { printf '[fresh %s] %s\n' "$release" "$*" | tee -a "$log"; }
: > "$log"
mounted=()
cleanup() {
  local m
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    m=${mounted[i]}
    umount -l "$m" 2> /dev/null || true
  done
}
trap cleanup EXIT

# Always a new chroot: what the first `make setup` meets must be a fresh system. Only debootstrap's own
# downloads of the base system are cached between checks.
if [ -e "$root" ]; then
  findmnt -rn -o TARGET | grep -q "^$root/" && { echo "$0: $root still has mounts; unmount them first" >&2; exit 2; }
  rm -rf "$root"
fi
cache=/var/cache/dd-debootstrap-$release
mkdir -p "$cache"
say "debootstrap --variant=minbase $release $root"
debootstrap --variant=minbase --cache-dir="$cache" --include=python3,python3-venv,git,make,ca-certificates \
  "$release" "$root" "$mirror" >> "$log" 2>&1 || { tail -n 20 "$log"; exit 1; }
for fs in proc sys dev dev/pts; do
  mkdir -p "$root/$fs"
  mount --bind "/$fs" "$root/$fs"
  mounted+=("$root/$fs")
done
cp /etc/resolv.conf "$root/etc/resolv.conf"
# debootstrap writes no /etc/hosts (Debian's installer does): without it "localhost" does not resolve on
# bookworm, and roslaunch cannot start a local machine. Give it the installer's.
[ -s "$root/etc/hosts" ] || printf '127.0.0.1\tlocalhost\n::1\t\tlocalhost ip6-localhost ip6-loopback\n' > "$root/etc/hosts"
# Behind a TLS-inspecting proxy pip needs the host's CA bundle (PIP_CERT, or the system's): hand it over.
host_ca=${PIP_CERT:-/etc/ssl/certs/ca-certificates.crt}
pip_cert=
if [ -f "$host_ca" ]; then
  cp "$host_ca" "$root/etc/ssl/host-ca-bundle.crt"
  pip_cert=PIP_CERT=/etc/ssl/host-ca-bundle.crt
fi

say "clone of $(git -C "$repo" rev-parse --short HEAD) into /root/dynamic_drive"
rm -rf "$root/root/dynamic_drive"
git clone -q --no-local "$repo" "$root/root/dynamic_drive"

# What runs inside: a clean environment, as a login would give (no host venv, no pyenv, no ROS variables).
inside() {
  chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    LANG=C.UTF-8 TERM=dumb $pip_cert bash -c "cd /root/dynamic_drive && $1" >> "$log" 2>&1
}
timed() {   # timed NAME COMMAND: runs COMMAND inside, prints its wall seconds
  local start end
  start=$(date +%s.%N)
  inside "$2" || { say "$1 FAILED (see $log)"; tail -n 30 "$log"; exit 1; }
  end=$(date +%s.%N)
  python3 -c "print(round($end - $start, 1))"
}

python=$(chroot "$root" /usr/bin/python3 --version | cut -d' ' -f2)
say "Python $python; first make setup (apt, venv, pip, catkin_make)"
first=$(timed "first make setup" "make setup")
say "first make setup: $first s"
again=$(timed "second make setup" "make setup")
say "second make setup: $again s"
fresh_venv=$(timed "make setup after clean-cache" "make clean-cache && make setup")
say "make setup with a new venv and pip's cache: $fresh_venv s"
say "make test"
if inside "make test"; then status=passed; else status=FAILED; fi
summary=$(grep -E '^[0-9]+ passed|^=+ .*(passed|failed)' "$log" | tail -n 1 | tr -d '=' | sed 's/^ *//; s/ *$//')
debian=$(cat "$root/etc/debian_version")
result="Debian $debian ($release), Python $python: first make setup ${first} s, again ${again} s, new venv ${fresh_venv} s; make test $status ($summary)"
say "$result"
echo "$result" > "$root.result"
[ "$status" = passed ]
