// The `share: { mqtt: ... }` section: defaults, every key, and errors at FILE:LINE:COL that say
// what would be valid.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "config/section_keys.hpp"
#include "config/yaml_reader.hpp"
#include "links/mqtt/share_config.hpp"

namespace pb::mqtt {
namespace {

struct Parsed {
  std::optional<ShareConfig> config;
  Diagnostics diags;
  std::string first() const { return diags.items().empty() ? std::string() : diags.items()[0].format(); }
};

// `text` is a whole panel file; the mqtt map is read as the integrator's loader hands it over.
Parsed parse(const std::string& text, const std::string& file = "panel.yaml") {
  Parsed p;
  YAML::Node root = YAML::Load(text);
  config::MapReader r(root["share"]["mqtt"], file, p.diags, "share.mqtt");
  p.config = parse_share_config(r);
  return p;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Refused, with exactly one error (what was said instead, where it was not).
::testing::AssertionResult refused_once(const Parsed& p) {
  if (p.config) return ::testing::AssertionFailure() << "accepted: " << p.diags.format();
  if (p.diags.error_count() != 1u)
    return ::testing::AssertionFailure() << p.diags.error_count() << " errors: " << p.diags.format();
  return ::testing::AssertionSuccess();
}

// A folder of its own with a panel file path in it (for the files named relative to it).
struct TempDir {
  TempDir() {
    char tmpl[] = "/tmp/pb-share-config-XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string file(const std::string& name, const std::string& content, mode_t mode) const {
    const std::string p = path + "/" + name;
    std::ofstream(p) << content;
    ::chmod(p.c_str(), mode);
    return p;
  }
  std::string path;
};

TEST(ShareConfig, TheIssuesExampleReadsWithTheDefaults) {
  auto p = parse(
      "share:\n"
      "  mqtt:\n"
      "    broker: \"127.0.0.1:1883\"\n"
      "    publish: [cockpit/lamp_test, cockpit/dimmer]\n"
      "    subscribe: [cockpit/lamp_test, cockpit/dimmer]\n");
  ASSERT_TRUE(p.config) << p.diags.format();
  EXPECT_TRUE(p.diags.empty()) << p.diags.format();
  EXPECT_EQ(p.config->broker.host, "127.0.0.1");
  EXPECT_EQ(p.config->broker.port, 1883);
  EXPECT_FALSE(p.config->broker.tls);
  EXPECT_EQ(p.config->publish, (std::vector<std::string>{"cockpit/lamp_test", "cockpit/dimmer"}));
  EXPECT_EQ(p.config->subscribe, p.config->publish);
  EXPECT_FALSE(p.config->stale_after);
  EXPECT_EQ(p.config->prefix, "panelbridge");
  EXPECT_EQ(p.config->client_id, "");
  EXPECT_EQ(p.config->min_period, 0.05);
  EXPECT_EQ(p.config->keepalive, 5);
}

TEST(ShareConfig, EveryKeyIsRead) {
  TempDir d;
  d.file("mqtt.pass", "secret\n", 0600);
  d.file("ca.crt", "-----BEGIN CERTIFICATE-----\n", 0644);
  auto p = parse(
      "share:\n"
      "  mqtt:\n"
      "    broker: mqtts://broker.lan\n"
      "    publish: [cockpit/*, \"cockpit/dimmer[2]\"]\n"
      "    subscribe: [overhead/*]\n"
      "    stale_after: 1.5\n"
      "    prefix: home/cockpit\n"
      "    client_id: pb-overhead\n"
      "    username: panel\n"
      "    password_file: mqtt.pass\n"
      "    ca_file: ca.crt\n"
      "    min_period: 0.1\n"
      "    keepalive: 10\n",
      d.path + "/panel.yaml");
  ASSERT_TRUE(p.config) << p.diags.format();
  EXPECT_TRUE(p.diags.empty()) << p.diags.format();
  EXPECT_EQ(p.config->broker, (BrokerAddress{"broker.lan", 8883, true}));
  EXPECT_EQ(p.config->publish, (std::vector<std::string>{"cockpit/*", "cockpit/dimmer[2]"}));
  EXPECT_EQ(p.config->subscribe, (std::vector<std::string>{"overhead/*"}));
  EXPECT_EQ(p.config->stale_after, 1.5);
  EXPECT_EQ(p.config->prefix, "home/cockpit");
  EXPECT_EQ(p.config->client_id, "pb-overhead");
  EXPECT_EQ(p.config->username, "panel");
  EXPECT_EQ(p.config->password_file, d.path + "/mqtt.pass");  // relative to the panel file
  EXPECT_EQ(p.config->ca_file, d.path + "/ca.crt");
  EXPECT_EQ(p.config->min_period, 0.1);
  EXPECT_EQ(p.config->keepalive, 10);
}

TEST(ShareConfig, BrokerFormsAndTheirPorts) {
  EXPECT_EQ(parse_broker("127.0.0.1:1883"), (BrokerAddress{"127.0.0.1", 1883, false}));
  EXPECT_EQ(parse_broker("mqtt://broker.local"), (BrokerAddress{"broker.local", 1883, false}));
  EXPECT_EQ(parse_broker("mqtt://broker.local:1884"), (BrokerAddress{"broker.local", 1884, false}));
  EXPECT_EQ(parse_broker("mqtts://broker.local"), (BrokerAddress{"broker.local", 8883, true}));
  EXPECT_EQ(parse_broker("mqtts://10.0.0.2:9883"), (BrokerAddress{"10.0.0.2", 9883, true}));
  EXPECT_EQ(parse_broker("[::1]:1883"), (BrokerAddress{"::1", 1883, false}));
  EXPECT_EQ(parse_broker("mqtt://[fe80::1]"), (BrokerAddress{"fe80::1", 1883, false}));
  EXPECT_EQ(parse_broker("[::1]:1883")->text(), "[::1]:1883");
  EXPECT_EQ(parse_broker("mqtts://b:8883")->text(), "mqtts://b:8883");
  for (const char* bad :
       {"", "broker.local", "127.0.0.1", "127.0.0.1:0", "127.0.0.1:70000", "127.0.0.1:x", "http://broker:80", "mqtt://",
        "::1:1883", "[::1", "[nope]:1883", "300.1.1.1:1883", "bro ker:1883", "mqtt://broker:1883/x"}) {
    std::string why;
    EXPECT_FALSE(parse_broker(bad, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

TEST(ShareConfig, APasswordFileReadableByOthersIsAnErrorNamingItsModeAndTheFix) {
  TempDir d;
  const std::string pass = d.file("mqtt.pass", "secret\n", 0644);
  auto p = parse(
      "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: [a/b]\n    username: panel\n"
      "    password_file: " +
      pass + "\n");
  ASSERT_TRUE(refused_once(p));
  const std::string m = p.first();
  EXPECT_TRUE(has(m, "0644")) << m;
  EXPECT_TRUE(has(m, "chmod 600 " + pass)) << m;
  EXPECT_EQ(m.rfind("panel.yaml:6:20:", 0), 0u) << m;
  EXPECT_TRUE(check_password_file_mode(pass));
  ::chmod(pass.c_str(), 0400);
  EXPECT_FALSE(check_password_file_mode(pass));  // stricter is fine
}

TEST(ShareConfig, APasswordNeedsAUserName) {
  TempDir d;
  const std::string pass = d.file("mqtt.pass", "secret\n", 0600);
  auto p = parse("share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: [a/b]\n    password_file: " + pass + "\n");
  ASSERT_TRUE(refused_once(p));
  EXPECT_TRUE(has(p.first(), "needs username")) << p.first();
}

TEST(ShareConfig, RangesComeFromTheKeyTable) {
  auto p = parse(
      "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: [a/b]\n    stale_after: 0\n"
      "    keepalive: 2\n    min_period: -1\n");
  EXPECT_FALSE(p.config);
  EXPECT_EQ(p.diags.error_count(), 3u) << p.diags.format();
}

TEST(ShareConfig, UnknownKeyIsRejectedWithASuggestion) {
  auto p = parse("share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publsh: [a/b]\n");
  EXPECT_FALSE(p.config);
  ASSERT_GE(p.diags.error_count(), 1u);
  const std::string m = p.diags.format();
  EXPECT_TRUE(has(m, "panel.yaml:4:5:")) << m;
  EXPECT_TRUE(has(m, "'publish'")) << m;
}

// A section refused with one error (or, where `warned`, accepted with one warning): the first
// message's text starting at `at` (FILE:LINE:COL) and holding each of `says`.
struct Said {
  std::string name;  // the case's name in the test list: ShareConfig/SaysOnce.Section/NAME
  std::string yaml;
  std::vector<std::string> says;
  std::string at = "";
  bool warned = false;
};

const std::vector<Said> kSaidOnce = {
    // name, the panel's text, what the message says[, where it starts, whether a warning]
    {"TheBrokerIsRequired", "share:\n  mqtt:\n    publish: [a/b]\n", {"broker"}},
    {"ABadBrokerIsReportedAtItsValueWithTheForms", "share:\n  mqtt:\n    broker: broker.local\n    publish: [a/b]\n",
     {"share.mqtt.broker", "mqtts://HOST[:PORT]"}, "panel.yaml:3:13:"},
    {"MqttWildcardsInAListAreRefusedAtTheItemWithWhatToWrite",
     "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: [cockpit/lamp_test, cockpit/+]\n",
     {"share.mqtt.publish[1]", "MQTT wildcard", "'cockpit/*'"}, "panel.yaml:4:34:"},
    {"MqttWildcardsInTheSubscribeListToo", "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    subscribe: [\"cockpit/#\"]\n",
     {"share.mqtt.subscribe[0]"}},
    {"AListMustBeAList", "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: cockpit/*\n", {"expected a list"}},
    {"APasswordFileThatIsNotHereIsOnlyAWarning",
     "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: [a/b]\n    username: panel\n"
     "    password_file: /nonexistent/mqtt.pass\n",
     {"does not exist here"}, "", true},
    {"ACaFileIsForTls", "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: [a/b]\n    ca_file: /etc/ssl/ca.pem\n",
     {"mqtts://"}},
    {"MinPeriodMustLetConfirmationsKeepUp",
     "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: [a/b]\n    stale_after: 0.3\n    min_period: 0.2\n",
     {"stale_after/3 (0.1 s)"}},
    {"ABadPrefixIsRefused", "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n    publish: [a/b]\n    prefix: \"cockpit/#\"\n",
     {"share.mqtt.prefix"}},
    {"SharingNothingIsAWarning", "share:\n  mqtt:\n    broker: 127.0.0.1:1883\n", {"shares nothing"}, "", true},
};

class SaysOnce : public ::testing::TestWithParam<Said> {};

TEST_P(SaysOnce, Section) {
  const Said& c = GetParam();
  auto p = parse(c.yaml);
  if (c.warned) {
    ASSERT_TRUE(p.config) << p.diags.format();
    EXPECT_EQ(p.diags.warning_count(), 1u) << p.diags.format();
  } else {
    ASSERT_TRUE(refused_once(p));
  }
  const std::string m = p.first();
  EXPECT_EQ(m.rfind(c.at, 0), 0u) << m;
  for (const auto& part : c.says) EXPECT_TRUE(has(m, part)) << m;
}

INSTANTIATE_TEST_SUITE_P(ShareConfig, SaysOnce, ::testing::ValuesIn(kSaidOnce),
                         [](const ::testing::TestParamInfo<Said>& info) { return info.param.name; });

TEST(ShareConfig, EveryKeyOfTheTableIsDocumented) {
  const auto& t = share_mqtt_keys();
  EXPECT_EQ(t.id, "share_mqtt");
  EXPECT_FALSE(t.doc.empty());
  for (const auto& k : t.keys) EXPECT_FALSE(k.doc.empty()) << k.name;
  EXPECT_EQ(t.names().size(), 11u);
}

}  // namespace
}  // namespace pb::mqtt
