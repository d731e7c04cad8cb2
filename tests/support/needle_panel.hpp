#pragma once
// The numbered parts of a generated panel of many needles, for the tests and benches that load
// one (a fast path that must allocate nothing, a panel under load): n of a kind, numbered
// 0..n-1, each part as the lines that stand under its key (channels:, inputs:, animations:,
// outputs:).
#include <string>

namespace pb::test::needles {

// line(I) for I = "0" .. "n-1", one after another.
template <class Line>
std::string numbered(int n, Line line) {
  std::string s;
  for (int i = 0; i < n; ++i) s += line(std::to_string(i));
  return s;
}

// A sim device's silent input channels ch.I (under the device's channels:).
inline std::string silent_channels(int n) {
  return numbered(n, [](const std::string& i) { return "      ch." + i + ": { generate: silent }\n"; });
}

// Inputs from in/ch.I to DATAREF[I], the channel's 0..1023 read as 0..1.
inline std::string inputs(int n, const std::string& dataref) {
  return numbered(n, [&](const std::string& i) {
    return "  - { from: in/ch." + i + ", to: \"" + dataref + "[" + i + "]\", calibrate: [[0, 0], [1023, 1]] }\n";
  });
}

// Animations aI: a rotation of 0..270 degrees as DATAREF[I] goes 0..full, then the animation
// lines in `more` (escaped for YAML, each ending "\\n", e.g. "ANIM_hide 0 0.5 t/sw\\n").
inline std::string animations(int n, long full, const std::string& dataref, const std::string& more = "") {
  const std::string rotate = "ANIM_rotate 0 0 1 0 270 0 " + std::to_string(full) + " " + dataref;
  return numbered(n, [&](const std::string& i) {
    return "  a" + i + ": { anim: \"ANIM_begin\\n" + rotate + "[" + i + "]\\n" + more + "ANIM_end\" }\n";
  });
}

// Outputs from aI.rotation to gauges/servo.I, 0..270 degrees as 1000..2000 us, parked at 0,
// with the keys in `more` (e.g. ", limits: [900, 2100]").
inline std::string servo_outputs(int n, const std::string& more = "") {
  return numbered(n, [&](const std::string& i) {
    return "  - { from: a" + i + ".rotation, to: gauges/servo." + i + ", calibrate: [[0, 1000], [270, 2000]]" + more +
           ", park: 0 }\n";
  });
}

}  // namespace pb::test::needles
