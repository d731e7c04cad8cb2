#pragma once
// Reading YAML with a declared schema: every value is read through a MapReader that knows the
// keys of its section (its KeyTable, config/section_keys.hpp), converts with the table's range
// checks, and reports each problem once, at the FILE:LINE:COL of the offending node, with what
// would be valid. Keys the table lacks are errors that suggest the closest known key. Drivers
// read their own device settings with it.
//
// A MapReader without a table (tests, ad-hoc sections) knows the keys its code reads or
// allow()s; every section of the panel file is read with one.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/section_keys.hpp"
#include "diag/diagnostic.hpp"

namespace pb::config {

SourcePos pos_of(const YAML::Node& node, const std::string& file);

// The candidate with the smallest edit distance to `word`, if it is close enough to be a
// plausible typo (distance <= max(2, |word|/3)); empty otherwise.
std::string closest(std::string_view word, const std::vector<std::string>& candidates);
// " (did you mean 'x'?)" or "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

enum class Need { optional, required };

class MapReader {
 public:
  // `path` names the section in messages, e.g. "devices.quadrant". The empty path is the
  // document's top level: its keys are named bare ("panel: ...", "inputs: ...") and the level
  // itself "panel file". Keys given twice are reported here (yaml-cpp keeps the first silently).
  MapReader(YAML::Node node, std::string file, Diagnostics& diags, std::string path,
            const KeyTable* table = nullptr);
  // A sub-section of this one (same file and diagnostics) read through `table`.
  MapReader child(YAML::Node node, std::string path, const KeyTable* table) const;

  bool valid() const { return valid_; }  // false if the node is not a mapping (reported)
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  Diagnostics& diags() { return *diags_; }
  SourcePos where() const;
  SourcePos where(std::string_view key) const;  // of the key's value, else of the section
  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  const KeyTable* table() const { return table_; }
  // Reads the section through `table` from now on (a family's parse function calls it first,
  // so its readers are table-driven however the section's reader was made).
  void use_table(const KeyTable& table) { table_ = &table; }
  // The key's entry in the table (nullptr without a table). Asking for a key the table does
  // not declare is a bug in the reader: std::logic_error.
  const KeySpec* spec(std::string_view key) const;

  bool has(std::string_view key) const;
  // Marks the key known, returns its node (a null node if absent). Need::required, or the
  // table's `required`, reports a missing key.
  YAML::Node node(std::string_view key, Need need = Need::optional);
  // Declare keys that are valid here without reading them (read later through node()).
  void allow(std::initializer_list<std::string_view> keys);

  // Ranges, choices and minimum points come from the table unless given here (a range that
  // depends on another key: the CAN id's 11 or 29 bits).
  std::optional<double> number(std::string_view key, Need need = Need::optional,
                               std::optional<double> min = {}, std::optional<double> max = {});
  std::optional<long long> integer(std::string_view key, Need need = Need::optional,
                                   std::optional<long long> min = {}, std::optional<long long> max = {});
  std::optional<std::string> string(std::string_view key, Need need = Need::optional);
  std::optional<bool> boolean(std::string_view key, Need need = Need::optional);
  std::optional<std::string> choice(std::string_view key, const std::vector<std::string>& options,
                                    Need need = Need::optional);
  std::optional<std::string> choice(std::string_view key, Need need = Need::optional);
  // [[x, y], ...] with at least `min_points` pairs (0: the table's, else 1).
  std::optional<std::vector<std::pair<double, double>>> pairs(std::string_view key, Need need = Need::optional,
                                                              std::size_t min_points = 0);
  // An id that tools print in hex (lsusb's 2341:8037, i2cdetect's 40, candump's 123): 0x2341,
  // or a text "2341" (quoted, or with hex letters: 23a1) read as hex, as the tool prints it.
  // A bare decimal number from 10 up is an error that shows the hex form to write (YAML reads
  // `vid: 2341` as decimal 2341 = 0x0925); 0..9 are the same either way. `tool` says where
  // the user saw it ("as lsusb prints them").
  std::optional<unsigned long long> hex_id(std::string_view key, std::string_view tool, Need need = Need::optional,
                                           std::optional<unsigned long long> max = {});
  // The sub-section `key` (table: its KeySpec::sub).
  MapReader map(std::string_view key, Need need = Need::optional);

  // Reports every key of the section that was neither read nor allowed.
  void finish();

  void error(std::string_view key, const std::string& message);
  void warning(std::string_view key, const std::string& message);
  void error_at(const YAML::Node& node, const std::string& message);

 private:
  YAML::Node lookup(std::string_view key) const;
  std::string label() const { return path_.empty() ? "panel file" : path_; }
  std::vector<std::string> known_keys() const;
  YAML::Node node_;
  std::string file_;
  Diagnostics* diags_;
  std::string path_;
  bool valid_ = false;
  const KeyTable* table_ = nullptr;
  std::set<std::string, std::less<>> known_;
};

// Called with every key a table-driven reader reads and finds present (the key-coverage test:
// every key of every table is read from some valid panel). nullptr: none (the default).
using KeyObserver = void (*)(const KeyTable& table, std::string_view key);
void set_key_observer(KeyObserver observer);

// Reports each key of a mapping that repeats an earlier one ("PATH: duplicate key 'k' ...").
// MapReader does it for its section; sections read by iterating (devices, animations, a sim
// device's channels) call it themselves. Returns false if there was a duplicate.
bool check_unique_keys(const YAML::Node& map, const std::string& file, Diagnostics& d, const std::string& path);

// Scalar conversions that report at the node. Used by MapReader and for list items.
std::optional<double> to_number(const YAML::Node& n, const std::string& file, Diagnostics& d,
                                const std::string& what);
std::optional<std::string> to_string(const YAML::Node& n, const std::string& file, Diagnostics& d,
                                     const std::string& what);

// A section the panel may leave out (`sim: xplane:`, `share: mqtt:`), read by a link's own
// `parse(MapReader&) -> std::optional<Config>`: nullopt without the section; with it, nullopt
// and *invalid when it has any error (each reported into diags).
template <class Parse>
auto read_optional_section(const std::optional<YAML::Node>& node, const std::string& file, Diagnostics& diags,
                           const std::string& path, const KeyTable& keys, Parse parse, bool* invalid)
    -> decltype(parse(std::declval<MapReader&>())) {
  *invalid = false;
  if (!node) return std::nullopt;
  const auto errors = diags.error_count();
  MapReader reader(*node, file, diags, path, &keys);
  auto cfg = parse(reader);
  if (!cfg || diags.error_count() > errors) {
    *invalid = true;
    return std::nullopt;
  }
  return cfg;
}

}  // namespace pb::config
