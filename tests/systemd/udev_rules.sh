#!/bin/sh
# usage: udev_rules.sh SYSTEMD_SOURCE_DIR
# One group across the three files: the unit's User=/Group=, the sysusers user, and every udev
# rule's GROUP= (with MODE 0660). No rule grants hidraw (keyboards, security keys): HID panels
# get a per-panel rule from `panelbridge udev-rules --install`. The rules' syntax is checked by
# udev_rules_syntax.awk (Debian 12's systemd 252 has no `udevadm verify`), which is first shown
# to reject broken rules (each of the files below must fail, with its reason) and to accept
# every form the rules may use; `udevadm verify` runs too where it exists (systemd >= 253).
set -eu
dir=$1
rules=$dir/60-panelbridge.rules
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
syntax() { awk -f "$here/udev_rules_syntax.awk" "$1"; }
scratch=$(mktemp -d "${TMPDIR:-/tmp}/pb-udev.XXXXXX")
trap 'rm -rf "$scratch"' EXIT

# The checker itself: a broken rule is rejected with its reason ...
broken=0
expect_broken() {  # REASON RULE...: the rules must fail, and the message name the reason
  reason=$1
  shift
  broken=$((broken + 1))
  printf '%s\n' "$@" >"$scratch/broken-$broken.rules"
  if out=$(syntax "$scratch/broken-$broken.rules"); then
    fail "the syntax check accepts a broken rule ($reason): $*"
  fi
  case "$out" in *"$reason"*) ;; *) fail "broken rule $*: expected '$reason', got: $out" ;; esac
}
good='SUBSYSTEM=="gpio", KERNEL=="gpiochip[0-9]*", GROUP="panelbridge", MODE="0660"'
expect_broken "unknown key 'SUBSYTEM'" 'SUBSYTEM=="gpio", GROUP="panelbridge", MODE="0660"'
expect_broken "unknown key 'group'" 'SUBSYSTEM=="gpio", group="panelbridge", MODE="0660"'
expect_broken "GROUP does not take '=='" 'SUBSYSTEM=="gpio", GROUP=="panelbridge", MODE="0660"'
expect_broken "MODE does not take '+='" 'SUBSYSTEM=="gpio", GROUP="panelbridge", MODE+="0660"'
expect_broken "SUBSYSTEM does not take '='" 'SUBSYSTEM="gpio", GROUP="panelbridge", MODE="0660"'
expect_broken "KERNEL does not take ':='" 'SUBSYSTEM=="gpio", KERNEL:="gpiochip*", GROUP="panelbridge"'
expect_broken "no closing quote" 'SUBSYSTEM=="gpio", MODE="0660", GROUP="panelbridge'
expect_broken "expected a comma" 'SUBSYSTEM=="gpio", GROUP="panelbridge, MODE="0660'
expect_broken "not in double quotes" 'SUBSYSTEM=="gpio", GROUP=panelbridge, MODE="0660"'
expect_broken "expected a comma" 'SUBSYSTEM=="gpio" GROUP="panelbridge", MODE="0660"'
expect_broken "a comma with no entry" 'SUBSYSTEM=="gpio", GROUP="panelbridge", MODE="0660",'
expect_broken "no operator" 'SUBSYSTEM=="gpio", GROUP "panelbridge", MODE="0660"'
expect_broken "ATTR needs an attribute" 'SUBSYSTEM=="usb", ATTR=="1ffb", GROUP="panelbridge", MODE="0660"'
expect_broken "ENV needs an attribute" 'SUBSYSTEM=="usb", ENV=="usb_device", GROUP="panelbridge", MODE="0660"'
expect_broken "SUBSYSTEM takes no attribute" 'SUBSYSTEM{x}=="usb", GROUP="panelbridge", MODE="0660"'
expect_broken "ATTR{ without its }" 'SUBSYSTEM=="usb", ATTR{idVendor=="1ffb", GROUP="panelbridge"'
expect_broken "is not an octal mode" 'SUBSYSTEM=="gpio", GROUP="panelbridge", MODE="660a"'
expect_broken "GROUP is empty" 'SUBSYSTEM=="gpio", GROUP="", MODE="0660"'
expect_broken "has no LABEL" 'SUBSYSTEM!="gpio", GOTO="pb_end"' "$good"
expect_broken "ends in a backslash" "$good, \\"
# ... and every form a rule may take is accepted (printf: dash's echo would expand the \n).
{
  printf '%s\n' '# a comment, then an empty line'
  printf '\n'
  printf '%s\n' 'ACTION!="add|change", GOTO="pb_end"'
  printf '%s\n' "$good"
  printf '%s\n' 'SUBSYSTEM=="usb", ENV{DEVTYPE}=="usb_device", ATTRS{idVendor}=="1ffb", ATTR{power/control}="on", \'
  printf '%s\n' '  GROUP:="panelbridge", MODE="0660", TAG+="uaccess", SYMLINK+="maestro-%n", ENV{PB}="1"'
  printf '%s\n' 'KERNEL=="hidraw*", TEST{0660}=="/dev/x", PROGRAM="/bin/true", RESULT=="", IMPORT{builtin}="usb_id", RUN+="/bin/true"'
  printf '%s\n' 'SUBSYSTEM=="gpio",GROUP="panel bridge \" quoted",MODE="660",OPTIONS+="static_node=x",RUN{program}+=e"/bin/echo \n"'
  printf '%s\n' 'LABEL="pb_end"'
} >"$scratch/good.rules"
syntax "$scratch/good.rules" || fail "the syntax check rejects valid rules ($scratch/good.rules above)"

grep -qx 'User=panelbridge' "$dir/panelbridge@.service" || fail "unit User= is not panelbridge"
grep -qx 'Group=panelbridge' "$dir/panelbridge@.service" || fail "unit Group= is not panelbridge"
grep -q '^u panelbridge ' "$dir/panelbridge.sysusers" || fail "sysusers creates no panelbridge user"

n=0
grep -v '^[[:space:]]*\(#\|$\)' "$rules" >"$scratch/rules" || true
while IFS= read -r line; do
  n=$((n + 1))
  echo "$line" | grep -q 'GROUP="panelbridge"' || fail "rule without GROUP=\"panelbridge\": $line"
  echo "$line" | grep -q 'MODE="0660"' || fail "rule without MODE=\"0660\": $line"
  echo "$line" | grep -q 'SUBSYSTEM=="' || fail "rule matching no SUBSYSTEM: $line"
done <"$scratch/rules"
[ "$n" -eq 3 ] || fail "expected 3 rules (gpio, i2c-dev, Pololu USB), found $n"
if grep -v '^[[:space:]]*#' "$rules" | grep -q 'hidraw'; then fail "a rule grants hidraw nodes (every keyboard)"; fi
for family in 'SUBSYSTEM=="gpio", KERNEL=="gpiochip' \
              'SUBSYSTEM=="i2c-dev", KERNEL=="i2c-' 'SUBSYSTEM=="usb", ENV{DEVTYPE}=="usb_device", ATTR{idVendor}=="1ffb"'; do
  grep -q "^$family" "$rules" || fail "no rule for $family"
done
# The shipped rules' syntax; udevadm verify (systemd >= 253) as well where it exists.
syntax "$rules" || fail "$rules: syntax (above)"
if udevadm verify --help >/dev/null 2>&1; then udevadm verify "$rules"; fi
echo "ok: $n rules, their syntax checked (and $broken broken rule files rejected)"
