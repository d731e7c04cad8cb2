#!/bin/sh
# The fast path, counted (issue 28): what a machine's load does not change, beside the goals.
#   - instructions per batched sample (256 inputs, a batch a round): callgrind of
#     `bench_runtime --count R 256` for R = 200 and 400, collecting only inside inject (the
#     sample's whole path: input shaping, bus, evaluation, output chain, device write); the
#     difference of the two runs over the 51,200 more samples, so start-up cancels out;
#   - instructions per X-Plane value: callgrind of `bench_xplane_panel --count F 2000` for F = 10
#     and 20 frames, collecting only inside the link's on_datagram (UDP receive, RREF parse,
#     bridge, bus, evaluation, output chain, device write), the difference over the 20,000 values;
#   - a table of where they go, stage by stage (each stage counted the same way on its own);
#   - loop wake-ups a second of the home cockpit (bench_home_cockpit's panel, default settings):
#     epoll_wait calls of its loop thread under `strace -f`, inside the bench's measuring
#     window (it prints the thread and the window).
# The bench programs print their times themselves; those swing with the machine, these do not.
#
#   bash scripts/counted-figures.sh [BUILD_DIR]    (default build-rel; any build type counts,
#                                                   Release is what the goals are for)
#   STAGES=0 bash scripts/counted-figures.sh ...   (the four figures only, without the table)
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
cmake --build "$build" --target bench_runtime bench_xplane_panel bench_home_cockpit >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Instructions callgrind collected inside the functions PATTERN names (their callees included),
# per unit, as the difference of two runs: per_unit PATTERN UNITS_BETWEEN BENCH "ARGS_A" "ARGS_B"
per_unit() {
  pattern=$1 units=$2 bench=$3
  for side in a b; do
    if [ $side = a ]; then args=$4; else args=$5; fi
    # shellcheck disable=SC2086  # the arguments are words
    valgrind --tool=callgrind --toggle-collect="$pattern" --callgrind-out-file="$tmp/cg.$side" \
      "$build/bin/$bench" $args >/dev/null 2>"$tmp/cg.$side.log" ||
      { echo "counted-figures: $bench $args failed under valgrind:" >&2; tail -5 "$tmp/cg.$side.log" >&2; exit 1; }
  done
  ia=$(sed -n 's/^summary: //p' "$tmp/cg.a"); ib=$(sed -n 's/^summary: //p' "$tmp/cg.b")
  echo $(( (${ib:-0} - ${ia:-0}) / units ))
}

# The batched sample: R = 200 and 400 rounds of 256 samples (51,200 samples between them, and
# the sparse load's 1,600 single-sample wake-ups, as the issue counted).
sample() { per_unit "$1" 51200 bench_runtime "--count 200 256" "--count 400 256"; }
# The X-Plane value: 10 and 20 frames of 2,000 values (20,000 values between them).
value() { per_unit "$1" 20000 bench_xplane_panel "--count 10 2000" "--count 20 2000"; }

per_sample=$(sample '*inject*')
per_value=$(value '*on_datagram*')

strace -f -tt -e trace=epoll_wait -o "$tmp/strace" "$build/bin/bench_home_cockpit" 5 >"$tmp/home" 2>&1
# The loop thread's epoll_wait calls inside the bench's measuring window (it prints both: the
# fake X-Plane in the same process has a loop of its own that wakes as often).
window=$(sed -n 's/^strace window: loop thread \([0-9]*\) from \([0-9:.]*\) to \([0-9:.]*\)$/\1 \2 \3/p' "$tmp/home")
[ -n "$window" ] || { echo "counted-figures: bench_home_cockpit printed no strace window:" >&2; tail -5 "$tmp/home" >&2; exit 1; }
wakeups=$(echo "$window" | awk -v f="$tmp/strace" '
  function secs(t,  h) { split(t, h, ":"); return h[1] * 3600 + h[2] * 60 + h[3] }
  { tid = $1; from = secs($2); to = secs($3)
    while ((getline line < f) > 0) {
      split(line, w, " ")
      if (w[1] == tid && line ~ /epoll_wait\(/ && line !~ /resumed>/) { s = secs(w[2]); if (s >= from && s <= to) n++ }
    }
    if (to > from) printf "%.0f", n / (to - from); else print 0 }')
cpu=$(sed -n 's/^| loop thread CPU | \([0-9.]*\) %.*/\1/p' "$tmp/home")
floor=$(sed -n 's/^| this machine.s floor: [^|]* | \([0-9.]*\) %.*/\1/p' "$tmp/home")

echo "The fast path, counted ($build, $(date -u +%F))"
echo
echo "| figure | counted | goal |"
echo "|---|---|---|"
echo "| instructions per batched sample (256 x 1 kHz path), callgrind | $per_sample | <= 300 |"
echo "| instructions per X-Plane value (RREF answer -> engine -> output write, 2,000 at a frame), callgrind | $per_value | <= 250 |"
echo "| home cockpit: loop wake-ups a second (epoll_wait, strace -f) | $wakeups | <= 200 |"
echo "| home cockpit: loop thread CPU (timed, under strace: an upper bound) | $cpu % | <= 0.3 % |"
echo "| - this machine's floor for it: a bare Asio timer waking 200 times a second, same run | $floor % | |"
[ "${STAGES:-1}" = 0 ] && exit 0

# Where they go: each stage's instructions, its callees included (so a stage's rows below it are
# parts of it), per sample and per value. STAGES=0 skips these (a minute per row).
rt=PanelRuntime
echo
echo "| stage (inclusive) | per batched sample | per X-Plane value |"
echo "|---|---|---|"
on_samples=$(sample "pb::daemon::$rt::on_samples(*")
on_sim_values=$(value "pb::daemon::$rt::on_sim_values(*")
echo "| whole path | $per_sample | $per_value |"
echo "| the device's or the link's part (sim driver's delivery; UDP receive, RREF parse, bridge) | $((per_sample - on_samples)) | $((per_value - on_sim_values)) |"
echo "| the runtime (on_samples; on_sim_values) | $on_samples | $on_sim_values |"
echo "| - input shaping and publish (PanelRuntime::on_sample_at) | $(sample "pb::daemon::$rt::on_sample_at(*") | - |"
echo "| -- shaping (AxisInput::on_sample) | $(sample 'pb::AxisInput::on_sample(*') | - |"
echo "| -- publish: bus, freshness, the sim (PanelRuntime::publish) | $(sample "pb::daemon::$rt::publish(*") | - |"
echo "| - propagation (PanelRuntime::propagate) | $(sample "pb::daemon::$rt::propagate()") | $(value "pb::daemon::$rt::propagate()") |"
echo "| -- evaluation (Evaluator::evaluate_changed) | $(sample 'pb::obj8::Evaluator::evaluate_changed(*') | $(value 'pb::obj8::Evaluator::evaluate_changed(*') |"
# The benches' outputs take the one-step path (PanelRuntime::track); update_output and drive are
# the general one (a slew, a threshold, a rest), which they do not reach.
echo "| -- output: target, chain and device write in one step (PanelRuntime::track) | $(sample "pb::daemon::$rt::track(*") | $(value "pb::daemon::$rt::track(*") |"
echo "| --- device write (SimDriver::write) | $(sample 'pb::sim::SimDriver::write(*') | $(value 'pb::sim::SimDriver::write(*') |"
