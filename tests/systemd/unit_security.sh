#!/bin/sh
# usage: unit_security.sh UNIT MAX
# Fails when `systemd-analyze security --offline=yes UNIT` rates the exposure above MAX. A bare
# unit (ExecStart only) must score above MAX too, so a broken parse cannot pass silently.
set -eu
unit=$1 max=$2
command -v systemd-analyze >/dev/null 2>&1 || { echo "systemd-analyze missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Prints the number from "→ Overall exposure level for X: 1.6 OK 🙂".
exposure() {
  systemd-analyze security --offline=yes "$1" >"$tmp/out" 2>&1 || true
  sed -n 's/.*Overall exposure level for [^:]*: \([0-9][0-9]*\.[0-9]*\) .*/\1/p' "$tmp/out"
}

score=$(exposure "$unit")
if [ -z "$score" ]; then
  echo "FAIL: no 'Overall exposure level' line for $unit:"; cat "$tmp/out"; exit 1
fi
echo "exposure of $(basename "$unit"): $score (max $max)"
if ! awk -v s="$score" -v m="$max" 'BEGIN { exit !(s <= m) }'; then
  echo "FAIL: exposure $score > $max; the failing checks:"; grep '✗' "$tmp/out" || true
  exit 1
fi

printf '[Service]\nExecStart=/usr/bin/panelbridge run\n' >"$tmp/bare@.service"
bare=$(exposure "$tmp/bare@.service")
echo "exposure of an unhardened unit: $bare"
if [ -z "$bare" ] || awk -v s="$bare" -v m="$max" 'BEGIN { exit !(s <= m) }'; then
  echo "FAIL: an unhardened unit scored '$bare' <= $max: the parse or the tool is wrong"; exit 1
fi
