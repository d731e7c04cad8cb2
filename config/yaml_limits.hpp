#pragma once
// The panel file's YAML against the nesting and alias-expansion limits (config/limits.hpp),
// checked on yaml-cpp's event stream before any reader walks the tree: the check is linear in
// the file whatever its aliases expand to (yaml-cpp shares an anchor's nodes, the readers do
// not), so a "billion laughs" file is refused at the alias that pushes it past the limit.
#include <cstddef>
#include <string>

#include "config/limits.hpp"
#include "core/diag/diagnostic.hpp"

namespace pb::config {

struct YamlLimits {
  int max_depth = kMaxYamlDepth;
  std::size_t max_nodes = kMaxYamlNodes;  // counted with every alias expanded
};

// False, with an error at the node past a limit, when the first document of `text` exceeds
// `limits`. True for text within them, and for text yaml-cpp cannot parse (YAML::Load reports
// that, better placed).
bool check_yaml_limits(const std::string& text, const std::string& file, Diagnostics& diags,
                       const YamlLimits& limits = {});

}  // namespace pb::config
