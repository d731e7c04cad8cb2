#include "links/mqtt/share_config.hpp"

#include "config/panel_config.hpp"

#include <arpa/inet.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "config/yaml_reader.hpp"
#include "io/number_text.hpp"
#include "links/mqtt/payload.hpp"
#include "links/mqtt/share_pattern.hpp"
#include "links/mqtt/topics.hpp"

namespace pb::mqtt {
namespace {

constexpr std::string_view kBrokerForms =
    "expected HOST:PORT (e.g. 127.0.0.1:1883), mqtt://HOST[:PORT] (port 1883) or mqtts://HOST[:PORT] (TLS, port 8883)";

bool is_ipv6(const std::string& s) {
  in6_addr a{};
  return ::inet_pton(AF_INET6, s.c_str(), &a) == 1;
}

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return ::inet_pton(AF_INET, s.c_str(), &a) == 1;
}

// RFC 1123 labels: letters, digits and '-', not at a label's ends.
bool is_hostname(std::string_view s) {
  if (s.empty() || s.size() > 253) return false;
  std::size_t label = 0;
  char prev = '.';
  for (char c : s) {
    if (c == '.') {
      if (label == 0 || prev == '-') return false;
      label = 0;
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '-') {
      if ((label == 0 && c == '-') || ++label > 63) return false;
    } else {
      return false;
    }
    prev = c;
  }
  return label > 0 && prev != '-';
}

bool fail(std::string* why, std::string text) {
  if (why) *why = std::move(text);
  return false;
}

std::string mode_text(mode_t m) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(m & 07777));
  return buf;
}

std::string resolve(const config::MapReader& r, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(r.file()).parent_path() / p;
  return p.string();
}

// A list of names or patterns; each item is reported at its own position.
void read_list(config::MapReader& r, std::string_view key, std::vector<std::string>& out) {
  const YAML::Node n = r.node(key);
  if (!n.IsDefined() || n.IsNull()) return;
  const std::string path = r.key_path(key);
  if (!n.IsSequence()) {
    r.error(key, "expected a list of dataref names or patterns, e.g. [cockpit/lamp_test, cockpit/*]");
    return;
  }
  std::set<std::string, std::less<>> seen;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item_path = path + "[" + std::to_string(i) + "]";
    auto s = config::to_string(n[i], r.file(), r.diags(), item_path);
    if (!s) continue;
    if (auto bad = check_share_name(*s, true)) {
      r.error_at(n[i], item_path + ": " + *bad);
      continue;
    }
    if (!seen.insert(*s).second) {
      r.diags().warning(config::pos_of(n[i], r.file()), item_path + ": '" + *s + "' is listed twice");
      continue;
    }
    out.push_back(*s);
  }
}

}  // namespace

std::string BrokerAddress::text() const {
  std::string h = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  return (tls ? "mqtts://" : "") + h + ":" + std::to_string(port);
}

std::optional<BrokerAddress> parse_broker(std::string_view text, std::string* why) {
  BrokerAddress b;
  std::string_view s = text;
  bool scheme = false;
  if (s.substr(0, 8) == "mqtts://") {
    b.tls = true;
    b.port = 8883;
    scheme = true;
    s.remove_prefix(8);
  } else if (s.substr(0, 7) == "mqtt://") {
    scheme = true;
    s.remove_prefix(7);
  } else if (const auto p = s.find("://"); p != std::string_view::npos) {
    fail(why, "'" + std::string(s.substr(0, p + 3)) + "' is not a broker's scheme; " + std::string(kBrokerForms));
    return std::nullopt;
  }
  std::string_view port_text;
  bool has_port = false;
  if (!s.empty() && s.front() == '[') {
    const auto close = s.find(']');
    if (close == std::string_view::npos) {
      fail(why, "'" + std::string(text) + "': an IPv6 address is closed by ']', as in [::1]:1883");
      return std::nullopt;
    }
    b.host = std::string(s.substr(1, close - 1));
    std::string_view rest = s.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') {
        fail(why, "'" + std::string(text) + "': after ']' comes :PORT; " + std::string(kBrokerForms));
        return std::nullopt;
      }
      has_port = true;
      port_text = rest.substr(1);
    }
    if (!is_ipv6(b.host)) {
      fail(why, "'" + b.host + "' in brackets is not an IPv6 address");
      return std::nullopt;
    }
  } else {
    const auto colon = s.rfind(':');
    if (colon != std::string_view::npos && s.find(':') != colon) {
      fail(why, "'" + std::string(text) + "': write an IPv6 address in brackets, as in [::1]:1883");
      return std::nullopt;
    }
    b.host = std::string(s.substr(0, colon));
    if (colon != std::string_view::npos) {
      has_port = true;
      port_text = s.substr(colon + 1);
    }
    const bool numeric = !b.host.empty() && std::all_of(b.host.begin(), b.host.end(), [](char c) {
      return (c >= '0' && c <= '9') || c == '.';
    });
    if (numeric ? !is_ipv4(b.host) : !is_hostname(b.host)) {
      fail(why, b.host.empty() ? "'" + std::string(text) + "' names no host; " + std::string(kBrokerForms)
                               : "'" + b.host + "' is not a host: expected an IPv4 address (192.168.1.10), a name " +
                                     "(broker.local) or an IPv6 address in brackets");
      return std::nullopt;
    }
  }
  if (!has_port && !scheme) {
    fail(why, "'" + std::string(text) + "' has no port; " + std::string(kBrokerForms));
    return std::nullopt;
  }
  if (has_port) {
    unsigned port = 0;
    const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (port_text.empty() || ec != std::errc() || end != port_text.data() + port_text.size() || port == 0 ||
        port > 65535) {
      fail(why, "'" + std::string(port_text) + "' is not a port: expected 1..65535 (mosquitto listens on 1883, or on "
                "8883 for TLS)");
      return std::nullopt;
    }
    b.port = static_cast<std::uint16_t>(port);
  }
  return b;
}

std::optional<std::string> check_password_file_mode(const std::string& path) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) return "cannot read password_file " + path + ": " + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "password_file " + path + " is not a regular file";
  if ((st.st_mode & 077) != 0)
    return "password_file " + path + " has mode " + mode_text(st.st_mode) +
           " (group or others may read it); a password file must be mode 0600 or stricter: chmod 600 " + path;
  return std::nullopt;
}

const config::KeyTable& share_mqtt_keys() {
  using config::KeyType;
  static constexpr std::string_view kList = R"j({"type": "array", "items": {"type": "string",
                                                 "pattern": "^[^+#$/ ][^+# ]*$"}})j";
  static const config::KeyTable t{
      .id = "share_mqtt",
      .doc = "the share link: local datarefs shared with the cockpit's other panels through an MQTT broker",
      .keys = {
          {.name = "broker", .type = KeyType::string,
           .doc = "HOST:PORT, mqtt://HOST[:PORT] (port 1883) or mqtts://HOST[:PORT] (TLS, port 8883)",
           .required = true},
          {.name = "publish", .type = KeyType::custom,
           .doc = "local datarefs this panel gives the others: names or patterns ('*' matches within one level, "
                  "e.g. cockpit/*; a name without [i] gives every element of the array)",
           .schema = kList},
          {.name = "subscribe", .type = KeyType::custom,
           .doc = "datarefs this panel takes from the others: names or patterns as in publish (a name in both lists "
                  "is published by the panel whose input writes it)",
           .schema = kList},
          {.name = "stale_after", .type = KeyType::number,
           .doc = "seconds a taken value may go unconfirmed before it is stale (publishers re-send every "
                  "stale_after/3; give every panel the same); absent: no timeout",
           .min = 0.1, .max = 3600},
          {.name = "prefix", .type = KeyType::string,
           .doc = "the first level(s) of every topic: PREFIX/NAME, PREFIX/$panel/PANEL/status",
           .default_text = "panelbridge"},
          {.name = "client_id", .type = KeyType::string, .doc = "the MQTT client id (unique per broker)",
           .default_text = "panelbridge-PANEL"},
          {.name = "username", .type = KeyType::string, .doc = "the user name the broker checks (optional)"},
          {.name = "password_file", .type = KeyType::string,
           .doc = "the file holding username's password (mode 0600; a trailing newline is not part of it), relative "
                  "to the panel file"},
          {.name = "ca_file", .type = KeyType::string,
           .doc = "mqtts: the CA certificate (PEM) the broker's certificate is verified with, relative to the panel "
                  "file; absent: the system's CAs"},
          {.name = "min_period", .type = KeyType::number,
           .doc = "shortest time between two publishes of one dataref, seconds (later values wait; the latest is "
                  "always sent)",
           .min = 0, .max = 10, .default_text = "0.05"},
          {.name = "keepalive", .type = KeyType::integer,
           .doc = "MQTT keepalive, seconds: the broker declares a silent panel gone (its will: offline) after 1.5x "
                  "this",
           .min = 5, .max = 3600, .default_text = "5"},
      }};
  return t;
}

std::optional<ShareConfig> parse_share_config(config::MapReader& r) {
  r.use_table(share_mqtt_keys());
  if (!r.valid()) return std::nullopt;
  const std::size_t errors_before = r.diags().error_count();
  ShareConfig c;
  if (auto v = r.string("broker")) {
    std::string why;
    if (auto b = parse_broker(*v, &why))
      c.broker = *b;
    else
      r.error("broker", why);
  }
  read_list(r, "publish", c.publish);
  read_list(r, "subscribe", c.subscribe);
  if (auto v = r.number("stale_after")) c.stale_after = *v;
  if (auto v = r.string("prefix")) {
    if (auto bad = check_prefix(*v))
      r.error("prefix", *bad);
    else
      c.prefix = *v;
  }
  if (auto v = r.string("client_id")) {
    if (v->empty() || v->size() > 256 || !valid_utf8(*v) ||
        std::any_of(v->begin(), v->end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x20; }))
      r.error("client_id", "expected 1 to 256 printable characters (the default is panelbridge-PANEL)");
    else
      c.client_id = *v;
  }
  if (auto v = r.string("username")) {
    if (v->empty())
      r.error("username", "is empty; write the user name, or drop the key for a broker that allows anonymous clients");
    else
      c.username = *v;
  }
  if (auto v = r.string("password_file")) {
    c.password_file = resolve(r, *v);
    std::error_code ec;
    if (!std::filesystem::exists(c.password_file, ec))
      r.warning("password_file", c.password_file + " does not exist here; the panel's daemon needs it to connect");
    else if (auto bad = check_password_file_mode(c.password_file))
      r.error("password_file", *bad);
    if (c.username.empty() && !r.has("username"))
      r.error("password_file", "needs username: the broker checks a user name and its password together");
  }
  if (auto v = r.string("ca_file")) {
    c.ca_file = resolve(r, *v);
    std::error_code ec;
    if (r.has("broker") && !c.broker.host.empty() && !c.broker.tls)
      r.error("ca_file", "is for a TLS broker; write broker: mqtts://HOST[:PORT], or drop ca_file");
    else if (!std::filesystem::exists(c.ca_file, ec))
      r.warning("ca_file", c.ca_file + " does not exist here; the panel's daemon needs it to connect");
  }
  if (auto v = r.number("min_period")) c.min_period = *v;
  if (auto v = r.integer("keepalive")) c.keepalive = static_cast<int>(*v);
  if (c.stale_after && c.min_period > *c.stale_after / 3)
    r.error("min_period", "must be at most stale_after/3 (" + rounded_text(*c.stale_after / 3, 3) +
                              " s): a given value is confirmed every stale_after/3, and min_period would hold it "
                              "back longer");
  if (c.publish.empty() && c.subscribe.empty() && r.diags().error_count() == errors_before)
    r.diags().warning(r.where(), r.path() + ": shares nothing; list datarefs under publish: or subscribe:");
  r.finish();
  if (r.diags().error_count() != errors_before) return std::nullopt;
  return c;
}

std::optional<ShareConfig> read_share_section(const config::PanelConfig& panel, Diagnostics& diags, bool* invalid) {
  return config::read_optional_section(panel.share_mqtt, panel.file, diags, "share.mqtt", share_mqtt_keys(),
                                       parse_share_config, invalid);
}

}  // namespace pb::mqtt
