#pragma once
// The per-panel counts of config/limits.hpp (inputs, outputs, device channels, datarefs),
// checked once the panel file is read: an error at the first element past a limit.
#include <cstddef>

#include "config/limits.hpp"
#include "config/panel_config.hpp"

namespace pb::config {

struct PanelLimits {
  std::size_t max_inputs = kMaxInputs;
  std::size_t max_outputs = kMaxOutputs;
  std::size_t max_channels = kMaxChannels;
  std::size_t max_datarefs = kMaxDatarefs;
};

void check_panel_limits(const PanelConfig& cfg, Diagnostics& diags, const PanelLimits& limits = {});

}  // namespace pb::config
