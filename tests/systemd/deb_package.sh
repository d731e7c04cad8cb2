#!/bin/sh
# usage: deb_package.sh BUILD_DIR
# Builds the .deb with the project's CPack config into a temp dir and inspects it: the files,
# the control fields (Depends from dpkg-shlibdeps plus ours), the conffile and the maintainer
# scripts. Needs the build complete.
set -eu
build=$1
for tool in cpack dpkg-deb dpkg-shlibdeps file; do
  command -v "$tool" >/dev/null 2>&1 || { echo "$tool missing"; exit 77; }
done
tmp=$(mktemp -d "$build/deb-test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/out" >"$tmp/cpack.log" 2>&1 ||
  { cat "$tmp/cpack.log"; fail "cpack -G DEB"; }
set -- "$tmp"/out/*.deb
[ $# -eq 1 ] && [ -f "$1" ] || fail "expected one .deb in $tmp/out, got: $*"
deb=$1
echo "built $(basename "$deb")"

dpkg-deb -c "$deb" | awk '{ print $NF }' >"$tmp/contents"
for f in ./usr/bin/panelbridge ./usr/lib/systemd/system/panelbridge@.service \
         ./usr/lib/sysusers.d/panelbridge.conf ./usr/lib/udev/rules.d/60-panelbridge.rules \
         ./usr/share/doc/panelbridge/systemd.md ./etc/panelbridge/example.yaml \
         ./usr/share/panelbridge/examples/ ./usr/share/panelbridge/systemd/web-save.conf \
         ./usr/share/panelbridge/systemd/can.conf ./usr/share/panelbridge/systemd/hid-hotplug.conf; do
  grep -qx "$f" "$tmp/contents" || { cat "$tmp/contents"; fail "not in the package: $f"; }
done
grep -q '^\./usr/local/' "$tmp/contents" && fail "files under /usr/local in the package"

field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = panelbridge ] || fail "Package: $(field Package)"
field Description | grep -q "^ *;" && fail "Description lines joined with ;"
depends=$(field Depends)
echo "Depends: $depends"
for dep in libc6 libstdc++6 libsystemd0 systemd procps; do
  echo "$depends" | tr ',' '\n' | sed 's/^ *//' | grep -q "^$dep\( \|$\)" ||
    fail "Depends lacks $dep (shlibdeps or CPACK_DEBIAN_PACKAGE_DEPENDS)"
done
dpkg-deb -I "$deb" >"$tmp/info"
for member in postinst prerm postrm conffiles; do
  grep -q "^ *[0-9]* bytes, *[0-9]* lines *[*]\{0,1\} *$member" "$tmp/info" ||
    { cat "$tmp/info"; fail "control member $member missing"; }
done

dpkg-deb -e "$deb" "$tmp/control"
[ "$(cat "$tmp/control/conffiles")" = /etc/panelbridge/example.yaml ] ||
  fail "conffiles: $(cat "$tmp/control/conffiles")"
for s in postinst prerm postrm; do
  [ -x "$tmp/control/$s" ] || fail "$s not executable"
  sh -n "$tmp/control/$s" || fail "$s: syntax"
done
grep -q 'systemd-sysusers .*panelbridge.conf' "$tmp/control/postinst" || fail "postinst: no sysusers"
grep -q 'udevadm control --reload' "$tmp/control/postinst" || fail "postinst: no udev reload"
grep -q "systemctl stop 'panelbridge@\*.service'" "$tmp/control/prerm" || fail "prerm: no stop"

dpkg-deb -x "$deb" "$tmp/root"
grep -qx 'ExecStart=/usr/bin/panelbridge run --config /etc/panelbridge/%i.yaml' \
  "$tmp/root/usr/lib/systemd/system/panelbridge@.service" || fail "packaged ExecStart"
file "$tmp/root/usr/bin/panelbridge" | grep -q ', stripped' || fail "binary not stripped"
echo "ok: $(basename "$deb")"
