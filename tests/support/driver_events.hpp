#pragma once
// For driver tests: the channel a bind gave, and the events a driver delivers
// (drivers::DriverEvents) kept in order, with the questions the tests ask of them (the last
// state's reason, one channel's values, whether a state was reported with a text, how often a
// state came).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "drivers/common/driver.hpp"

namespace pb::test {

// The channel of a bind_input/bind_output result; a refusal fails the test with its message
// (and gives channel 0).
inline drivers::ChannelId bound_channel(const drivers::BindResult& r) {
  EXPECT_TRUE(std::holds_alternative<drivers::ChannelId>(r))
      << (std::holds_alternative<std::string>(r) ? std::get<std::string>(r) : "");
  return std::holds_alternative<drivers::ChannelId>(r) ? std::get<drivers::ChannelId>(r) : 0;
}

struct DriverRecorder : drivers::DriverEvents {
  std::vector<std::pair<drivers::ChannelId, double>> samples;
  std::vector<std::pair<drivers::DeviceState, std::string>> states;
  std::vector<std::string> faults;

  void on_sample(drivers::ChannelId c, double v, drivers::Clock::time_point) override { samples.emplace_back(c, v); }
  void on_state(drivers::DeviceState s, std::string_view r) override { states.emplace_back(s, std::string(r)); }
  void on_fault(std::string_view text) override { faults.emplace_back(text); }

  std::string last_reason() const { return states.empty() ? "" : states.back().second; }
  std::vector<double> values(drivers::ChannelId c) const {
    std::vector<double> out;
    for (const auto& [ch, v] : samples)
      if (ch == c) out.push_back(v);
    return out;
  }
  bool saw(drivers::DeviceState s, const std::string& text) const {
    for (const auto& st : states)
      if (st.first == s && st.second.find(text) != std::string::npos) return true;
    return false;
  }
  int count(drivers::DeviceState s) const {
    int n = 0;
    for (const auto& st : states) n += st.first == s;
    return n;
  }
};

// For tests run where nobody steps through them (in the kernel VM): the samples, the last
// state's reason, and every state printed to the log as it comes.
struct LoggingRecorder : drivers::DriverEvents {
  std::vector<std::pair<drivers::ChannelId, double>> samples;
  std::string reason;
  void on_sample(drivers::ChannelId c, double v, drivers::Clock::time_point) override { samples.emplace_back(c, v); }
  void on_state(drivers::DeviceState s, std::string_view r) override {
    reason = r;
    std::printf("state %s: %s\n", drivers::to_string(s), reason.c_str());
  }
};

}  // namespace pb::test
