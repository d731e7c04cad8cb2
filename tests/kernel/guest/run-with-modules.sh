#!/bin/sh
# Inside the VM: load the named kernel modules, then run the test program.
# usage: run-with-modules.sh MODULE... -- PROGRAM [ARGS...]
# hid-generic is not loaded by itself without udev, so tests name every module they need.
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  modprobe "$1" || { echo "guest: modprobe $1 failed"; exit 10; }
  shift
done
[ "${1:-}" = "--" ] && shift
[ $# -ge 1 ] || { echo "guest: no program given"; exit 11; }
echo "guest: kernel $(uname -r), up $(cut -d' ' -f1 /proc/uptime) s, running $1"
exec "$@"
