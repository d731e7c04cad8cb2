#pragma once
// For the report decoder and encoder tests: a device as the driver sees it, its report
// descriptor parsed (a parse error fails the test) and its channel table built.
#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/hid/channel_table.hpp"
#include "drivers/hid/report_descriptor.hpp"

namespace pb::hid::test {

// ch() looks among every channel, or only among inputs (input true) or outputs (false).
struct Device {
  ReportDescriptor d;
  std::vector<ChannelDef> channels;
  std::optional<bool> input;
  explicit Device(const std::vector<std::uint8_t>& bytes, std::optional<bool> which = std::nullopt) : input(which) {
    auto r = parse_report_descriptor(bytes);
    EXPECT_TRUE(r.descriptor) << r.error;
    if (r.descriptor) d = *r.descriptor;
    channels = build_channels(d);
  }
  std::uint32_t ch(const char* name) const {
    int i = input ? find_channel(channels, name, *input) : find_channel(channels, name);
    EXPECT_GE(i, 0) << name;
    return std::uint32_t(i < 0 ? 0 : i);
  }
};

}  // namespace pb::hid::test
