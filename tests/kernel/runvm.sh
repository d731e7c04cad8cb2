#!/bin/sh
# Runs one command inside a fresh VM (Debian's kernel under qemu TCG, the host's root read-only
# with a tmpfs overlay) and exits with the command's exit status.
# usage: tests/kernel/runvm.sh CACHE_DIR COMMAND [ARGS...]
#   COMMAND is a host path; the guest sees the same path (the host's root is its root).
# env: PBVM_TIMEOUT (seconds, default 300), PBVM_MEM (MB, 512), PBVM_SMP (2), PBVM_VERBOSE=1
#      (show the kernel's boot messages).
# Every run gets its own share directory, so two VMs at once never mix their results. If the
# VM cannot start (no qemu, no kernel: setup.sh not run) this fails and says why; it never
# skips. Exit 125: the guest never reported a status (it crashed or timed out).
set -u
CACHE=${1:?usage: runvm.sh CACHE_DIR COMMAND [ARGS...]}
shift
[ $# -ge 1 ] || { echo "runvm: no command to run in the VM" >&2; exit 2; }
fail() { echo "runvm: $*" >&2; exit 2; }
command -v qemu-system-x86_64 >/dev/null 2>&1 || fail "qemu-system-x86_64 not found: run tests/kernel/setup.sh $CACHE (or apt-get install qemu-system-x86)"
[ -f "$CACHE/vmlinuz" ] && [ -f "$CACHE/initramfs.cpio.gz" ] && [ -f "$CACHE/kernel-version" ] \
  || fail "no kernel in $CACHE: run tests/kernel/setup.sh $CACHE first"
CACHE=$(cd "$CACHE" && pwd)
# The guest starts in its share directory: make a relative command absolute.
case "$1" in
  /*) ;;
  */*) [ -e "$1" ] || fail "$1 not found"; cmd="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; shift; set -- "$cmd" "$@";;
esac
KV=$(cat "$CACHE/kernel-version")
mkdir -p "$CACHE/runs"
SHARE=$(mktemp -d "$CACHE/runs/run.XXXXXX") || fail "cannot create a share directory under $CACHE/runs"

# The command, quoted for sh, plus a PATH with sbin (modprobe) for the guest.
quote() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }
{
  echo "export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
  echo "export PBVM_SHARE=$(quote "$SHARE")"
  echo "cd $(quote "$SHARE") || exit 126"
  printf 'exec'
  for a in "$@"; do printf ' %s' "$(quote "$a")"; done
  echo
} > "$SHARE/run.sh"

if [ "${PBVM_VERBOSE:-0}" = 1 ]; then QUIET=""; else QUIET="quiet loglevel=3"; fi
start=$(date +%s)
timeout "${PBVM_TIMEOUT:-300}" qemu-system-x86_64 -accel tcg -cpu max -m "${PBVM_MEM:-512}" -smp "${PBVM_SMP:-2}" \
  -nographic -no-reboot -nic none \
  -kernel "$CACHE/vmlinuz" -initrd "$CACHE/initramfs.cpio.gz" \
  -append "console=ttyS0 $QUIET panic=-1 pbvm.share=$SHARE pbvm.modules=$CACHE/modroot/lib/modules/$KV" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
  -virtfs local,path="$SHARE",mount_tag=share,security_model=none,multidevs=remap \
  </dev/null
q=$?
end=$(date +%s)
[ $q -eq 124 ] && echo "runvm: the VM timed out after ${PBVM_TIMEOUT:-300} s" >&2
if [ -f "$SHARE/exit-code" ]; then
  rc=$(cat "$SHARE/exit-code")
  echo "runvm: guest exit status $rc after $((end - start)) s (kernel $KV)"
  rm -rf "$SHARE"
  exit "$rc"
fi
echo "runvm: the guest reported no exit status (qemu status $q); files kept in $SHARE" >&2
exit 125
