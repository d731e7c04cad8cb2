#pragma once
// Helpers of the config tests: load a panel from text and get its diagnostics as the lines
// `panelbridge check` prints (FILE:LINE:COL: error: MESSAGE), so each test states the exact
// message a user sees.
#include <stdexcept>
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

// The panel `text` loads to, as file "p.yaml", its diagnostics in `d`. One that does not load
// throws with them: gtest fails the test there and stops it, as ASSERT_TRUE(cfg) would.
inline PanelConfig loaded(const std::string& text, Diagnostics& d) {
  auto cfg = load_panel_text(text, "p.yaml", d);
  if (!cfg) throw std::runtime_error("the panel did not load:\n" + d.format());
  return *std::move(cfg);
}

}  // namespace pb::config::test
