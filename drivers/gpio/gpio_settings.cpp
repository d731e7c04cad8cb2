#include "drivers/gpio/gpio_settings.hpp"

#include <algorithm>
#include <map>

#include "config/device_section.hpp"
#include "config/reconnect_setting.hpp"
#include "config/yaml_reader.hpp"

namespace pb::gpio {

namespace {

using config::KeyType;

constexpr std::string_view kLine = R"j({"$ref": "#/definitions/gpio_line"})j";
constexpr std::string_view kDuration = R"j({"$ref": "#/definitions/duration"})j";
const config::KeySpec kLineKey{.name = "line", .type = KeyType::custom,
                               .doc = "a line offset (17) or the chip's line name (GPIO17)", .required = true,
                               .schema = kLine};
const config::KeySpec kBiasKey{.name = "bias", .type = KeyType::choice,
                               .doc = "the line's pull resistor; as-is: leave it as it is",
                               .options = {"as-is", "disable", "pull-up", "pull-down"}, .default_text = "as-is"};
const config::KeySpec kDebounceKey{.name = "debounce", .type = KeyType::custom,
                                   .doc = "how long a change must hold: 5ms, 250us, 0.02s, or 0 (the device's debounce)",
                                   .schema = kDuration};

const config::KeyTable& input_keys() {
  static const config::KeyTable t{
      .id = "gpio_input",
      .doc = "an input line: CHANNEL: 17, or CHANNEL: { line, bias, active_low, debounce }",
      .keys = {kLineKey, kBiasKey,
               {.name = "active_low", .type = KeyType::boolean, .doc = "reads 1 when the line is low (a switch to ground)",
                .default_text = "false"},
               kDebounceKey},
      .short_form = kLine};
  return t;
}

const config::KeyTable& matrix_keys() {
  static const config::KeyTable t{
      .id = "gpio_matrix",
      .doc = "a key matrix: rows driven in turn, columns read; channels NAME.ROW.COLUMN",
      .keys = {
          {.name = "rows", .type = KeyType::custom, .doc = "the row lines, driven one at a time", .required = true,
           .schema = R"j({"type": "array", "items": {"$ref": "#/definitions/gpio_line"}, "minItems": 1})j"},
          {.name = "columns", .type = KeyType::custom, .doc = "the column lines, read", .required = true,
           .schema = R"j({"type": "array", "items": {"$ref": "#/definitions/gpio_line"}, "minItems": 1})j"},
          {.name = "scan_hz", .type = KeyType::number, .doc = "full scans per second", .min = 1.0, .max = 2000.0,
           .default_text = "100"},
          {.name = "active_low", .type = KeyType::boolean, .doc = "a pressed key pulls its column low",
           .default_text = "true"},
          {.name = "bias", .type = KeyType::choice, .doc = "the columns' pull resistor",
           .options = {"as-is", "disable", "pull-up", "pull-down"}, .default_text = "pull-up (pull-down if not active_low)"},
          kDebounceKey,
          {.name = "idle_rows", .type = KeyType::choice,
           .doc = "rows not being scanned: released (high impedance) or driven inactive",
           .options = {"released", "driven"}, .default_text = "released"},
      }};
  return t;
}

const config::KeyTable& output_keys() {
  static const config::KeyTable t{
      .id = "gpio_output",
      .doc = "an output line (a lamp): CHANNEL: 24, or CHANNEL: { line, active_low, open_drain }; on at >= 0.5",
      .keys = {kLineKey,
               {.name = "active_low", .type = KeyType::boolean, .doc = "on drives the line low",
                .default_text = "false"},
               {.name = "open_drain", .type = KeyType::boolean, .doc = "drive low only; off leaves the line floating",
                .default_text = "false"}},
      .short_form = kLine};
  return t;
}

Bias bias_of(const std::string& s) {
  if (s == "disable") return Bias::disable;
  if (s == "pull-up") return Bias::pull_up;
  if (s == "pull-down") return Bias::pull_down;
  return Bias::as_is;
}

// Where each channel name and line text was first given, for "already used by" messages.
struct Uses {
  std::map<std::string, std::string> channels;  // name -> "inputs.gear"
  std::map<std::string, std::string> lines;     // line text -> "inputs.gear"
};

std::optional<std::chrono::microseconds> read_duration(config::MapReader& r, std::string_view key) {
  auto text = r.string(key);
  if (!text) return std::nullopt;
  std::string why;
  auto d = parse_duration(*text, why);
  if (!d) r.error(key, why);
  return d;
}

bool check_channel_name(config::MapReader& device, const YAML::Node& key_node, const std::string& name, const std::string& where,
                        Uses& uses) {
  const auto bad = name.empty() || name.find('/') != std::string::npos ||
                   std::any_of(name.begin(), name.end(), [](char c) { return c == ' ' || c == '\t'; });
  if (bad) {
    device.error_at(key_node, device.key_path(where) + ": a channel name is not empty and has no '/' or spaces, got '" + name + "'");
    return false;
  }
  auto [it, fresh] = uses.channels.emplace(name, where);
  if (!fresh) {
    device.error_at(key_node, device.key_path(where) + ": channel '" + name + "' is already declared by " + device.key_path(it->second));
    return false;
  }
  return true;
}

void note_line(config::MapReader& device, const YAML::Node& at, const LineRef& line, const std::string& where, Uses& uses) {
  auto [it, fresh] = uses.lines.emplace(line.text(), where);
  if (!fresh)
    device.error_at(at, device.key_path(where) + ": line " + line.text() + " is already used by " + device.key_path(it->second) +
                            "; a line serves one channel");
}

std::optional<LineRef> line_from(config::MapReader& device, const YAML::Node& n, const std::string& what) {
  auto text = config::to_string(n, device.file(), device.diags(), what);
  if (!text) return std::nullopt;
  std::string why;
  auto ref = parse_line_ref(*text, why);
  if (!ref) device.error_at(n, what + ": " + why);
  return ref;
}

// `channel: { line: 17, ... }` or the short form `channel: 17`. Returns the line node's
// reader-free parts; `extra` reads the section's own keys.
template <typename Extra>
std::optional<LineRef> read_line_entry(config::MapReader& device, const YAML::Node& value, const std::string& path,
                                       const config::KeyTable& table, Extra extra) {
  if (value.IsScalar()) return line_from(device, value, device.key_path(path));
  config::MapReader r(value, device.file(), device.diags(), device.key_path(path), &table);
  if (!r.valid()) return std::nullopt;
  std::optional<LineRef> ref;
  auto n = r.node("line");
  if (n.IsDefined() && !n.IsNull()) ref = line_from(device, n, r.key_path("line"));
  extra(r);
  r.finish();
  return ref;
}

void read_inputs(config::MapReader& device, GpioSettings& s, Uses& uses) {
  auto map = device.node("inputs");
  if (!map.IsMap()) {
    device.error("inputs", "expected a mapping of channel: { line: 17, bias: pull-up, active_low: true, debounce: 5ms }");
    return;
  }
  config::check_unique_keys(map, device.file(), device.diags(), device.key_path("inputs"));
  for (const auto& kv : map) {
    InputSettings in;
    in.channel = kv.first.Scalar();
    in.debounce = s.debounce;
    const std::string where = "inputs." + in.channel;
    auto ref = read_line_entry(device, kv.second, where, input_keys(), [&](config::MapReader& r) {
      if (auto v = r.choice("bias")) in.bias = bias_of(*v);
      if (auto v = r.boolean("active_low")) in.active_low = *v;
      if (auto v = read_duration(r, "debounce")) in.debounce = *v;
    });
    if (!check_channel_name(device, kv.first, in.channel, where, uses) || !ref) continue;
    in.line = *ref;
    note_line(device, kv.second, in.line, where, uses);
    s.inputs.push_back(std::move(in));
  }
}

std::vector<LineRef> read_line_list(config::MapReader& device, config::MapReader& r, std::string_view key, const std::string& where,
                                    Uses& uses) {
  std::vector<LineRef> out;
  auto list = r.node(key);
  if (!list.IsDefined() || list.IsNull()) return out;
  if (!list.IsSequence() || list.size() == 0) {
    r.error(key, "expected a list of lines, e.g. [5, 6, 7]");
    return out;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string item = r.key_path(key) + "[" + std::to_string(i) + "]";
    if (auto ref = line_from(device, list[i], item)) {
      note_line(device, list[i], *ref, where, uses);
      out.push_back(*ref);
    }
  }
  return out;
}

void read_matrices(config::MapReader& device, GpioSettings& s, Uses& uses) {
  auto map = device.node("matrix");
  if (!map.IsMap()) {
    device.error("matrix", "expected a mapping of name: { rows: [5, 6], columns: [12, 13], scan_hz: 100, active_low: true }");
    return;
  }
  config::check_unique_keys(map, device.file(), device.diags(), device.key_path("matrix"));
  for (const auto& kv : map) {
    MatrixSettings m;
    m.name = kv.first.Scalar();
    m.debounce = s.debounce;
    const std::string where = "matrix." + m.name;
    config::MapReader r(kv.second, device.file(), device.diags(), device.key_path(where), &matrix_keys());
    if (!r.valid()) continue;
    const auto errors = device.diags().error_count();
    m.rows = read_line_list(device, r, "rows", where, uses);
    m.columns = read_line_list(device, r, "columns", where, uses);
    if (auto v = r.number("scan_hz")) m.scan_hz = *v;
    if (auto v = r.boolean("active_low")) m.active_low = *v;
    m.bias = m.active_low ? Bias::pull_up : Bias::pull_down;
    if (auto v = r.choice("bias")) m.bias = bias_of(*v);
    if (auto v = read_duration(r, "debounce")) m.debounce = *v;
    if (auto v = r.choice("idle_rows")) m.idle_rows = *v == "driven" ? IdleRows::driven : IdleRows::released;
    r.finish();
    if (!check_channel_name(device, kv.first, m.name, where, uses)) continue;
    // Every key is a channel too: NAME.R.C must not be some other channel's name.
    for (std::size_t row = 0; row < m.rows.size(); ++row)
      for (std::size_t c = 0; c < m.columns.size(); ++c)
        check_channel_name(device, kv.first, matrix_key_channel(m.name, row, c), where, uses);
    if (device.diags().error_count() == errors) s.matrices.push_back(std::move(m));
  }
}

void read_outputs(config::MapReader& device, GpioSettings& s, Uses& uses) {
  auto map = device.node("outputs");
  if (!map.IsMap()) {
    device.error("outputs", "expected a mapping of channel: { line: 24, active_low: false, open_drain: false }");
    return;
  }
  config::check_unique_keys(map, device.file(), device.diags(), device.key_path("outputs"));
  for (const auto& kv : map) {
    OutputSettings out;
    out.channel = kv.first.Scalar();
    const std::string where = "outputs." + out.channel;
    auto ref = read_line_entry(device, kv.second, where, output_keys(), [&](config::MapReader& r) {
      if (auto v = r.boolean("active_low")) out.active_low = *v;
      if (auto v = r.boolean("open_drain")) out.open_drain = *v;
    });
    if (!check_channel_name(device, kv.first, out.channel, where, uses) || !ref) continue;
    out.line = *ref;
    note_line(device, kv.second, out.line, where, uses);
    s.outputs.push_back(std::move(out));
  }
}

}  // namespace

const char* to_string(Bias b) {
  switch (b) {
    case Bias::as_is: return "as-is";
    case Bias::disable: return "disable";
    case Bias::pull_up: return "pull-up";
    case Bias::pull_down: return "pull-down";
  }
  return "?";
}

const config::KeyTable& gpio_keys() {
  static const config::KeyTable t{
      .id = "gpio_device",
      .family = "gpio",
      .doc = "GPIO lines of one chip (libgpiod): debounced inputs, key matrices, outputs",
      .keys = {
          {.name = "chip", .type = KeyType::custom,
           .doc = "gpiochip0, /dev/gpiochip0, 0, or the chip's label (pinctrl-bcm2835)", .required = true,
           .schema = R"j({"oneOf": [{"type": "string"}, {"type": "integer", "minimum": 0}]})j"},
          {.name = "debounce", .type = KeyType::custom, .doc = "the inputs' and matrices' default debounce",
           .default_text = "5ms", .schema = kDuration},
          {.name = "consumer", .type = KeyType::custom, .doc = "the name the kernel shows as the lines' user",
           .default_text = "panelbridge",
           .schema = R"j({"type": "string", "minLength": 1, "maxLength": 31})j"},
          config::reconnect_key(),
          config::reconnect_ms_key(),
          {.name = "inputs", .type = KeyType::table_map, .doc = "CHANNEL: LINE or { line, bias, active_low, debounce }",
           .sub = &input_keys()},
          {.name = "matrix", .type = KeyType::table_map, .doc = "NAME: a key matrix { rows, columns, ... }",
           .sub = &matrix_keys()},
          {.name = "outputs", .type = KeyType::table_map, .doc = "CHANNEL: LINE or { line, active_low, open_drain }",
           .sub = &output_keys()},
      }};
  return t;
}

namespace {

// Every key of the section into `s`, and the checks across keys; read_section() keeps `s`
// only if this said no error.
void read_gpio(config::MapReader& device, GpioSettings& s) {
  auto& diags = device.diags();
  const auto errors = diags.error_count();
  if (auto v = device.string("chip")) {
    if (v->empty()) device.error("chip", "expected a chip name (gpiochip0), a /dev path, a number or a label");
    s.chip = *v;
  }
  if (auto v = read_duration(device, "debounce")) s.debounce = *v;
  if (auto v = device.string("consumer")) {
    if (v->empty() || v->size() > 31) device.error("consumer", "expected 1..31 characters (the kernel keeps 31)");
    s.consumer = *v;
  }
  config::read_reconnect(device, s.reconnect);
  Uses uses;
  if (device.has("inputs")) read_inputs(device, s, uses);
  if (device.has("matrix")) read_matrices(device, s, uses);
  if (device.has("outputs")) read_outputs(device, s, uses);
  device.finish();
  if (diags.error_count() == errors && s.inputs.empty() && s.matrices.empty() && s.outputs.empty())
    device.error_at(device.node("chip"), device.path() + ": a gpio device declares at least one of inputs:, matrix: or outputs:");
}

}  // namespace

std::optional<GpioSettings> parse_gpio_settings(config::MapReader& device) {
  return config::read_section(device, gpio_keys(), read_gpio);
}

}  // namespace pb::gpio
