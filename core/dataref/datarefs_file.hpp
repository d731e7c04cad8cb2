#pragma once
// X-Plane's DataRefs.txt (Resources/plugins/DataRefs.txt of an install): every dataref the sim
// itself publishes, one per line after a version line ("2 1208 Tue Nov 14 ..."):
//
//   sim/cockpit2/engine/actuators/throttle_ratio<TAB>float[16]<TAB>y<TAB>ratio<TAB>Throttle ...
//
// name, type (int, float, double, byte, or an array of one: float[16], byte[260]), writable
// (y or n), units, description. Tabs separate the fields; real files also have runs of spaces
// and lines with no units or description, and plugins' datarefs are not in it. Parsed from text
// (core reads no files).
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "diag/diagnostic.hpp"

namespace pb {

struct DatarefInfo {
  std::string name;
  std::string type;       // as written: "float[16]"
  int array_size = 0;     // 16 for float[16]; 0: not an array
  bool writable = false;
  std::string units;
  int line = 0;           // in the file
};

class DatarefsFile {
 public:
  // Lines that are not a dataref (no type, a writable field not y/n) become warnings at
  // FILE:LINE; nullopt (an error) when the text has no dataref at all.
  static std::optional<DatarefsFile> parse(std::string_view text, const std::string& file, Diagnostics& diags);

  const DatarefInfo* find(std::string_view name) const;
  const std::vector<DatarefInfo>& all() const { return entries_; }
  const std::vector<std::string>& names() const { return names_; }
  const std::string& version() const { return version_; }  // the first line, e.g. "2 1208 Tue Nov 14 ..."

 private:
  std::vector<DatarefInfo> entries_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::size_t> index_;
  std::string version_;
};

}  // namespace pb
