// The `inputs:` section: device channels -> datarefs. Which kind an entry is follows from its
// keys: `encoder:` an encoder, `positions:` a multi-position switch, `command:` a button that
// fires an X-Plane command; otherwise `from:` + `to:` with `mode:` axis (default), momentary,
// toggle or hysteresis.
#include <algorithm>
#include <limits>

#include "config/panel_keys.hpp"
#include "config/panel_sections.hpp"

namespace pb::config {

std::optional<ChannelRef> read_channel_ref(const YAML::Node& n, const PanelConfig& cfg, Diagnostics& diags,
                                           const std::string& what) {
  auto text = to_string(n, cfg.file, diags, what);
  if (!text) return std::nullopt;
  const auto pos = pos_of(n, cfg.file);
  const auto slash = text->find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text->size()) {
    diags.error(pos, what + ": expected DEVICE/CHANNEL (e.g. quadrant/axis.Z), got '" + *text + "'");
    return std::nullopt;
  }
  ChannelRef ref{text->substr(0, slash), text->substr(slash + 1), pos};
  if (!cfg.device(ref.device)) {
    std::vector<std::string> names;
    for (const auto& d : cfg.devices) names.push_back(d.name);
    std::string msg = what + ": no device named '" + ref.device + "'" + did_you_mean(ref.device, names);
    if (!names.empty()) {
      msg += "; devices: ";
      for (std::size_t i = 0; i < names.size(); ++i) msg += (i ? ", " : "") + names[i];
    }
    diags.error(pos, msg);
    return std::nullopt;
  }
  return ref;
}

std::optional<std::string> read_dataref(const YAML::Node& n, PanelConfig& cfg, Diagnostics& diags,
                                        const std::string& what) {
  auto text = to_string(n, cfg.file, diags, what);
  if (!text) return std::nullopt;
  std::string why;
  if (!parse_dataref_name(*text, &why)) {
    diags.error(pos_of(n, cfg.file), what + ": '" + *text + "' is not a dataref name: " + why);
    return std::nullopt;
  }
  cfg.datarefs->intern(*text);
  return text;
}

namespace {

void read_axis(MapReader& r, AxisSpec& a) {
  if (auto p = r.pairs("calibrate")) {
    if (auto why = calibration_order_problem(*p, "raw values", "to reverse the direction, keep raw increasing and set invert: true")) r.error("calibrate", *why);
    else a.calibrate = *p;
  }
  if (auto v = r.boolean("invert")) a.invert = *v;
  if (auto v = r.number("deadzone")) a.deadzone = *v;
  if (auto v = r.number("deadzone_ends")) a.deadzone_ends = *v;
  if (auto v = r.number("centre")) a.centre = *v;
  // A number or a table: the key table says "custom", the two forms are read here.
  if (auto n = r.node("curve"); r.has("curve")) {
    if (n.IsSequence()) {
      if (auto p = r.pairs("curve", Need::optional, 2)) a.curve_table = *p;
    } else if (auto v = r.number("curve", Need::optional, 0.05, 20.0)) {
      a.curve = *v;
    }
  }
  if (auto v = r.number("smooth")) a.smooth = *v;
  if (auto v = r.number("min_change")) a.min_change = *v;
}

void read_encoder(MapReader& in, InputSpec& spec, const PanelConfig& cfg, Diagnostics& diags) {
  auto e = in.map("encoder");
  auto ref = [&](const char* key) -> std::optional<ChannelRef> {
    auto n = e.node(key);
    if (!n.IsDefined() || n.IsNull()) return std::nullopt;
    return read_channel_ref(n, cfg, diags, e.key_path(key));
  };
  spec.encoder.a = ref("a");
  spec.encoder.b = ref("b");
  spec.encoder.up = ref("up");
  spec.encoder.down = ref("down");
  const bool lines = e.has("a") || e.has("b");
  const bool buttons = e.has("up") || e.has("down");
  if (lines == buttons || (lines && !(e.has("a") && e.has("b"))) || (buttons && !(e.has("up") && e.has("down"))))
    diags.error(e.where(), e.path() + ": an encoder has two quadrature lines (a: and b:) or two buttons (up: and down:)");
  for (const auto* r : {&spec.encoder.a, &spec.encoder.b, &spec.encoder.up, &spec.encoder.down})
    if (*r) spec.from.push_back(**r);
  if (auto v = e.integer("transitions", Need::optional, std::numeric_limits<long long>::min(),
                          std::numeric_limits<long long>::max())) {  // 1, 2 or 4: said below
    if (*v == 1 || *v == 2 || *v == 4) spec.encoder.transitions = static_cast<int>(*v);
    else e.error("transitions", "quadrature transitions per detent are 1, 2 or 4, got " + std::to_string(*v));
  }
  if (auto v = e.number("step")) spec.encoder.step = *v;
  if (auto p = e.pairs("accel")) spec.encoder.accel = *p;
  spec.encoder.min = e.number("min");
  spec.encoder.max = e.number("max");
  if (auto v = e.boolean("wrap")) spec.encoder.wrap = *v;
  if (spec.encoder.min && spec.encoder.max && *spec.encoder.min >= *spec.encoder.max)
    e.error("max", "max must be above min");
  if (spec.encoder.wrap && !(spec.encoder.min && spec.encoder.max)) e.error("wrap", "wrap needs both min and max");
  e.finish();
}

// The entry's kind, from its keys (before its reader is made: each kind has its own table).
const KeyTable& kind_table(const YAML::Node& node, bool* bad_mode) {
  *bad_mode = false;
  if (!node.IsMap()) return axis_input_keys();
  if (node["encoder"]) return encoder_input_keys();
  if (node["positions"]) return multi_input_keys();
  if (node["command"]) return command_input_keys();
  const YAML::Node mode = node["mode"];
  const std::string m = mode && mode.IsScalar() ? mode.Scalar() : "axis";
  if (m == "momentary" || m == "toggle") return switch_input_keys();
  if (m == "hysteresis") return hysteresis_input_keys();
  *bad_mode = m != "axis" || (mode && !mode.IsNull() && !mode.IsScalar());
  return axis_input_keys();
}

const std::vector<std::string> kModes = {"axis", "momentary", "toggle", "hysteresis"};

std::optional<InputSpec> read_input(const YAML::Node& node, std::size_t index, PanelConfig& cfg, Diagnostics& diags) {
  const std::string path = "inputs[" + std::to_string(index) + "]";
  bool bad_mode = false;
  const KeyTable& table = kind_table(node, &bad_mode);
  MapReader in(node, cfg.file, diags, path, &table);
  if (!in.valid()) return std::nullopt;
  InputSpec spec;
  spec.pos = in.where();
  const auto errors = diags.error_count();
  if (bad_mode) {
    // A misspelt mode is one error: the keys of the mode meant are not reported as unknown too.
    in.choice("mode", kModes);
    return std::nullopt;
  }

  auto read_to = [&] {
    auto n = in.node("to");
    if (!n.IsDefined() || n.IsNull()) return;
    spec.to_pos = pos_of(n, cfg.file);
    if (auto d = read_dataref(n, cfg, diags, in.key_path("to"))) spec.to = *d;
  };
  auto read_from = [&] {
    auto n = in.node("from");
    if (!n.IsDefined() || n.IsNull()) return;
    if (auto r = read_channel_ref(n, cfg, diags, in.key_path("from"))) spec.from.push_back(*r);
  };

  if (&table == &encoder_input_keys()) {
    spec.kind = InputKind::encoder;
    read_encoder(in, spec, cfg, diags);
    read_to();
  } else if (&table == &multi_input_keys()) {
    spec.kind = InputKind::multi;
    auto pos = in.node("positions");
    if (!pos.IsSequence() || pos.size() < 2) {
      in.error("positions", "a multi-position switch lists two or more channels, e.g. [panel/button.1, panel/button.2]");
    } else {
      for (std::size_t i = 0; i < pos.size(); ++i)
        if (auto r = read_channel_ref(pos[i], cfg, diags, in.key_path("positions"))) spec.from.push_back(*r);
    }
    auto vals = in.node("values");
    if (vals.IsDefined() && !vals.IsNull()) {  // node() gives a null node for an absent key
      if (!vals.IsSequence() || vals.size() != pos.size()) {
        in.error("values", "give one value per position (" + std::to_string(pos.size()) + ")");
      } else {
        for (const auto& v : vals)
          if (auto x = to_number(v, cfg.file, diags, in.key_path("values"))) spec.values.push_back(*x);
      }
    } else {
      for (std::size_t i = 0; i < pos.size(); ++i) spec.values.push_back(static_cast<double>(i));
    }
    if (auto v = in.number("none")) spec.none_value = *v;
    read_to();
  } else if (&table == &command_input_keys()) {
    spec.kind = InputKind::command;
    read_from();
    spec.command_pos = in.where("command");
    auto c = in.string("command");
    if (c && c->find(' ') == std::string::npos && !c->empty()) spec.command = *c;
    else if (c) in.error("command", "an X-Plane command path has no spaces, e.g. sim/flight_controls/flaps_down");
    spec.hold_pos = in.where("hold");
    if (auto h = in.boolean("hold")) spec.hold = *h;
  } else {
    read_from();
    read_to();
    const std::string m = in.choice("mode", kModes).value_or("axis");
    if (m == "axis") {
      spec.kind = InputKind::axis;
      read_axis(in, spec.axis);
    } else {
      spec.kind = m == "momentary" ? InputKind::momentary : m == "toggle" ? InputKind::toggle : InputKind::hysteresis;
      if (auto v = in.number("on")) spec.on = *v;
      if (auto v = in.number("off")) spec.off = *v;
      if (spec.kind == InputKind::hysteresis) {
        auto p = in.node("hysteresis");
        if (!p.IsDefined() || p.IsNull()) {
          // reported as missing by node()
        } else if (p.IsSequence() && p.size() == 2) {
          auto lo = to_number(p[0], cfg.file, diags, in.key_path("hysteresis"));
          auto hi = to_number(p[1], cfg.file, diags, in.key_path("hysteresis"));
          if (lo && hi && *lo < *hi) {
            spec.hysteresis_lo = *lo;
            spec.hysteresis_hi = *hi;
          } else if (lo && hi) {
            in.error("hysteresis", "[off_below, on_above] with off_below < on_above");
          }
        } else {
          in.error("hysteresis", "expected [off_below, on_above]");
        }
      }
    }
  }
  in.finish();
  if (diags.error_count() > errors) return std::nullopt;
  return spec;
}

}  // namespace

void read_inputs(MapReader& top, PanelConfig& cfg, Diagnostics& diags) {
  auto list = top.node("inputs");
  if (!list.IsDefined() || list.IsNull()) return;
  if (!list.IsSequence()) {
    top.error("inputs", "expected a list of inputs (each starting with '- from:' or '- encoder:')");
    return;
  }
  for (std::size_t i = 0; i < list.size(); ++i)
    if (auto spec = read_input(list[i], i, cfg, diags)) cfg.inputs.push_back(std::move(*spec));
}

}  // namespace pb::config
