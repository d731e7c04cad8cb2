#!/bin/sh
# usage: unit_with_dropin_security.sh UNIT DROPIN MAX
# The unit with a drop-in applied (its [Service] lines appended in a [Service] section, as
# systemd merges them) must still score at most MAX in `systemd-analyze security --offline=yes`, and verify.
set -eu
unit=$1 dropin=$2 max=$3
command -v systemd-analyze >/dev/null 2>&1 || { echo "systemd-analyze missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat "$unit" > "$tmp/panelbridge@.service"
# Into a [Service] section of its own: the unit ends in [Install], where the lines would be
# ignored (systemd merges repeated sections as it merges drop-ins).
printf '\n[Service]\n' >> "$tmp/panelbridge@.service"
grep -v '^\[Service\]' "$dropin" | sed '/^#/d' >> "$tmp/panelbridge@.service"
# Every directive of the drop-in must be in the merged file (the pipeline above dropped none).
grep -v '^\[Service\]' "$dropin" | sed '/^#/d; /^$/d' | while IFS= read -r line; do
  grep -qxF "$line" "$tmp/panelbridge@.service" || { echo "FAIL: the drop-in's '$line' was not applied"; exit 1; }
done
exec sh "$(dirname "$0")/unit_security.sh" "$tmp/panelbridge@.service" "$max"
