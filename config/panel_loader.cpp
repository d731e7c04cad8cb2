// load_panel: the top level of the panel file. Sections are read by their own files
// (inputs_reader.cpp, animations_reader.cpp, outputs_reader.cpp); this file reads the frame
// (panel, devices, sim) and the cross-section checks (one writer per dataref, one output per
// channel).
#include <map>

#include "config/panel_config.hpp"
#include "config/panel_keys.hpp"
#include "config/panel_limits.hpp"
#include "config/panel_sections.hpp"
#include "config/text_file.hpp"
#include "config/yaml_limits.hpp"
#include "config/yaml_reader.hpp"
#include "config/yaml_syntax.hpp"

namespace pb::config {

const char* to_string(InputKind k) {
  switch (k) {
    case InputKind::axis: return "axis";
    case InputKind::momentary: return "momentary";
    case InputKind::toggle: return "toggle";
    case InputKind::multi: return "multi-position";
    case InputKind::hysteresis: return "hysteresis";
    case InputKind::encoder: return "encoder";
    case InputKind::command: return "command";
  }
  return "?";
}

const char* to_string(OutputSource s) {
  switch (s) {
    case OutputSource::rotation: return "rotation";
    case OutputSource::translation: return "translation";
    case OutputSource::visible: return "visible";
    case OutputSource::dataref: return "dataref";
  }
  return "?";
}

const DeviceSpec* PanelConfig::device(std::string_view name) const {
  for (const auto& d : devices)
    if (d.name == name) return &d;
  return nullptr;
}

const AnimationSpec* PanelConfig::animation(std::string_view name) const {
  for (const auto& a : animations)
    if (a.name == name) return &a;
  return nullptr;
}

std::string pos_text(const SourcePos& p) {
  return p.file + ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
}

namespace {

bool valid_panel_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
  return true;
}

void read_devices(MapReader& top, PanelConfig& cfg, Diagnostics& diags) {
  auto node = top.node("devices");
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    diags.error(pos_of(node, cfg.file), "devices: expected a mapping of device name: { driver: ..., ... }");
    return;
  }
  check_unique_keys(node, cfg.file, diags, "devices");
  for (const auto& kv : node) {
    DeviceSpec d;
    d.name = kv.first.Scalar();
    d.pos = pos_of(kv.first, cfg.file);
    d.settings = kv.second;
    if (d.name.empty() || d.name.find('/') != std::string::npos) {
      diags.error(d.pos, "devices: a device name is not empty and has no '/', got '" + d.name + "'");
      continue;
    }
    if (!kv.second.IsMap() || !kv.second["driver"].IsDefined()) {
      diags.error(pos_of(kv.second, cfg.file),
                  "devices." + d.name + ": missing required key 'driver' (e.g. driver: sim)");
      // Kept (the load fails anyway) so that inputs naming the device are not errors too.
      cfg.devices.push_back(std::move(d));
      continue;
    }
    d.driver = kv.second["driver"].IsScalar() ? kv.second["driver"].Scalar() : "";
    cfg.devices.push_back(std::move(d));
  }
}

void read_sim(MapReader& top, PanelConfig& cfg) {
  auto sim = top.map("sim");
  if (!sim.valid()) return;
  auto x = sim.node("xplane");
  if (x.IsDefined() && !x.IsNull()) cfg.xplane = x;
  sim.finish();
}

void read_share(MapReader& top, PanelConfig& cfg) {
  auto share = top.map("share");
  if (!share.valid()) return;
  auto m = share.node("mqtt");
  if (m.IsDefined() && !m.IsNull()) cfg.share_mqtt = m;
  share.finish();
}

// One writer per dataref (the bus rule), checked where every writer is known.
void check_writers(const PanelConfig& cfg, Diagnostics& diags) {
  std::map<std::string, const InputSpec*> writers;
  for (const auto& in : cfg.inputs) {
    if (in.to.empty()) continue;
    auto [it, fresh] = writers.emplace(in.to, &in);
    if (!fresh)
      diags.error(in.to_pos, "dataref " + in.to + " is written by two inputs: this one and the one at " +
                                 pos_text(it->second->to_pos) + "; a dataref has one writer");
  }
}

void check_output_channels(const PanelConfig& cfg, Diagnostics& diags) {
  std::map<std::string, const OutputSpec*> users;
  for (const auto& out : cfg.outputs) {
    auto [it, fresh] = users.emplace(out.to.text(), &out);
    if (!fresh)
      diags.error(out.to.pos, "channel " + out.to.text() + " is driven by two outputs: this one and the one at " +
                                  pos_text(it->second->to.pos) + "; a channel has one output");
  }
}

}  // namespace

std::optional<PanelConfig> load_panel_text(const std::string& text, const std::string& file, Diagnostics& diags,
                                           PanelConfig* partial) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    diags.add(explain_yaml_error(text, file, e.mark.line, e.mark.column, e.msg));
    return std::nullopt;
  }
  if (!check_yaml_limits(text, file, diags)) return std::nullopt;
  // yaml-cpp lets a quoted text run to the end of the file; nobody means that.
  if (auto d = unclosed_quote(text, file)) {
    diags.add(std::move(*d));
    return std::nullopt;
  }
  PanelConfig cfg;
  cfg.file = file;
  cfg.datarefs = std::make_shared<DatarefTable>();
  const auto errors_before = diags.error_count();
  if (root.IsNull()) {
    diags.error({file, 0, 0}, "the panel file has no YAML in it (only comments or blank lines)",
                "a panel file has at least panel: NAME and devices:, see config/examples/demo.yaml");
    return std::nullopt;
  }
  if (!root.IsMap()) {
    // Every top-level key, from the table (so a key added there is listed here too), and what
    // the file is instead: a JSON array or a YAML list is the usual slip.
    std::string keys;
    for (const auto& k : panel_keys().keys) keys += (keys.empty() ? "" : ", ") + std::string(k.name);
    const std::string got = root.IsSequence() ? "this file is a list (it starts with '-' or '['), not a mapping"
                                              : "this file is a single value ('" + root.Scalar() + "'), not a mapping";
    diags.error(pos_of(root, file), got + "; a panel file is a mapping with the keys " + keys,
                "start with panel: NAME and devices: at the left margin, see config/examples/demo.yaml");
    return std::nullopt;
  }
  MapReader top(root, file, diags, "", &panel_keys());
  if (auto name = top.string("panel")) {
    if (valid_panel_name(*name)) cfg.panel = *name;
    else top.error("panel", "'" + *name + "' is not a valid panel name: use letters, digits, '-' and '_' (it names the systemd instance)");
  }
  if (auto v = top.number("stop_within")) cfg.stop_within = *v;
  read_devices(top, cfg, diags);
  read_sim(top, cfg);
  read_animations(top, cfg, text, diags);
  read_aircraft(top, cfg, text, diags);
  read_inputs(top, cfg, diags);
  read_outputs(top, cfg, diags);
  read_share(top, cfg);
  read_web(top, cfg);
  top.finish();
  check_writers(cfg, diags);
  check_output_channels(cfg, diags);
  check_panel_limits(cfg, diags);
  if (diags.error_count() > errors_before) {
    if (partial) *partial = std::move(cfg);
    return std::nullopt;
  }
  return cfg;
}

std::optional<PanelConfig> load_panel(const std::string& path, Diagnostics& diags, PanelConfig* partial) {
  std::string why;
  auto text = read_text_file(path, {.what = "panel file", .max_bytes = kMaxPanelFileBytes}, &why);
  if (!text) {
    diags.error({path, 0, 0}, why);
    return std::nullopt;
  }
  return load_panel_text(*text, path, diags, partial);
}

}  // namespace pb::config
