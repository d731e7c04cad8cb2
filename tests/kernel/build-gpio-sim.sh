#!/bin/sh
# Builds gpio-sim and irq_sim for Debian's kernel KV, out of tree, into OUT (gpio-sim.ko,
# irq_sim.ko). Debian's kernel config leaves both off (CONFIG_GPIO_SIM, CONFIG_IRQ_SIM), but
# gpio-sim is the one kernel interface that gives GPIO lines a test can pull and read back.
# usage: build-gpio-sim.sh KV OUT        (called by setup.sh; cached: reruns only for a new KV)
#
# From Debian's own linux-source-6.1 (the same tree the binary kernel is built from) and the
# matching linux-headers-KV. irq_sim.c is adapted in two places to build as a module: it calls
# the unexported irq_to_desc() (generic_handle_irq() does the same for a simple handler), and
# it lacks MODULE_LICENSE (built-in code does not need one).
set -eu
KV=${1:?usage: build-gpio-sim.sh KV OUT}
OUT=${2:?usage: build-gpio-sim.sh KV OUT}
say() { echo "gpio-sim build: $*"; }
if [ -f "$OUT/built-for" ] && [ "$(cat "$OUT/built-for")" = "$KV" ] && [ -f "$OUT/gpio-sim.ko" ]; then
  say "cached for $KV"
  exit 0
fi
need=""
[ -d "/usr/src/linux-headers-$KV" ] || need="$need linux-headers-$KV"
command -v make >/dev/null 2>&1 || need="$need make"
command -v xz >/dev/null 2>&1 || need="$need xz-utils"
if [ -n "$need" ]; then
  [ "$(id -u)" = 0 ] || { say "missing packages:$need; install them or run as root"; exit 1; }
  say "installing$need"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $need >/dev/null || {
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $need >/dev/null
  }
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get download linux-source-6.1 >/dev/null 2>&1) || {
  apt-get update -qq || true
  (cd "$work" && apt-get download linux-source-6.1)
}
dpkg -x "$work"/linux-source-6.1_*.deb "$work/pkg"
mkdir -p "$work/mod"
tar -C "$work" -xJf "$work"/pkg/usr/src/linux-source-6.1.tar.xz \
  linux-source-6.1/drivers/gpio/gpio-sim.c linux-source-6.1/drivers/gpio/gpiolib.h \
  linux-source-6.1/kernel/irq/irq_sim.c
cp "$work"/linux-source-6.1/drivers/gpio/gpio-sim.c "$work"/linux-source-6.1/drivers/gpio/gpiolib.h \
   "$work"/linux-source-6.1/kernel/irq/irq_sim.c "$work/mod/"
sed -i '1a #include <linux/module.h>' "$work/mod/irq_sim.c"
sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq(irqnum);/' "$work/mod/irq_sim.c"
grep -q 'generic_handle_irq(irqnum);' "$work/mod/irq_sim.c" || { say "irq_sim.c changed upstream: adapt the patch"; exit 1; }
printf 'MODULE_LICENSE("GPL");\nMODULE_DESCRIPTION("irq_sim built out of tree for the panelbridge tests");\n' \
  >> "$work/mod/irq_sim.c"
echo 'obj-m := irq_sim.o gpio-sim.o' > "$work/mod/Makefile"
make -s -C "/usr/src/linux-headers-$KV" M="$work/mod" modules
mkdir -p "$OUT"
cp "$work/mod/irq_sim.ko" "$work/mod/gpio-sim.ko" "$OUT/"
echo "$KV" > "$OUT/built-for"
say "built for $KV in $OUT"
