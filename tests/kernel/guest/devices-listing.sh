#!/bin/sh
# Inside the VM: `panelbridge devices` lists a real GPIO chip (gpio-sim), a real I2C bus
# (i2c-stub) and a real CAN interface (vcan), each with the panel keys that name it.
# usage: devices-listing.sh PANELBRIDGE       (modules loaded by run-with-modules.sh)
set -eu
PB=${1:?usage: devices-listing.sh PANELBRIDGE}
fail() { echo "devices-listing: $*"; echo "--- output:"; echo "$out"; exit 1; }
mount -t configfs none /sys/kernel/config 2>/dev/null || true
chip=/sys/kernel/config/gpio-sim/pbdev
mkdir "$chip" "$chip/bank0"
echo 6 > "$chip/bank0/num_lines"
echo pb-devices > "$chip/bank0/label"
echo 1 > "$chip/live"
ip link add dev vcan7 type vcan
ip link set up vcan7
out=$("$PB" devices)
echo "$out" | grep -q '^GPIO chips (1):' || fail "expected one GPIO chip"
echo "$out" | grep -q '/dev/gpiochip0  pb-devices, 6 lines' || fail "gpio-sim chip with its label and 6 lines"
echo "$out" | grep -q 'gpio1: { driver: gpio, chip: "pb-devices", inputs: { line0: { line: 0 } } }' || fail "gpio suggestion by label"
echo "$out" | grep -Eq '/dev/i2c-[0-9]+  SMBus stub driver' || fail "the i2c-stub bus"
echo "$out" | grep -Eq 'i2c[0-9]+: \{ driver: pca9685, bus: "/dev/i2c-[0-9]+", address: 0x40 \}' || fail "pca9685 suggestion"
echo "$out" | grep -q 'vcan7  CAN interface' || fail "vcan7"
echo "$out" | grep -Eq 'can[0-9]+: \{ driver: can, interface: "vcan7" \}' || fail "can suggestion"
echo "$out" | grep -q '/dev/ttyS0  serial port (' || fail "qemu's UART as a serial port"
echo "$out" | grep -q '/dev/ttyS3' && fail "ttyS3 is a placeholder with no UART"
# What a user does with it: every snippet pasted under devices: passes check.
panel=/tmp/pasted-$$.yaml
{ echo "panel: pasted"; echo "devices:"; echo "$out" | sed -n 's/^    \([a-z0-9]*[0-9]: {.*\)$/  \1/p'; } > "$panel"
[ "$(grep -c ': {' "$panel")" -ge 4 ] || { cat "$panel"; fail "expected at least 4 snippets (gpio, i2c, can, serial)"; }
"$PB" check "$panel" || { cat "$panel"; fail "the pasted snippets do not pass check"; }
echo "devices-listing: ok"
echo "$out"
