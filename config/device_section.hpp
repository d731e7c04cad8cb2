#pragma once
// A device's section of the panel file read into its family's typed settings (every family's
// parse_<family>_settings): the family's key table, then its reader, which reads what it knows
// into the settings and checks them (finish() reports the keys nobody read). The settings come
// back only when the reader said no error: a device is created from settings that are valid
// throughout, or not at all.
#include <optional>

#include "config/section_keys.hpp"
#include "config/yaml_reader.hpp"

namespace pb::config {

template <class Settings>
std::optional<Settings> read_section(MapReader& section, const KeyTable& keys, void (*read)(MapReader&, Settings&)) {
  section.use_table(keys);
  const auto errors = section.diags().error_count();
  Settings s;
  read(section, s);
  if (section.diags().error_count() != errors) return std::nullopt;
  return s;
}

}  // namespace pb::config
