#pragma once
// Shared by the X-Plane panel tests: a work folder, the panel they run, the record reader, and
// the expected device values computed here from the panel's numbers (not by the engine).
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fake_xplane.hpp"
#include "support/test_dir.hpp"
#include "support/wait_until.hpp"

namespace pb::test::xp {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

inline const std::string kAirspeed = "sim/cockpit2/gauges/indicators/airspeed_kts_pilot";
inline const std::string kRpm = "sim/cockpit2/engine/indicators/engine_speed_rpm[0]";
inline const std::string kBattery = "sim/cockpit2/electrical/battery_on[0]";
inline const std::string kLanding = "sim/cockpit2/switches/landing_lights_on";  // written by a local input
inline const std::string kCommand = "sim/lights/landing_lights_toggle";

// asi: ANIM_rotate 0 -> 300 degrees for 0 -> 200 kts (extrapolated past the ends); the output
// table maps 0..300 degrees to 1000..2000 us and holds its end values outside.
inline double asi_us(double kts) {
  const double deg = std::clamp(kts / 200.0 * 300.0, 0.0, 300.0);
  return 1000.0 + deg / 300.0 * 1000.0;
}
// rpm: 0 -> 270 degrees for 0 -> 3500 rpm; 0..270 degrees -> 1000..2000 us.
inline double rpm_us(double rpm) {
  const double deg = std::clamp(rpm / 3500.0 * 270.0, 0.0, 270.0);
  return 1000.0 + deg / 270.0 * 1000.0;
}

struct PanelOptions {
  bool with_rpm = true;
  std::string asi_extra;  // e.g. ", slew: 600"
  std::string rpm_extra = ", on_stale: hold";
  bool local_inputs = false;  // the switch device: a momentary switch (DREF) and a command button (CMND)
};

// A panel reading three sim datarefs (two through animations, one directly) and one local one.
inline std::string panel_yaml(std::uint16_t port, const PanelOptions& o = {}) {
  std::string y = "panel: xp\n"
                  "sim:\n"
                  "  xplane: { host: 127.0.0.1, port: " + std::to_string(port) +
                  ", rate_hz: 30, stale_after: 1 }\n"
                  "devices:\n"
                  "  gauges: { driver: sim, outputs: [servo.asi, servo.rpm, lamp.bat, lamp.landing] }\n"
                  "  switches:\n"
                  "    driver: sim\n"
                  "    channels:\n";
  if (o.local_inputs)
    y += "      landing: { generate: steps, steps: [[0, 0], [0.5, 1]] }\n"
         "      button: { generate: steps, steps: [[0, 0], [0.6, 1], [0.9, 0]] }\n";
  else
    y += "      landing: { generate: none }\n"
         "      button: { generate: none }\n";
  y += "inputs:\n"
       "  - { from: switches/landing, to: \"" + kLanding + "\", mode: momentary }\n"
       "  - { from: switches/button, command: " + kCommand + " }\n"
       "animations:\n"
       "  asi:\n"
       "    anim: |\n"
       "      ANIM_begin\n"
       "        ANIM_rotate 0 0 -1 0 300 0 200 " + kAirspeed + "\n"
       "      ANIM_end\n";
  if (o.with_rpm)
    y += "  rpm:\n"
         "    anim: |\n"
         "      ANIM_begin\n"
         "        ANIM_rotate 0 0 -1 0 270 0 3500 " + kRpm + "\n"
         "      ANIM_end\n";
  y += "outputs:\n"
       "  - { from: asi.rotation, to: gauges/servo.asi, calibrate: [[0, 1000], [300, 2000]], park: 0" + o.asi_extra +
       " }\n";
  if (o.with_rpm)
    y += "  - { from: rpm.rotation, to: gauges/servo.rpm, calibrate: [[0, 1000], [270, 2000]], park: 0" +
         o.rpm_extra + " }\n";
  y += "  - { from: \"" + kBattery + "\", to: gauges/lamp.bat }\n"
       "  - { from: \"" + kLanding + "\", to: gauges/lamp.landing }\n";
  return y;
}

struct Workdir : TestDir {
  Workdir() : TestDir("pb-xp", /*keep_if_asked=*/true) {}
};

struct Rec {
  double t = 0;
  double value = 0;
};

// The recorded writes of one gauges channel, in order. Read while the daemon runs too: a last
// line it is still writing is not read.
inline std::vector<Rec> read_records(const fs::path& p, const std::string& channel) {
  std::vector<Rec> out;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    if (j["device"] == "gauges" && j["channel"] == channel) out.push_back({j["t"].get<double>(), j["value"].get<double>()});
  }
  return out;
}

inline std::string values_text(const std::vector<Rec>& recs) {
  std::string s;
  for (const auto& r : recs) s += std::to_string(r.t) + ":" + std::to_string(r.value) + " ";
  return s;
}

// Polls `cond` every 10 ms for at most `timeout` (a generous wait for an event, not a timing check).
inline bool wait_until(const std::function<bool()>& cond, std::chrono::milliseconds timeout = 10s) {
  return test::wait_until(cond, timeout, 10ms);
}

inline std::set<std::string> subscribed_names(const xplane::testing::FakeXPlane& sim) {
  std::set<std::string> names;
  for (const auto& [index, s] : sim.subscriptions()) names.insert(s.dataref);
  return names;
}

inline std::optional<std::int32_t> index_of(const xplane::testing::FakeXPlane& sim, const std::string& name) {
  for (const auto& [index, s] : sim.subscriptions())
    if (s.dataref == name) return index;
  return std::nullopt;
}

// A UDP port on 127.0.0.1 that nobody has open now (bound, read, closed): a port nobody
// answers on, or one to give a daemon's local_port.
inline std::uint16_t free_udp_port() {
  boost::asio::io_context io;
  boost::asio::ip::udp::socket s(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
  return s.local_endpoint().port();
}

inline const std::set<std::string> kSimDatarefs = {kAirspeed, kRpm, kBattery};

}  // namespace pb::test::xp
