#!/bin/sh
# usage: udev_rules.sh SYSTEMD_SOURCE_DIR
# One group across the three files: the unit's User=/Group=, the sysusers user, and every udev
# rule's GROUP= (with MODE 0660). No rule grants hidraw (keyboards, security keys): HID panels
# get a per-panel rule from `panelbridge udev-rules --install`.
set -eu
dir=$1
rules=$dir/60-panelbridge.rules
fail() { echo "FAIL: $*"; exit 1; }

grep -qx 'User=panelbridge' "$dir/panelbridge@.service" || fail "unit User= is not panelbridge"
grep -qx 'Group=panelbridge' "$dir/panelbridge@.service" || fail "unit Group= is not panelbridge"
grep -q '^u panelbridge ' "$dir/panelbridge.sysusers" || fail "sysusers creates no panelbridge user"

n=0
grep -v '^[[:space:]]*\(#\|$\)' "$rules" >"${TMPDIR:-/tmp}/pb-rules.$$" || true
while IFS= read -r line; do
  n=$((n + 1))
  echo "$line" | grep -q 'GROUP="panelbridge"' || fail "rule without GROUP=\"panelbridge\": $line"
  echo "$line" | grep -q 'MODE="0660"' || fail "rule without MODE=\"0660\": $line"
  echo "$line" | grep -q 'SUBSYSTEM=="' || fail "rule matching no SUBSYSTEM: $line"
done <"${TMPDIR:-/tmp}/pb-rules.$$"
rm -f "${TMPDIR:-/tmp}/pb-rules.$$"
[ "$n" -eq 3 ] || fail "expected 3 rules (gpio, i2c-dev, Pololu USB), found $n"
if grep -v '^[[:space:]]*#' "$rules" | grep -q 'hidraw'; then fail "a rule grants hidraw nodes (every keyboard)"; fi
for family in 'SUBSYSTEM=="gpio", KERNEL=="gpiochip' \
              'SUBSYSTEM=="i2c-dev", KERNEL=="i2c-' 'SUBSYSTEM=="usb", ENV{DEVTYPE}=="usb_device", ATTR{idVendor}=="1ffb"'; do
  grep -q "^$family" "$rules" || fail "no rule for $family"
done
# udevadm verify (systemd >= 253) checks the syntax where it exists.
if udevadm verify --help >/dev/null 2>&1; then udevadm verify "$rules"; fi
echo "ok: $n rules"
