#pragma once
// For driver-settings tests: a device's YAML entry (as it stands under `devices.NAME:` of
// panel.yaml) read by a family's parse function, with every message the reader produced.
#include <optional>
#include <string>

#include "config/yaml_reader.hpp"

namespace pb::test {

template <class Settings>
struct ParsedSettings {
  std::optional<Settings> settings;
  std::string messages;  // Diagnostics::format(): "panel.yaml:LINE:COL: error: ..." lines
};

// parse_settings(yaml, "devices.pi", gpio::parse_gpio_settings)
template <class Parse>
auto parse_settings(const std::string& yaml, const std::string& path, Parse parse) {
  Diagnostics d;
  config::MapReader r(YAML::Load(yaml), "panel.yaml", d, path);
  r.allow({"driver"});  // what the registry reads before the family
  ParsedSettings<typename decltype(parse(r))::value_type> p;
  p.settings = parse(r);
  p.messages = d.format();
  return p;
}

template <class Settings>
bool has_message(const ParsedSettings<Settings>& p, const std::string& text) {
  return p.messages.find(text) != std::string::npos;
}

}  // namespace pb::test
