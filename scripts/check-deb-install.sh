#!/usr/bin/env bash
# Installs a built panelbridge .deb on this (CI) machine with dpkg -i, checks what the package
# promises, then removes (dpkg -r) and purges (dpkg --purge) it and checks nothing is left
# behind but the system user (Debian keeps system users; see systemd/debian/postrm).
#   scripts/check-deb-install.sh build/panelbridge_0.1.0_amd64.deb
# Needs root (sudo is used otherwise) and the package's Depends installed (systemd, procps).
# Works without systemd as PID 1: the maintainer scripts skip systemctl/udevadm then.
set -euo pipefail
deb=${1:?usage: check-deb-install.sh PACKAGE.deb}
[ -f "$deb" ] || { echo "no such file: $deb" >&2; exit 2; }
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
fail() { echo "FAIL: $*" >&2; exit 1; }
step() { echo "== $*"; }

# Never touch a real installation on a developer's machine.
if dpkg-query -W -f='${Status}' panelbridge 2>/dev/null | grep -q 'install ok'; then
  fail "panelbridge is already installed here; this check installs and purges it"
fi

step "dpkg -i $(basename "$deb")"
$SUDO dpkg -i "$deb"

step "files"
for f in /usr/bin/panelbridge /usr/lib/systemd/system/panelbridge@.service \
         /usr/lib/sysusers.d/panelbridge.conf /usr/lib/udev/rules.d/60-panelbridge.rules \
         /etc/panelbridge/example.yaml /usr/share/doc/panelbridge/systemd.md \
         /usr/share/panelbridge/systemd/web-save.conf /usr/share/panelbridge/systemd/can.conf \
         /usr/share/panelbridge/systemd/hid-hotplug.conf; do
  [ -f "$f" ] || fail "missing after install: $f"
done
[ -d /usr/share/panelbridge/examples ] || fail "missing: /usr/share/panelbridge/examples"
# Every library the binary needs resolves from the installed Depends (dpkg-shlibdeps' job).
ldd /usr/bin/panelbridge | grep 'not found' && fail "unresolved libraries for /usr/bin/panelbridge"
dpkg-query -W -f='${Conffiles}\n' panelbridge | grep -q '/etc/panelbridge/example.yaml' ||
  fail "/etc/panelbridge/example.yaml is not registered as a conffile"

step "user (created by postinst via systemd-sysusers)"
getent passwd panelbridge || fail "no panelbridge user"
getent group panelbridge || fail "no panelbridge group"
id -nG panelbridge | tr ' ' '\n' | grep -qx dialout || fail "panelbridge is not in dialout"
case "$(getent passwd panelbridge | cut -d: -f7)" in */nologin|*/false) ;;
  *) fail "panelbridge has a login shell";; esac

step "dpkg -i again (the upgrade path: postinst configure with the old version; sysusers is idempotent)"
$SUDO dpkg -i "$deb"
[ "$(getent passwd panelbridge | cut -d: -f3)" = "$(id -u panelbridge)" ] || fail "user changed"
[ "$(getent passwd panelbridge | wc -l)" -eq 1 ] || fail "panelbridge user duplicated"

step "unit (the real /usr/bin/panelbridge now exists, so verify runs on the installed file)"
systemd-analyze verify --man=no /usr/lib/systemd/system/panelbridge@.service
score=$(systemd-analyze security --offline=yes /usr/lib/systemd/system/panelbridge@.service 2>&1 |
        sed -n 's/.*Overall exposure level for [^:]*: \([0-9.]*\) .*/\1/p')
echo "exposure: $score"
awk -v s="$score" 'BEGIN { exit !(s != "" && s <= 1.5) }' || fail "exposure '$score' > 1.5 (least privilege, issue 17)"
if [ -d /run/systemd/system ]; then
  systemctl cat panelbridge@ci.service >/dev/null || fail "systemd does not load panelbridge@ci"
fi

step "dpkg -r (conffile stays)"
$SUDO dpkg -r panelbridge
for f in /usr/bin/panelbridge /usr/lib/systemd/system/panelbridge@.service \
         /usr/lib/sysusers.d/panelbridge.conf /usr/lib/udev/rules.d/60-panelbridge.rules; do
  [ ! -e "$f" ] || fail "left after dpkg -r: $f"
done
[ -f /etc/panelbridge/example.yaml ] || fail "dpkg -r removed the conffile (only purge should)"

step "dpkg --purge"
$SUDO dpkg --purge panelbridge
[ ! -e /etc/panelbridge ] || fail "left after purge: /etc/panelbridge ($(ls -A /etc/panelbridge))"
[ ! -e /usr/share/panelbridge ] || fail "left after purge: /usr/share/panelbridge"
[ ! -e /usr/share/doc/panelbridge ] || fail "left after purge: /usr/share/doc/panelbridge"
if dpkg-query -W -f='${Status}' panelbridge 2>/dev/null | grep -qv 'not-installed'; then
  fail "dpkg still lists panelbridge: $(dpkg-query -W -f='${Status}' panelbridge)"
fi
echo "ok: $(basename "$deb") installs, registers its user and conffile, removes and purges cleanly"
