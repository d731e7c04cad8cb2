#!/bin/sh
# usage: unit_with_dropin_security.sh UNIT DROPIN MAX
# The unit with a drop-in applied (its [Service] lines appended, as systemd merges them) must
# still score at most MAX in `systemd-analyze security --offline=yes`, and verify.
set -eu
unit=$1 dropin=$2 max=$3
command -v systemd-analyze >/dev/null 2>&1 || { echo "systemd-analyze missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat "$unit" > "$tmp/panelbridge@.service"
grep -v '^\[Service\]' "$dropin" | sed '/^#/d' >> "$tmp/panelbridge@.service"
grep -q '^ReadWritePaths=/etc/panelbridge$' "$tmp/panelbridge@.service" || { echo "FAIL: the drop-in was not applied"; exit 1; }
exec sh "$(dirname "$0")/unit_security.sh" "$tmp/panelbridge@.service" "$max"
