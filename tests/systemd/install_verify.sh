#!/bin/sh
# usage: install_verify.sh BUILD_DIR
# `cmake --install` into a DESTDIR with the Debian prefix (/usr) and with another one
# (/opt/pb), checks the layout, then runs `systemd-analyze verify` on the installed unit.
# verify insists that ExecStart's binary exists on this machine; before the package is
# installed it does not, so the check runs on a copy whose ExecStart points at the staged
# binary (the only line changed). scripts/check-deb-install.sh verifies the real path after
# dpkg -i.
set -eu
build=$1
command -v systemd-analyze >/dev/null 2>&1 || { echo "systemd-analyze missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

stage() {  # stage PREFIX DIR
  DESTDIR=$2 cmake --install "$build" --prefix "$1" >"$tmp/install.log" 2>&1 ||
    { cat "$tmp/install.log"; fail "cmake --install --prefix $1"; }
}

stage /usr "$tmp/usr-root"
r=$tmp/usr-root
for f in usr/bin/panelbridge usr/lib/systemd/system/panelbridge@.service \
         usr/lib/sysusers.d/panelbridge.conf usr/lib/udev/rules.d/60-panelbridge.rules \
         usr/share/doc/panelbridge/systemd.md etc/panelbridge/example.yaml; do
  [ -f "$r/$f" ] || fail "not installed: /$f"
done
[ -d "$r/usr/share/panelbridge/examples" ] || fail "not installed: /usr/share/panelbridge/examples/"
[ -x "$r/usr/bin/panelbridge" ] || fail "/usr/bin/panelbridge not executable"
unit=$r/usr/lib/systemd/system/panelbridge@.service
grep -qx 'ExecStart=/usr/bin/panelbridge run --config /etc/panelbridge/%i.yaml' "$unit" ||
  fail "ExecStart in the installed unit: $(grep ExecStart= "$unit")"

mkdir "$tmp/check"
sed "s|^ExecStart=/usr/bin/panelbridge |ExecStart=$r/usr/bin/panelbridge |" "$unit" \
  >"$tmp/check/panelbridge@.service"
cmp -s "$unit" "$tmp/check/panelbridge@.service" && fail "ExecStart not redirected"
if ! systemd-analyze verify --man=no "$tmp/check/panelbridge@.service" >"$tmp/verify.log" 2>&1; then
  cat "$tmp/verify.log"; fail "systemd-analyze verify"
fi
# verify also succeeds with messages it only warns about; none is expected from this unit.
if [ -s "$tmp/verify.log" ]; then cat "$tmp/verify.log"; fail "systemd-analyze verify warned"; fi

# Another prefix: the unit follows the binary, /etc stays /etc.
stage /opt/pb "$tmp/opt-root"
o=$tmp/opt-root
grep -qx 'ExecStart=/opt/pb/bin/panelbridge run --config /etc/panelbridge/%i.yaml' \
  "$o/opt/pb/lib/systemd/system/panelbridge@.service" || fail "ExecStart not rewritten for /opt/pb"
[ -x "$o/opt/pb/bin/panelbridge" ] || fail "/opt/pb/bin/panelbridge missing"
[ -f "$o/etc/panelbridge/example.yaml" ] || fail "/etc/panelbridge/example.yaml missing for /opt/pb"
echo "ok: installed layout and systemd-analyze verify"
