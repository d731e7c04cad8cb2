#pragma once
// The readers of the panel file's sections (internal to config/).
#include "config/panel_config.hpp"
#include "config/yaml_reader.hpp"

namespace pb::config {

void read_inputs(MapReader& top, PanelConfig& cfg, Diagnostics& diags);
// yaml_text: the file's text, to place OBJ8 diagnostics of `anim:` snippets.
void read_animations(MapReader& top, PanelConfig& cfg, const std::string& yaml_text, Diagnostics& diags);
// `aircraft:` (after animations:, whose names its entries replace).
void read_aircraft(MapReader& top, PanelConfig& cfg, const std::string& yaml_text, Diagnostics& diags);
void read_outputs(MapReader& top, PanelConfig& cfg, Diagnostics& diags);
void read_web(MapReader& top, PanelConfig& cfg);  // web_reader.cpp
// An `outputs:` entry with `format:` (text_outputs_reader.cpp).
std::optional<TextOutputSpec> read_text_output(const YAML::Node& node, std::size_t index, PanelConfig& cfg,
                                               Diagnostics& diags);

// "device/channel" with the device resolved against cfg.devices.
std::optional<ChannelRef> read_channel_ref(const YAML::Node& n, const PanelConfig& cfg, Diagnostics& diags,
                                           const std::string& what);
// A dataref name, validated (R5 syntax: name or name[i]) and interned.
std::optional<std::string> read_dataref(const YAML::Node& n, PanelConfig& cfg, Diagnostics& diags,
                                        const std::string& what);
std::string pos_text(const SourcePos& p);
// A calibration table whose first numbers do not increase: which point breaks the order, the
// table turned round when it was written from the far end, and `reverse_hint` (how to reverse
// a direction there: an input's invert: true, an output's falling device values). nullopt when
// the order is right (calibration_order.cpp).
std::optional<std::string> calibration_order_problem(const Points& p, std::string_view what,
                                                      std::string_view reverse_hint);

}  // namespace pb::config
