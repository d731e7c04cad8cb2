#!/usr/bin/env bash
# Proves the README's Quick start commands on a minimal Debian 12, as container images and
# fresh CI machines are: a `debootstrap --variant=minbase bookworm` root (no iproute2, no
# python, no compiler), with /proc, /sys, /dev and /dev/pts from the host as a CI machine has
# them, a fresh `git clone` of this checkout's branch and ../shared beside it. Not run by
# .ci/run (it takes minutes and needs root and Debian's mirror); run it after changing
# scripts/packages.txt, the scripts or what a test calls.
#
# usage: scripts/check-minimal-root.sh demo|test|both
#   demo  command 1 (bash scripts/quickstart.sh demo) in a fresh root, timed
#   test  command 2 (bash scripts/quickstart.sh test) in a fresh root, timed (long: both cores)
#   both  command 1, then command 2 in the same root (the order a new user takes)
# env: PB_CHROOT (default: ../chroot beside the checkout), PB_MIRROR (http://deb.debian.org/debian),
#      PB_KEEP_ROOT=1 (reuse the root as it is instead of a fresh copy of the base),
#      PB_CCACHE=DIR (a shared compiler cache, e.g. /work/ccache, bound into the root; ccache is
#      installed there first, so the packages are still proved but the times are not a fresh
#      machine's: for repeating command 2 on a busy machine).
# The clone gets the checkout's own folder name (/work/NAME), so compiler-cache entries match.
# The base root (debootstrap's output) is kept in PB_CHROOT.base and copied for every run, so
# each run starts from a pristine minimal system; logs go to PB_CHROOT.logs/.
set -euo pipefail
checkout=$(cd "$(dirname "$0")/.." && pwd)
what=${1:-}
case "$what" in demo|test|both) ;; *) echo "usage: $0 demo|test|both" >&2; exit 1 ;; esac
[ "$(id -u)" -eq 0 ] || { echo "check-minimal-root: run as root (debootstrap, chroot, mount)" >&2; exit 1; }
root=${PB_CHROOT:-$(dirname "$checkout")/chroot}
base=$root.base
logs=$root.logs
mirror=${PB_MIRROR:-http://deb.debian.org/debian}
branch=$(git -C "$checkout" rev-parse --abbrev-ref HEAD)
shared=$(dirname "$checkout")/shared
say() { echo "check-minimal-root: $*"; }

mounts_under() { findmnt -rn -o TARGET | awk -v r="$1" 'index($0, r "/") == 1 || $0 == r' | sort -r; }
unmount_all() {
  local m
  for m in $(mounts_under "$root"); do umount -l "$m" 2>/dev/null || true; done
}
trap unmount_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# 1. The base: debootstrap once (a few minutes), then kept.
if [ ! -f "$base/.pb-minbase" ]; then
  command -v debootstrap >/dev/null || { say "installing debootstrap"; apt-get install -y -q --no-install-recommends debootstrap; }
  rm -rf --one-file-system "$base"
  say "debootstrap --variant=minbase bookworm $base $mirror"
  debootstrap --variant=minbase bookworm "$base" "$mirror"
  # As Debian's container images: the release, its updates and its security archive.
  cat > "$base/etc/apt/sources.list" <<SOURCES
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb ${PB_SECURITY_MIRROR:-http://deb.debian.org/debian-security} bookworm-security main
SOURCES
  rm -rf "$base/var/lib/apt/lists/"*
  touch "$base/.pb-minbase"
fi

# 2. A fresh root from the base (never while anything is mounted inside it).
unmount_all
if [ -n "$(mounts_under "$root")" ]; then say "still mounted under $root:"; mounts_under "$root"; exit 1; fi
if [ "${PB_KEEP_ROOT:-0}" != 1 ] || [ ! -d "$root" ]; then
  rm -rf --one-file-system "$root"
  cp -a "$base" "$root"
fi
cp /etc/resolv.conf "$root/etc/resolv.conf"
# A container runtime or a CI machine provides /etc/hosts (debootstrap writes none): without
# it `localhost` does not resolve (XPlaneLinkRecovery.HostNameIsResolved).
[ -f "$root/etc/hosts" ] || printf '127.0.0.1\tlocalhost\n::1\tlocalhost ip6-localhost ip6-loopback\n' > "$root/etc/hosts"

# 3. The checkout as a new user gets it: a clone of the committed branch, shared/ beside it.
name=$(basename "$checkout")
rm -rf --one-file-system "$root/work"
mkdir -p "$root/work"
git clone -q --branch "$branch" "$checkout" "$root/work/$name"
[ -d "$shared" ] && cp -a "$shared" "$root/work/shared"
say "root $root, branch $branch at $(git -C "$root/work/$name" rev-parse --short HEAD)"

# 4. What a CI machine has mounted.
mount -t proc proc "$root/proc"
mount --rbind /sys "$root/sys" && mount --make-rslave "$root/sys"
mount --rbind /dev "$root/dev" && mount --make-rslave "$root/dev"
[ -d "$root/dev/pts" ] && mountpoint -q "$root/dev/pts" || mount --bind /dev/pts "$root/dev/pts"
cache_env=()
if [ -n "${PB_CCACHE:-}" ]; then
  mkdir -p "$root/ccache"
  mount --bind "$PB_CCACHE" "$root/ccache"
  chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive \
    sh -c 'apt-get update -q >/dev/null && apt-get install -y -q --no-install-recommends ccache >/dev/null'
  # content: the root's g++ is another file than the host's, with the same bytes.
  cache_env=(CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_DIR=/ccache CCACHE_BASEDIR=/work CCACHE_NOHASHDIR=1
             CCACHE_COMPILERCHECK=content)
  say "compiler cache $PB_CCACHE bound at /ccache (times are not a fresh machine's)"
fi

# 5. The command(s), in a clean environment, timed.
mkdir -p "$logs"
run() {  # run NAME COMMAND
  local name=$1 cmd=$2 t0 t1 rc
  TIMEFORMAT="user %U s, sys %S s"
  say "$name: $cmd (log: $logs/$name.log)"
  t0=$(date +%s)
  set +e
  local times
  times=$(mktemp)
  { time chroot "$root" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM="${TERM:-dumb}" CI=true "${cache_env[@]}" \
      PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      bash -c "cd /work/$(basename "$checkout") && $cmd" </dev/null 2>&1 | tee "$logs/$name.log"; } 2>"$times"
  rc=${PIPESTATUS[0]}
  set -e
  t1=$(date +%s)
  # Wall time, and the CPU time of everything it ran: on a busy machine the CPU time over the
  # cores is what a quiet machine of the same size would take.
  say "$name: exit $rc after $((t1 - t0)) s ($(( (t1 - t0) / 60 )) min $(( (t1 - t0) % 60 )) s);" \
      "CPU $(tr '\n' ' ' < "$times"); load $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$logs/$name.log"
  rm -f "$times"
  return "$rc"
}
case "$what" in
  demo) run demo "bash scripts/quickstart.sh demo" ;;
  test) run test "bash scripts/quickstart.sh test" ;;
  both) run demo "bash scripts/quickstart.sh demo" && run test "bash scripts/quickstart.sh test" ;;
esac
