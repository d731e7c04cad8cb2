#!/bin/sh
# usage: sysusers.sh PANELBRIDGE.SYSUSERS
# Applies the sysusers file to an empty scratch root and checks what a package install gets:
# a system user panelbridge (uid < 1000, no login shell) with its own group, and in dialout.
set -eu
conf=$1
case $conf in /*) ;; *) conf=$PWD/$conf ;; esac  # sysusers reads a relative name from its config dirs
command -v systemd-sysusers >/dev/null 2>&1 || { echo "systemd-sysusers missing"; exit 77; }
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
mkdir -p "$root/etc"
systemd-sysusers --root="$root" "$conf"

fail() { echo "FAIL: $*"; cat "$root/etc/passwd" "$root/etc/group" 2>/dev/null; exit 1; }
user=$(grep '^panelbridge:' "$root/etc/passwd") || fail "no panelbridge user"
uid=$(echo "$user" | cut -d: -f3)
gid=$(echo "$user" | cut -d: -f4)
shell=$(echo "$user" | cut -d: -f7)
[ "$uid" -lt 1000 ] || fail "uid $uid is not a system uid"
case "$shell" in */nologin|*/false) ;; *) fail "login shell '$shell'";; esac
group=$(grep "^panelbridge:x:$gid:" "$root/etc/group") || fail "primary group is not panelbridge"
dialout=$(grep '^dialout:' "$root/etc/group") || fail "no dialout group"
echo "$dialout" | cut -d: -f4 | tr ',' '\n' | grep -qx panelbridge || fail "not in dialout: $dialout"
echo "ok: $user / $group / $dialout"
