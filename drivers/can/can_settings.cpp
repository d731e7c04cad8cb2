#include "drivers/can/can_settings.hpp"

#include <algorithm>
#include <set>

#include "config/device_section.hpp"
#include "config/reconnect_setting.hpp"
#include "config/yaml_reader.hpp"

namespace pb::can {

namespace {

using config::KeyType;

constexpr std::uint32_t kStdMax = 0x7FF, kExtMax = 0x1FFFFFFF;
constexpr const char* kAsCandump = "as candump prints them";

const config::KeyTable& signal_keys() {
  static const config::KeyTable t{
      .id = "can_signal",
      .doc = "a signal in a CAN frame (DBC style)",
      .keys = {
          {.name = "name", .type = KeyType::string, .doc = "the channel's name", .required = true},
          {.name = "id", .type = KeyType::custom,
           .doc = "the frame id in hex as candump prints it: 0x123 or \"123\" (11 bits, 29 with extended)",
           .max = kExtMax, .required = true,
           .schema = R"j({"allOf": [{"$ref": "#/definitions/hex_id"}], "maximum": 536870911})j"},
          {.name = "extended", .type = KeyType::boolean, .doc = "a 29-bit id", .default_text = "false"},
          {.name = "mask", .type = KeyType::custom, .doc = "id bits that must match, in hex (default all)",
           .max = kExtMax, .schema = R"j({"allOf": [{"$ref": "#/definitions/hex_id"}], "maximum": 536870911})j"},
          {.name = "dlc", .type = KeyType::integer,
           .doc = "payload bytes: 0..8, or 12, 16, 20, 24, 32, 48, 64 with fd", .min = 0, .max = 64,
           .default_text = "8"},
          {.name = "start_bit", .type = KeyType::integer, .doc = "the signal's start bit (DBC numbering)", .min = 0,
           .max = 511, .required = true},
          {.name = "length", .type = KeyType::integer, .doc = "bits", .min = 1, .max = 64, .required = true},
          {.name = "byte_order", .type = KeyType::choice, .doc = "intel (little-endian) or motorola (big-endian)",
           .options = {"intel", "motorola"}, .default_text = "intel"},
          {.name = "signed", .type = KeyType::boolean, .doc = "two's complement", .default_text = "false"},
          {.name = "scale", .type = KeyType::number, .doc = "value = raw x scale + offset (not 0)",
           .default_text = "1"},
          {.name = "offset", .type = KeyType::number, .doc = "value = raw x scale + offset", .default_text = "0"},
          {.name = "min", .type = KeyType::number, .doc = "the lowest value (clamped)"},
          {.name = "max", .type = KeyType::number, .doc = "the highest value (clamped)"},
          {.name = "multiplexer", .type = KeyType::boolean, .doc = "this signal selects the frame's page",
           .default_text = "false"},
          {.name = "mux", .type = KeyType::integer, .doc = "the page this signal is on (its multiplexer's value)",
           .min = 0},
          {.name = "direction", .type = KeyType::choice, .doc = "input (received) or output (sent)",
           .options = {"input", "output"}, .default_text = "input"},
          {.name = "timeout", .type = KeyType::number, .doc = "inputs: seconds without a frame before it is stale",
           .min = 0.001, .max = 3600.0},
          {.name = "period", .type = KeyType::number, .doc = "outputs: resend every this many seconds", .min = 0.001,
           .max = 3600.0},
      }};
  return t;
}

const config::KeyTable& canaerospace_keys() {
  static const config::KeyTable t{
      .id = "canaerospace",
      .doc = "the CANaerospace profile: its normal-operation ids as named channels",
      .keys = {
          {.name = "node_id", .type = KeyType::integer, .doc = "our node id (sent in the frames we send)", .min = 0,
           .max = 255, .required = true},
          {.name = "from_node", .type = KeyType::integer, .doc = "accept frames of this node only", .min = 0,
           .max = 255},
          {.name = "service_code", .type = KeyType::integer, .doc = "the service code we send", .min = 0, .max = 255,
           .default_text = "0"},
          {.name = "timeout", .type = KeyType::number, .doc = "inputs: seconds without a frame before stale",
           .min = 0.001, .max = 3600.0},
          {.name = "period", .type = KeyType::number, .doc = "outputs: resend period, seconds", .min = 0.001,
           .max = 3600.0},
      }};
  return t;
}

bool valid_dlc(long long n, bool fd) {
  if (n >= 0 && n <= 8) return true;
  if (!fd) return false;
  return n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

struct ParsedSignal {
  YAML::Node node;  // for messages about the layout, reported at the signal
  std::string path;
  SignalSpec spec;
  SignalUse use;
  CanId id;
  std::uint32_t mask = 0;
  std::size_t dlc = 8;
};

std::optional<ParsedSignal> read_signal(config::MapReader& r, bool fd) {
  const auto errors = r.diags().error_count();
  ParsedSignal p;
  if (auto v = r.string("name")) p.spec.name = *v;
  if (auto v = r.boolean("extended")) p.id.extended = *v;
  const unsigned long long id_max = p.id.extended ? kExtMax : kStdMax;
  if (auto v = r.hex_id("id", kAsCandump, config::Need::required, id_max)) p.id.id = static_cast<std::uint32_t>(*v);
  p.mask = static_cast<std::uint32_t>(id_max);
  if (auto v = r.hex_id("mask", kAsCandump, config::Need::optional, id_max)) p.mask = static_cast<std::uint32_t>(*v);
  if (r.has("dlc")) {
    if (auto v = r.integer("dlc")) {
      if (!valid_dlc(*v, fd))
        r.error("dlc", "expected a payload length of 0..8 bytes" +
                           std::string(fd ? " or 12, 16, 20, 24, 32, 48, 64 (CAN FD)" : " (64 needs fd: true)") +
                           ", got " + std::to_string(*v));
      else p.dlc = static_cast<std::size_t>(*v);
    }
  }
  if (auto v = r.integer("start_bit")) p.spec.field.start_bit = static_cast<unsigned>(*v);
  if (auto v = r.integer("length")) p.spec.field.length = static_cast<unsigned>(*v);
  if (auto v = r.choice("byte_order")) p.spec.field.order = *v == "motorola" ? ByteOrder::motorola : ByteOrder::intel;
  if (auto v = r.boolean("signed")) p.spec.scaling.is_signed = *v;
  if (auto v = r.number("scale")) {
    if (*v == 0) r.error("scale", "must not be 0 (a signal with scale 0 carries no value)");
    p.spec.scaling.scale = *v;
  }
  if (auto v = r.number("offset")) p.spec.scaling.offset = *v;
  p.spec.scaling.min = r.number("min");
  p.spec.scaling.max = r.number("max");
  if (p.spec.scaling.min && p.spec.scaling.max && *p.spec.scaling.min > *p.spec.scaling.max)
    r.error("max", "must not be below min (" + std::to_string(*p.spec.scaling.min) + ")");
  if (auto v = r.boolean("multiplexer")) p.spec.is_multiplexer = *v;
  if (auto v = r.integer("mux")) p.spec.mux_value = static_cast<std::uint64_t>(*v);
  if (p.spec.is_multiplexer && p.spec.mux_value) r.error("mux", "a multiplexer signal cannot itself be on a multiplexer page");
  if (auto v = r.choice("direction")) p.use.direction = *v == "output" ? SignalDirection::output : SignalDirection::input;
  p.use.timeout = r.number("timeout");
  p.use.period = r.number("period");
  if (p.use.timeout && p.use.direction == SignalDirection::output) r.error("timeout", "only input signals go stale; outputs take `period`");
  if (p.use.period && p.use.direction == SignalDirection::input) r.error("period", "only output signals are sent; inputs take `timeout`");
  if (p.spec.name.starts_with("canaerospace."))
    r.error("name", "names starting with 'canaerospace.' are the CANaerospace profile's channels");
  r.finish();
  if (r.diags().error_count() != errors) return std::nullopt;
  return p;
}

void read_canaerospace(config::MapReader& r, CanSettings& s) {
  CanAerospaceSettings c;
  if (auto v = r.integer("node_id")) c.node_id = static_cast<std::uint8_t>(*v);
  if (auto v = r.integer("from_node")) c.from_node = static_cast<std::uint8_t>(*v);
  if (auto v = r.integer("service_code")) c.service_code = static_cast<std::uint8_t>(*v);
  c.timeout = r.number("timeout");
  c.period = r.number("period");
  r.finish();
  s.canaerospace = c;
}

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> find_signal(const CanSettings& s, std::string_view name) {
  for (std::size_t f = 0; f < s.frames.size(); ++f)
    for (std::size_t i = 0; i < s.frames[f].spec.signals.size(); ++i)
      if (s.frames[f].spec.signals[i].name == name) return std::pair{f, i};
  return std::nullopt;
}

const config::KeyTable& can_keys() {
  static const config::KeyTable t{
      .id = "can_device",
      .family = "can",
      .doc = "a SocketCAN interface: DBC-style signals and the CANaerospace profile",
      .keys = {
          {.name = "interface", .type = KeyType::string, .doc = "the network interface: can0, vcan0",
           .required = true},
          {.name = "fd", .type = KeyType::boolean, .doc = "CAN FD frames (payloads up to 64 bytes)",
           .default_text = "false"},
          config::reconnect_key(),
          config::reconnect_ms_key(),
          {.name = "signals", .type = KeyType::table_list, .doc = "the signals: [{ name, id, start_bit, length, ... }]",
           .sub = &signal_keys()},
          {.name = "canaerospace", .type = KeyType::table,
           .doc = "the CANaerospace profile: { node_id, from_node, service_code, timeout, period }",
           .sub = &canaerospace_keys()},
      }};
  return t;
}

namespace {

// Every key of the section into `s`, and the checks across keys; read_section() keeps `s`
// only if this said no error.
void read_can(config::MapReader& device, CanSettings& s) {
  auto& diags = device.diags();
  if (auto v = device.string("interface")) {
    // IFNAMSIZ is 16 including the terminator.
    if (v->empty() || v->size() > 15 || v->find('/') != std::string::npos || v->find(' ') != std::string::npos)
      device.error("interface", "expected a network interface name of 1..15 characters, e.g. can0 or vcan0");
    s.interface = *v;
  }
  if (auto v = device.boolean("fd")) s.fd = *v;
  config::read_reconnect(device, s.reconnect);
  std::vector<ParsedSignal> signals;
  if (device.has("signals")) {
    auto list = device.node("signals");
    if (!list.IsSequence()) {
      device.error("signals", "expected a list of { name, id, start_bit, length, byte_order, ... }");
    } else {
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = device.key_path("signals") + "[" + std::to_string(i) + "]";
        config::MapReader r(list[i], device.file(), diags, path, &signal_keys());
        if (!r.valid()) continue;
        if (auto p = read_signal(r, s.fd)) {
          p->node = list[i];
          p->path = path;
          signals.push_back(std::move(*p));
        }
      }
    }
  }
  if (device.has("canaerospace")) {
    auto r = device.map("canaerospace");
    if (r.valid()) read_canaerospace(r, s);
  }
  device.finish();

  // Names are channels: one each.
  std::set<std::string, std::less<>> names;
  for (const auto& p : signals)
    if (!names.insert(p.spec.name).second)
      device.error_at(p.node, p.path + ": signal name '" + p.spec.name + "' is already used by another signal of this device");

  // Group into frames: same id, extended flag and mask.
  std::vector<std::vector<const ParsedSignal*>> members;
  for (const auto& p : signals) {
    auto it = std::find_if(s.frames.begin(), s.frames.end(), [&](const CanFrameSettings& f) {
      return f.spec.id == p.id && f.mask == p.mask;
    });
    if (it == s.frames.end()) {
      CanFrameSettings f;
      f.spec.id = p.id;
      f.spec.length = p.dlc;
      f.mask = p.mask;
      s.frames.push_back(std::move(f));
      members.emplace_back();
      it = s.frames.end() - 1;
    }
    const auto fi = static_cast<std::size_t>(it - s.frames.begin());
    if (it->spec.length != p.dlc)
      device.error_at(p.node, p.path + ": dlc " + std::to_string(p.dlc) + " differs from the " +
                                  std::to_string(it->spec.length) + " given by signal '" + members[fi].front()->spec.name +
                                  "' of the same frame; a frame has one length");
    it->spec.signals.push_back(p.spec);
    it->uses.push_back(p.use);
    members[fi].push_back(&p);
  }
  for (std::size_t f = 0; f < s.frames.size(); ++f)
    for (const auto& problem : check_layout(s.frames[f].spec)) {
      const auto* p = members[f][problem.signal];
      device.error_at(p->node, p->path + ": " + problem.message);
    }
}

}  // namespace

std::optional<CanSettings> parse_can_settings(config::MapReader& device) {
  return config::read_section(device, can_keys(), read_can);
}

}  // namespace pb::can
