// `web:` of the panel file and [ADDR:]PORT (shared with `run --web`): defaults, every key,
// unknown keys rejected with a suggestion, bad addresses named with what would be valid.
#include <gtest/gtest.h>

#include "panel_text.hpp"

namespace pb::config {
namespace {

using test::kDevices;
using test::Lines;
using test::load_lines;

std::optional<PanelConfig> load(const std::string& text) {
  Diagnostics d;
  auto cfg = load_panel_text(std::string(kDevices) + text, "p.yaml", d);
  EXPECT_EQ(d.error_count(), 0u) << (d.items().empty() ? "" : d.items().front().format());
  return cfg;
}

TEST(WebSection, AbsentMeansNoConsole) {
  auto cfg = load("");
  ASSERT_TRUE(cfg);
  EXPECT_FALSE(cfg->web);
  cfg = load("web:\n");
  ASSERT_TRUE(cfg);
  EXPECT_FALSE(cfg->web);
}

TEST(WebSection, DefaultsToLoopback) {
  auto cfg = load("web: {}\n");
  ASSERT_TRUE(cfg && cfg->web);
  EXPECT_EQ(cfg->web->host, "127.0.0.1");
  EXPECT_EQ(cfg->web->port, kDefaultWebPort);
  EXPECT_FALSE(cfg->web->token_file);
  EXPECT_FALSE(cfg->web->read_only);
  EXPECT_EQ(cfg->web->pos.line, 9);
}

TEST(WebSection, EveryKey) {
  auto cfg = load("web: { listen: '0.0.0.0:9000', token_file: /var/lib/panelbridge/t.token, read_only: true, "
                  "test_idle: 5 }\n");
  ASSERT_TRUE(cfg && cfg->web);
  EXPECT_EQ(cfg->web->host, "0.0.0.0");
  EXPECT_EQ(cfg->web->port, 9000);
  EXPECT_EQ(cfg->web->token_file.value_or(""), "/var/lib/panelbridge/t.token");
  EXPECT_TRUE(cfg->web->read_only);
  EXPECT_EQ(cfg->web->test_idle, 5.0);
  EXPECT_EQ(load("web: {}\n")->web->test_idle, 60.0);
}

TEST(WebSection, TestIdleIsARangeOfSeconds) {
  EXPECT_EQ(load_lines(std::string(kDevices) + "web: { test_idle: 0 }\n"),
            Lines{"p.yaml:9:19: error: web.test_idle: 0 is out of range; valid: from 1 to 3600"});
}

TEST(WebSection, UnknownKeySuggests) {
  EXPECT_EQ(load_lines(std::string(kDevices) + "web: { lisen: 8080 }\n"),
            Lines{"p.yaml:9:8: error: web: unknown key 'lisen' (did you mean 'listen'?); valid keys: listen, "
                  "read_only, test_idle or token_file"});
}

TEST(WebSection, BadListenNamesWhatIsValid) {
  const auto lines = load_lines(std::string(kDevices) + "web: { listen: 'pi.local:80' }\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "p.yaml:9:16: error: web.listen: 'pi.local:80': 'pi.local' is not an IPv4 address (host names "
                      "are not resolved: give the address) (expected [ADDR:]PORT, e.g. 8088, 0.0.0.0:8088 or [::1]:8088)");
}

TEST(ParseListen, PortAloneAddressAndPortIpv6) {
  std::string err;
  EXPECT_EQ(parse_listen("8088", &err), (std::pair<std::string, std::uint16_t>{"127.0.0.1", 8088}));
  EXPECT_EQ(parse_listen("0", &err), (std::pair<std::string, std::uint16_t>{"127.0.0.1", 0}));
  EXPECT_EQ(parse_listen("192.168.1.20:80", &err), (std::pair<std::string, std::uint16_t>{"192.168.1.20", 80}));
  EXPECT_EQ(parse_listen("[::1]:8088", &err), (std::pair<std::string, std::uint16_t>{"::1", 8088}));
  for (const char* bad : {"", "x", "65536", "1.2.3:80", "[::1]8088", "[zz]:1", ":80", "80:"}) {
    err.clear();
    EXPECT_FALSE(parse_listen(bad, &err)) << bad;
    EXPECT_NE(err.find("expected [ADDR:]PORT"), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace pb::config
