#pragma once
// Helpers of the config tests: load a panel from text and get its diagnostics as the lines
// `panelbridge check` prints (FILE:LINE:COL: error: MESSAGE), so each test states the exact
// message a user sees.
#include <string>
#include <vector>

#include "config/panel_config.hpp"

namespace pb::config::test {

using Lines = std::vector<std::string>;

inline Lines lines_of(const Diagnostics& d) {
  Lines out;
  for (const auto& i : d.items()) out.push_back(i.format());
  return out;
}

// The devices most tests need; its 8 lines come first, so a test's own YAML starts at line 9.
inline constexpr const char* kDevices =
    "panel: t\n"                                                       // 1
    "devices:\n"                                                       // 2
    "  quadrant:\n"                                                    // 3
    "    driver: sim\n"                                                // 4
    "    channels:\n"                                                  // 5
    "      axis.Z: { generate: sine }\n"                               // 6
    "      button.3: { generate: square }\n"                           // 7
    "  gauges: { driver: sim, outputs: [servo.0, servo.1, lamp.0] }\n";  // 8

// Loads `text` as file "p.yaml"; returns every diagnostic line. *ok tells whether it loaded.
inline Lines load_lines(const std::string& text, bool* ok = nullptr) {
  Diagnostics d;
  auto cfg = load_panel_text(text, "p.yaml", d);
  if (ok) *ok = cfg.has_value();
  return lines_of(d);
}

}  // namespace pb::config::test
