#!/bin/sh
# Inside the VM: load the named kernel modules, then run the test program.
# usage: run-with-modules.sh MODULE [PARAM=VALUE...]... -- PROGRAM [ARGS...]
#   words with '=' are parameters of the module before them: i2c-stub chip_addr=0x40
# hid-generic is not loaded by itself without udev, so tests name every module they need.
load() { [ -z "$mod" ] || modprobe "$mod" $params || { echo "guest: modprobe $mod $params failed"; exit 10; }; }
mod="" params=""
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  case "$1" in
    *=*) [ -n "$mod" ] || { echo "guest: parameter $1 before any module"; exit 10; }; params="$params $1";;
    *) load; mod="$1" params="";;
  esac
  shift
done
load
[ "${1:-}" = "--" ] && shift
[ $# -ge 1 ] || { echo "guest: no program given"; exit 11; }
echo "guest: kernel $(uname -r), up $(cut -d' ' -f1 /proc/uptime) s, running $1"
exec "$@"
