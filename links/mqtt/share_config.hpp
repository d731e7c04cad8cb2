#pragma once
// The `share: { mqtt: {...} }` section of a panel file: the datarefs this panel shares with the
// cockpit's other panels through an MQTT broker, typed and validated before anything connects.
//
//   share:
//     mqtt:
//       broker: "127.0.0.1:1883"       # HOST:PORT, mqtt://HOST[:PORT] (1883), mqtts://HOST[:PORT] (8883)
//       publish: [cockpit/lamp_test, cockpit/dimmer]    # local datarefs this panel gives the others
//       subscribe: [cockpit/lamp_test, cockpit/dimmer]  # datarefs it takes from them
//       stale_after: 1                 # optional; absent: no timeout
//
// Both lists take patterns (share_pattern.hpp); the daemon resolves them against the panel's own
// datarefs and hands the link concrete names. A name on both lists is published by the panel
// whose input writes it and taken by the others, so every panel of a cockpit may carry the same
// section.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pb {
class Diagnostics;
}
namespace pb::config {
class MapReader;
struct KeyTable;
struct PanelConfig;
}  // namespace pb::config

namespace pb::mqtt {

struct BrokerAddress {
  std::string host;  // a name or an address (IPv6 without its brackets)
  std::uint16_t port = 1883;
  bool tls = false;  // mqtts://
  // "127.0.0.1:1883", "[::1]:1883", "mqtts://broker.lan:8883": for messages.
  std::string text() const;
  bool operator==(const BrokerAddress&) const = default;
};

// HOST:PORT, mqtt://HOST[:PORT] (default port 1883) or mqtts://HOST[:PORT] (8883); nullopt with
// *why (what would be valid) otherwise.
std::optional<BrokerAddress> parse_broker(std::string_view text, std::string* why = nullptr);

struct ShareConfig {
  BrokerAddress broker;
  std::vector<std::string> publish;    // names or patterns: the datarefs this panel gives
  std::vector<std::string> subscribe;  // names or patterns: the datarefs it takes
  // Seconds a taken value may go unconfirmed before it is stale; publishers then re-send every
  // given value at least every stale_after/3. nullopt: values never time out.
  std::optional<double> stale_after;
  std::string prefix = "panelbridge";  // the topics' first level(s)
  std::string client_id;               // "": panelbridge-PANEL
  std::string username;                // "": none
  std::string password_file;           // "": none; else resolved against the panel file's folder
  std::string ca_file;                 // mqtts: the CA that signed the broker's certificate ("": the system's)
  double min_period = 0.05;            // seconds between two publishes of one dataref
  int keepalive = 5;                   // seconds; the broker declares us dead after 1.5x that in silence
  // Not a panel of the cockpit but someone watching it (`monitor --share`, beside the running
  // service): no Last Will, no retained status, no gives list, nothing published but the
  // non-retained "online" the link waits for to know the retained messages have all arrived.
  bool observe_only = false;
  // A reload keeps the running link when its settings are unchanged.
  bool operator==(const ShareConfig&) const = default;
};

// The keys of `share: { mqtt: {...} }` (config/section_keys.hpp). Its id is "share_mqtt": the
// table of `share:` itself belongs with the panel file's (config/panel_keys.cpp, as sim_keys()
// names "xplane"), since config/ does not include links/.
const config::KeyTable& share_mqtt_keys();

// Reads the inner map of `share: { mqtt: ... }` (with share_mqtt_keys()). Every problem is
// reported to the reader's diagnostics at its FILE:LINE:COL with what would be valid; unknown
// keys are rejected. The password file's mode is checked here when the file exists (an absent
// file, or ca_file, is a warning: it may live only on the panel's own machine; the link refuses
// to start without it). nullopt if anything was wrong.
std::optional<ShareConfig> parse_share_config(config::MapReader& section);

// Reads `share: { mqtt: {...} }` of a loaded panel, if it has one (errors into diags, *invalid
// set when there were any): nullopt without the section or when it is invalid.
std::optional<ShareConfig> read_share_section(const config::PanelConfig& panel, Diagnostics& diags, bool* invalid);

// nullopt if `path` is a password file the link may read (mode 0600 or stricter); else why not
// with the command that fixes it. Also used by the link at start.
std::optional<std::string> check_password_file_mode(const std::string& path);

}  // namespace pb::mqtt
