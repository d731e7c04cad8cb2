// The `sim: { xplane: ... }` section: defaults, every key, and errors at FILE:LINE:COL.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "config/yaml_reader.hpp"
#include "links/xplane/udp/xplane_config.hpp"

namespace pb::xplane {
namespace {

struct Parsed {
  std::optional<XPlaneConfig> config;
  Diagnostics diags;
};

// `text` is a whole panel file; the xplane map is read as the integrator's loader hands it over.
Parsed parse(const std::string& text) {
  Parsed p;
  YAML::Node root = YAML::Load(text);
  config::MapReader r(root["sim"]["xplane"], "panel.yaml", p.diags, "sim.xplane");
  p.config = parse_xplane_config(r);
  return p;
}

TEST(XPlaneConfig, EmptySectionGivesTheDefaults) {
  auto p = parse("sim:\n  xplane: {}\n");
  ASSERT_TRUE(p.config) << p.diags.format();
  EXPECT_EQ(p.config->host, "auto");
  EXPECT_TRUE(p.config->auto_discover());
  EXPECT_EQ(p.config->port, 49000);
  EXPECT_EQ(p.config->rate_hz, 30);
  EXPECT_EQ(p.config->stale_after, 2);
  EXPECT_EQ(p.config->beacon_group, "239.255.1.1");
  EXPECT_EQ(p.config->beacon_port, 49707);
}

TEST(XPlaneConfig, EveryKeyIsRead) {
  auto p = parse(
      "sim:\n"
      "  xplane:\n"
      "    host: 192.168.1.20\n"
      "    port: 49001\n"
      "    rate_hz: 60\n"
      "    stale_after: 5\n"
      "    resubscribe_max: 10\n"
      "    dref_min_period: 0.1\n"
      "    local_port: 49005\n"
      "    beacon_group: 239.255.1.2\n"
      "    beacon_port: 50000\n"
      "    beacon_silence: 4\n");
  ASSERT_TRUE(p.config) << p.diags.format();
  EXPECT_EQ(p.config->host, "192.168.1.20");
  EXPECT_EQ(p.config->port, 49001);
  EXPECT_EQ(p.config->rate_hz, 60);
  EXPECT_EQ(p.config->stale_after, 5);
  EXPECT_EQ(p.config->resubscribe_max, 10);
  EXPECT_EQ(p.config->dref_min_period, 0.1);
  EXPECT_EQ(p.config->local_port, 49005);
  EXPECT_EQ(p.config->beacon_group, "239.255.1.2");
  EXPECT_EQ(p.config->beacon_port, 50000);
  EXPECT_EQ(p.config->beacon_silence, 4);
}

TEST(XPlaneConfig, HostNameIsAccepted) {
  auto p = parse("sim:\n  xplane:\n    host: xplane-pc.local\n");
  ASSERT_TRUE(p.config) << p.diags.format();
  EXPECT_EQ(p.config->host, "xplane-pc.local");
  EXPECT_FALSE(p.config->auto_discover());
}

// A panel whose section is refused: no config, `errors` errors; the first one's formatted text
// starting at `at` (FILE:LINE:COL) and holding each of `contains`, its message each of `says`.
struct Refused {
  std::string name;  // the case's name in the test list: XPlaneConfig/Refuses.Panel/NAME
  std::string yaml;
  std::string at = "";
  std::vector<std::string> contains = {};
  std::vector<std::string> says = {};
  std::size_t errors = 1;
};

const std::vector<Refused> kRefused = {
    {.name = "BadAddressIsReportedAtItsValue",
     .yaml = "sim:\n  xplane:\n    host: 192.168.1.300\n",
     .at = "panel.yaml:3:11:",
     .contains = {"sim.xplane.host", "0..255"}},
    {.name = "BadHostNameSaysWhatWouldBeValid", .yaml = "sim:\n  xplane:\n    host: \"x plane\"\n", .says = {"'auto'"}},
    {.name = "PortOutOfRangeIsReportedWithTheRange",
     .yaml = "sim:\n  xplane:\n    port: 70000\n",
     .at = "panel.yaml:3:11:",
     .contains = {"65535"}},
    {.name = "RateAndStaleAfterMustBePositive", .yaml = "sim:\n  xplane:\n    rate_hz: 0\n    stale_after: -1\n", .errors = 2},
    {.name = "NonMulticastBeaconGroupIsRejected", .yaml = "sim:\n  xplane:\n    beacon_group: 10.0.0.1\n", .says = {"multicast"}},
    {.name = "UnknownKeyIsRejectedWithASuggestion",
     .yaml = "sim:\n  xplane:\n    hots: 10.0.0.1\n",
     .at = "panel.yaml:3:5:",
     .contains = {"'host'"}},
};

class Refuses : public ::testing::TestWithParam<Refused> {};

TEST_P(Refuses, Panel) {
  const Refused& r = GetParam();
  auto p = parse(r.yaml);
  EXPECT_FALSE(p.config);
  ASSERT_EQ(p.diags.error_count(), r.errors) << p.diags.format();
  const std::string m = p.diags.items()[0].format();
  EXPECT_EQ(m.rfind(r.at, 0), 0u) << m;
  for (const auto& text : r.contains) EXPECT_NE(m.find(text), std::string::npos) << m;
  for (const auto& text : r.says) EXPECT_NE(p.diags.items()[0].message.find(text), std::string::npos) << p.diags.format();
}

INSTANTIATE_TEST_SUITE_P(XPlaneConfig, Refuses, ::testing::ValuesIn(kRefused),
                         [](const ::testing::TestParamInfo<Refused>& info) { return info.param.name; });

TEST(XPlaneConfig, CheckHostAcceptsTheThreeForms) {
  EXPECT_FALSE(check_host("auto"));
  EXPECT_FALSE(check_host("127.0.0.1"));
  EXPECT_FALSE(check_host("localhost"));
  EXPECT_TRUE(check_host("1.2.3"));
  EXPECT_TRUE(check_host("-bad.example"));
  EXPECT_TRUE(check_host(""));
}

}  // namespace
}  // namespace pb::xplane
