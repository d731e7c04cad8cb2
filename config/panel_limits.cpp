#include "config/panel_limits.hpp"

#include <set>
#include <string>

namespace pb::config {

namespace {

const char* kSplit = "split the panel into two files, one systemd instance each (panelbridge@NAME)";

std::string past(std::size_t limit, const char* what) {
  return "past the limit of " + std::to_string(limit) + " " + what + " per panel";
}

void check_channels(const PanelConfig& cfg, Diagnostics& diags, std::size_t limit) {
  std::set<std::string> seen;
  auto named = [&](const ChannelRef& c) {
    if (c.device.empty() || !seen.insert(c.text()).second || seen.size() <= limit) return false;
    diags.error(c.pos, "channel " + c.text() + " is device channel number " + std::to_string(seen.size()) + " of the panel, " +
                           past(limit, "channels"), kSplit);
    return true;
  };
  for (const auto& in : cfg.inputs) {
    for (const auto& c : in.from)
      if (named(c)) return;
    for (const auto* c : {&in.encoder.a, &in.encoder.b, &in.encoder.up, &in.encoder.down})
      if (*c && named(**c)) return;
  }
  for (const auto& out : cfg.outputs)
    if (named(out.to)) return;
  for (const auto& t : cfg.text_outputs)
    if (named(t.to)) return;
}

// Where the first dataref past the limit is named: an input writing it, an output reading it,
// else the first animation (the .obj files' datarefs are interned while they are read).
SourcePos where_named(const PanelConfig& cfg, const std::string& name) {
  for (const auto& in : cfg.inputs)
    if (in.to == name) return in.to_pos;
  for (const auto& out : cfg.outputs)
    if (out.dataref == name) return out.from_pos;
  if (!cfg.animations.empty()) return cfg.animations.front().pos;
  return {cfg.file, 1, 1};
}

}  // namespace

void check_panel_limits(const PanelConfig& cfg, Diagnostics& diags, const PanelLimits& limits) {
  if (cfg.inputs.size() > limits.max_inputs) {
    const auto& in = cfg.inputs[limits.max_inputs];
    diags.error(in.pos, "inputs: this is input " + std::to_string(limits.max_inputs + 1) + " of " +
                            std::to_string(cfg.inputs.size()) + ", " + past(limits.max_inputs, "inputs"), kSplit);
  }
  const std::size_t outputs = cfg.outputs.size() + cfg.text_outputs.size();
  if (outputs > limits.max_outputs) {
    const auto& pos = limits.max_outputs < cfg.outputs.size() ? cfg.outputs[limits.max_outputs].pos
                                                              : cfg.text_outputs[limits.max_outputs - cfg.outputs.size()].pos;
    diags.error(pos, "outputs: this is output " + std::to_string(limits.max_outputs + 1) + " of " +
                         std::to_string(outputs) + " (text outputs included), " + past(limits.max_outputs, "outputs"),
                kSplit);
  }
  check_channels(cfg, diags, limits.max_channels);
  if (cfg.datarefs && cfg.datarefs->size() > limits.max_datarefs) {
    const auto& name = cfg.datarefs->name(static_cast<DatarefId>(limits.max_datarefs));
    diags.error(where_named(cfg, name),
                "dataref " + name + " is the panel's dataref number " + std::to_string(limits.max_datarefs + 1) +
                    " (of " + std::to_string(cfg.datarefs->size()) + ", those of its .obj files included), " +
                    past(limits.max_datarefs, "datarefs"),
                kSplit);
  }
}

}  // namespace pb::config
