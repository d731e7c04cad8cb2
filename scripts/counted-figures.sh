#!/bin/sh
# The fast path, counted (issue 28): what a machine's load does not change, beside the goals.
#   - instructions per batched sample (256 inputs, a batch a round): callgrind of
#     `bench_runtime --count R 256` for R = 200 and 400, collecting only inside inject (the
#     sample's whole path: input shaping, bus, evaluation, output chain, device write); the
#     difference of the two runs over the 51,200 more samples, so start-up cancels out;
#   - loop wake-ups a second of the home cockpit (bench_home_cockpit's panel, default settings):
#     epoll_wait calls of its busiest thread (the loop) under `strace -f`, over that thread's
#     first to last call.
# The bench programs print their times themselves; those swing with the machine, these do not.
#
#   bash scripts/counted-figures.sh [BUILD_DIR]    (default build-rel; any build type counts,
#                                                   Release is what the goals are for)
# Needs valgrind and strace (apt-get install valgrind strace).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-rel}
for tool in valgrind strace; do
  command -v "$tool" >/dev/null || { echo "counted-figures: $tool is missing: apt-get install $tool" >&2; exit 2; }
done
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "counted-figures: no build in $build; make one: cmake -S $root -B $build -G Ninja -DCMAKE_BUILD_TYPE=Release" >&2
  exit 2
fi
cmake --build "$build" --target bench_runtime bench_home_cockpit >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

collected() {  # instructions callgrind collected inside inject for R rounds of 256 samples
  valgrind --tool=callgrind --toggle-collect='*inject*' --callgrind-out-file="$tmp/cg.$1" \
    "$build/bin/bench_runtime" --count "$1" 256 >/dev/null 2>"$tmp/cg.$1.log"
  sed -n 's/^summary: //p' "$tmp/cg.$1"
}
i200=$(collected 200)
i400=$(collected 400)
per_sample=$(( (i400 - i200) / (200 * 256) ))

strace -f -tt -e trace=epoll_wait -o "$tmp/strace" "$build/bin/bench_home_cockpit" 5 0 >"$tmp/home" 2>&1
wakeups=$(awk '{ n[$1]++; t = $2; split(t, h, ":"); s = h[1] * 3600 + h[2] * 60 + h[3];
                 if (!($1 in first)) first[$1] = s; last[$1] = s }
               END { best = 0; for (p in n) if (n[p] > best) { best = n[p]; span = last[p] - first[p] }
                     if (span > 0) printf "%.0f", best / span; else print 0 }' "$tmp/strace")
cpu=$(sed -n 's/^| loop thread CPU | \([0-9.]*\) %.*/\1/p' "$tmp/home")

echo "The fast path, counted ($build, $(date -u +%F))"
echo
echo "| figure | counted | goal |"
echo "|---|---|---|"
echo "| instructions per batched sample (256 x 1 kHz path), callgrind | $per_sample | <= 300 |"
echo "| home cockpit: loop wake-ups a second (epoll_wait, strace -f) | $wakeups | <= 200 |"
echo "| home cockpit: loop thread CPU (timed, under strace: an upper bound) | $cpu % | <= 0.3 % |"
