#pragma once
// The `sim: { xplane: {...} }` section of a panel file, typed and validated before anything opens.
#include <cstdint>
#include <optional>
#include <string>

#include "links/xplane/web/web_api_config.hpp"

namespace pb {
class Diagnostics;
}
namespace pb::config {
class MapReader;
struct KeyTable;
struct PanelConfig;
}

namespace pb::xplane {

struct XPlaneConfig {
  // "auto": find the master X-Plane by its BECN beacon; else an IPv4 address or a host name.
  std::string host = "auto";
  std::uint16_t port = 49000;          // X-Plane's receive port (ignored with host: auto: the beacon says)
  double rate_hz = 30;                 // default RREF rate for a subscription that names none
  double stale_after = 2;              // seconds without RREF data before the link is stale
  double resubscribe_max = 30;         // cap of the resubscribe backoff while stale, seconds
  double dref_min_period = 0.05;       // seconds between two DREFs of one dataref
  std::uint16_t local_port = 0;        // our UDP port; 0 = any free port
  // Test-only: where beacons are listened for. X-Plane always uses 239.255.1.1:49707.
  std::string beacon_group = "239.255.1.1";
  std::uint16_t beacon_port = 49707;
  // A beacon gap longer than this means the sim instance was restarted, seconds.
  double beacon_silence = 3;
  // X-Plane's DataRefs.txt (Resources/plugins/ of the install), relative to the panel file:
  // `check` validates the panel's datarefs against it. The link does not read it.
  std::string datarefs;
  // `web: { url: ... }`: X-Plane's local Web API as the link's second transport (held
  // commands, text datarefs, the aircraft's ICAO); off without it.
  std::optional<web::WebApiConfig> web;

  bool auto_discover() const { return host == "auto"; }
  // A reload keeps the running link when its settings are unchanged.
  bool operator==(const XPlaneConfig&) const = default;
};

// The keys of `sim: { xplane: {...} }` (config/section_keys.hpp).
const config::KeyTable& xplane_keys();

// Reads the inner map of `sim: { xplane: ... }` (with xplane_keys()). Every problem is reported to the reader's
// diagnostics at its FILE:LINE:COL with what would be valid; unknown keys are rejected. nullopt
// if anything was wrong.
std::optional<XPlaneConfig> parse_xplane_config(config::MapReader& section);

// Reads `sim: { xplane: {...} }` of a loaded panel, if it has one (errors into diags, *invalid
// set when there were any): nullopt without the section or when it is invalid.
std::optional<XPlaneConfig> read_xplane_section(const config::PanelConfig& panel, Diagnostics& diags, bool* invalid);

// nullopt if `host` is "auto", a dotted IPv4 address or a plausible host name (RFC 1123 labels);
// else why not.
std::optional<std::string> check_host(const std::string& host);

}  // namespace pb::xplane
