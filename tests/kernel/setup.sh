#!/bin/sh
# Prepares booting Debian's own kernel under qemu for the kernel-in-the-loop tests.
# usage: tests/kernel/setup.sh CACHE_DIR          (CMake passes BUILD_DIR/kernel-vm)
#
# - installs the tools it needs when missing (qemu-system-x86, busybox-static, kmod, cpio);
# - downloads (apt-get download) the kernel package that linux-image-amd64 depends on today:
#   the ABI changes with security updates, so the version is read, never written down;
# - keeps only vmlinuz and the modules listed in modules.txt (with their dependencies), plus
#   a 1-2 MB initramfs of static busybox and the virtio/9p/overlay modules;
# - builds gpio-sim (with irq_sim) out of tree when modules.txt names it: Debian's kernel
#   does not enable them (build-gpio-sim.sh; cached per kernel version);
# - is idempotent: when the kernel version, modules.txt and initramfs-init are unchanged, it
#   reuses CACHE_DIR and takes well under a second.
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
CACHE=${1:?usage: setup.sh CACHE_DIR}
mkdir -p "$CACHE"
CACHE=$(cd "$CACHE" && pwd)
say() { echo "kernel-vm setup: $*"; }

missing=""
command -v qemu-system-x86_64 >/dev/null 2>&1 || missing="$missing qemu-system-x86"
[ -x /bin/busybox ] && /bin/busybox --list 2>/dev/null | grep -qx insmod || missing="$missing busybox-static"
command -v depmod >/dev/null 2>&1 || missing="$missing kmod"
command -v cpio >/dev/null 2>&1 || missing="$missing cpio"
if [ -n "$missing" ]; then
  if [ "$(id -u)" != 0 ]; then
    say "missing packages:$missing; install them (apt-get install$missing) or run this as root"
    exit 1
  fi
  say "installing$missing"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

kernel_package() { apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-/ {print $2; exit}'; }
KPKG=$(kernel_package)
if [ -z "$KPKG" ]; then
  apt-get update -qq || true
  KPKG=$(kernel_package)
fi
[ -n "$KPKG" ] || { say "apt-cache knows no linux-image-amd64 (no Debian package lists?)"; exit 1; }
KV=${KPKG#linux-image-}

# The inputs that decide the cache's contents; any change rebuilds it.
KEY="$KV $(cksum < "$HERE/modules.txt") $(cksum < "$HERE/initramfs-init") $(cksum < "$HERE/build-gpio-sim.sh")"
if [ -f "$CACHE/key" ] && [ "$(cat "$CACHE/key")" = "$KEY" ] && [ -f "$CACHE/initramfs.cpio.gz" ] \
   && [ -f "$CACHE/vmlinuz" ]; then
  say "cached kernel $KV in $CACHE"
  exit 0
fi
say "kernel $KV"
rm -f "$CACHE/key"

DL="$CACHE/download"
mkdir -p "$DL"
if ! ls "$DL/${KPKG}_"*.deb >/dev/null 2>&1; then
  rm -f "$DL"/*.deb
  (cd "$DL" && apt-get download "$KPKG" >/dev/null 2>&1) || {
    apt-get update -qq || true
    (cd "$DL" && apt-get download "$KPKG") || { say "apt-get download $KPKG failed"; exit 1; }
  }
fi
FULL="$CACHE/unpacked"
rm -rf "$FULL"
dpkg -x "$DL/${KPKG}_"*.deb "$FULL"
if grep -qx 'gpio-sim' "$HERE/modules.txt"; then
  sh "$HERE/build-gpio-sim.sh" "$KV" "$CACHE/gpio-sim"
  mkdir -p "$FULL/lib/modules/$KV/extra"
  cp "$CACHE/gpio-sim/"*.ko "$FULL/lib/modules/$KV/extra/"
fi
depmod -b "$FULL" "$KV"

# Only what the tests load: a small module tree the guest bind-mounts at /lib/modules/$KV.
MODS="$CACHE/modroot"
rm -rf "$MODS"
mkdir -p "$MODS/lib/modules/$KV"
src="$FULL/lib/modules/$KV"
cp "$src"/modules.order "$src"/modules.builtin "$src"/modules.builtin.modinfo "$MODS/lib/modules/$KV/" 2>/dev/null || true
grep -v '^\s*#' "$HERE/modules.txt" | grep -v '^\s*$' | while read -r m; do
  modprobe -d "$FULL" -S "$KV" --show-depends "$m" >/dev/null 2>&1 || { say "module $m is not in $KPKG"; exit 1; }
  modprobe -d "$FULL" -S "$KV" --show-depends "$m" | awk '$1=="insmod" {print $2}'
done | awk '!seen[$0]++' | while read -r ko; do
  rel=${ko#"$FULL"/lib/modules/"$KV"/}
  mkdir -p "$MODS/lib/modules/$KV/$(dirname "$rel")"
  cp "$ko" "$MODS/lib/modules/$KV/$rel"
done
depmod -b "$MODS" "$KV"

# initramfs: static busybox, the modules that mount the host's root, our init.
R="$CACHE/initramfs-root"
rm -rf "$R"
mkdir -p "$R/bin" "$R/proc" "$R/sys" "$R/dev" "$R/lower" "$R/upper" "$R/newroot" "$R/modules"
cp /bin/busybox "$R/bin/"
for a in sh mount mkdir insmod poweroff cat echo chroot sync sleep; do ln -s busybox "$R/bin/$a"; done
for m in virtio_pci 9pnet_virtio 9p overlay; do
  modprobe -d "$FULL" -S "$KV" --show-depends "$m" | awk '$1=="insmod" {print $2}'
done | awk '!seen[$0]++' | while read -r ko; do
  cp "$ko" "$R/modules/"
  basename "$ko" >> "$R/modules/order"
done
cp "$HERE/initramfs-init" "$R/init"
chmod +x "$R/init"
(cd "$R" && find . | cpio -o -H newc --quiet | gzip -1) > "$CACHE/initramfs.cpio.gz"
cp "$FULL/boot/vmlinuz-$KV" "$CACHE/vmlinuz"
rm -rf "$FULL" "$R"
echo "$KV" > "$CACHE/kernel-version"
echo "$KEY" > "$CACHE/key"
say "ready in $CACHE ($(du -sh "$CACHE/modroot" | cut -f1) of modules, initramfs $(du -h "$CACHE/initramfs.cpio.gz" | cut -f1))"
