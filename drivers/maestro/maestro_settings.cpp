#include "drivers/maestro/maestro_settings.hpp"

#include <charconv>
#include <cmath>

#include "config/device_section.hpp"
#include "config/reconnect_setting.hpp"
#include "config/yaml_reader.hpp"
#include "drivers/maestro/protocol.hpp"

namespace pb::maestro {

std::optional<std::chrono::milliseconds> parse_duration(std::string_view text) {
  double scale = 0;
  if (text.ends_with("ms")) scale = 1, text.remove_suffix(2);
  else if (text.ends_with("s")) scale = 1000, text.remove_suffix(1);
  else return std::nullopt;
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() || !std::isfinite(v)) return std::nullopt;
  return std::chrono::milliseconds(std::llround(v * scale));
}

namespace {

using config::KeyType;

std::vector<std::string_view> model_options() {
  std::vector<std::string_view> out;
  for (const auto& m : models()) out.emplace_back(m.name);
  return out;
}

const config::KeyTable& channel_keys() {
  static const config::KeyTable t{
      .id = "maestro_channel",
      .doc = "a servo channel's limits, set in the Maestro at start",
      .keys = {
          {.name = "speed", .type = KeyType::integer,
           .doc = "the Maestro's speed limit (0.25 us per 10 ms per unit; 0: none)", .min = 0, .max = kMaxSpeed,
           .default_text = "0"},
          {.name = "acceleration", .type = KeyType::integer,
           .doc = "the Maestro's acceleration limit (0.25 us per 10 ms per 80 ms per unit; 0: none)", .min = 0,
           .max = kMaxAcceleration, .default_text = "0"},
      }};
  return t;
}

std::string model_names() {
  std::string out;
  for (const auto& m : models()) out += (out.empty() ? "" : ", ") + std::string(m.name);
  return out;
}

// "servo.N" -> N, when N is a plain decimal below `limit`.
std::optional<unsigned> servo_index(std::string_view key) {
  if (!key.starts_with("servo.")) return std::nullopt;
  key.remove_prefix(6);
  unsigned n = 0;
  auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), n);
  if (ec != std::errc() || end != key.data() + key.size() || key.empty()) return std::nullopt;
  return n;
}

void read_channels(config::MapReader& device, MaestroSettings& s) {
  auto map = device.node("channels");
  if (!map.IsMap()) {
    device.error("channels", "expected a mapping of servo.N: { speed, acceleration }");
    return;
  }
  config::check_unique_keys(map, device.file(), device.diags(), device.key_path("channels"));
  for (auto it = map.begin(); it != map.end(); ++it) {
    const auto key = it->first.as<std::string>();
    const auto n = servo_index(key);
    if (!n || *n >= s.channel_limit()) {
      device.error_at(it->first, device.key_path("channels") + ": unknown channel '" + key + "'; expected servo.0 .. servo." +
                                     std::to_string(s.channel_limit() - 1) +
                                     (s.model ? std::string(" (") + s.model->product + ")" : std::string()));
      continue;
    }
    config::MapReader r(it->second, device.file(), device.diags(), device.key_path("channels") + "." + key,
                        &channel_keys());
    if (!r.valid()) continue;
    ChannelSettings c;
    if (auto v = r.integer("speed")) c.speed = static_cast<std::uint16_t>(*v);
    if (auto v = r.integer("acceleration")) c.acceleration = static_cast<std::uint16_t>(*v);
    r.finish();
    s.channels[*n] = c;
  }
}

}  // namespace

const config::KeyTable& maestro_keys() {
  static const config::KeyTable t{
      .id = "maestro_device",
      .family = "maestro",
      .doc = "a Pololu Maestro servo controller: serial command port (compact or Pololu protocol) or native USB",
      .keys = {
          {.name = "port", .type = KeyType::string,
           .doc = "the command port (/dev/ttyACM0, or its /dev/serial/by-id link); absent: native USB (libusb)"},
          {.name = "serial", .type = KeyType::string, .doc = "native USB: which Maestro, by its serial number"},
          {.name = "device_number", .type = KeyType::integer,
           .doc = "serial port: use the Pololu protocol with this device number (default: the compact protocol)",
           .min = 0, .max = kMaxDeviceNumber},
          {.name = "model", .type = KeyType::choice, .doc = "native USB: which model to accept (default any)",
           .options = model_options()},
          {.name = "channels", .type = KeyType::table_map, .doc = "servo.N: { speed, acceleration }",
           .sub = &channel_keys(), .schema = R"j({"propertyNames": {"pattern": "^servo\\.[0-9]+$"}})j"},
          {.name = "poll", .type = KeyType::custom, .doc = "how often positions and errors are read: 10ms to 60s",
           .default_text = "100ms", .schema = R"j({"type": "string", "pattern": "^[0-9.]+(ms|s)$"})j"},
          config::reconnect_key(),
          config::reconnect_ms_key(),
      }};
  return t;
}

namespace {

// Every key of the section into `s`, and the checks across keys; read_section() keeps `s`
// only if this said no error.
void read_maestro(config::MapReader& device, MaestroSettings& s) {
  if (auto v = device.string("port")) {
    if (v->empty() || v->front() != '/')
      device.error("port", "expected a device path, e.g. /dev/ttyACM0 (omit `port` for native USB)");
    s.port = *v;
  }
  if (auto v = device.string("serial")) {
    if (s.port)
      device.error("serial", "picks a Maestro on native USB; with `port:` the port names the device (omit one of them)");
    s.serial = *v;
  }
  if (auto v = device.integer("device_number")) {
    if (!s.port)
      device.error("device_number", "selects the Pololu protocol on the serial `port:`; native USB has no device number");
    s.device_number = static_cast<std::uint8_t>(*v);
  }
  if (auto v = device.string("model")) {
    s.model = model_by_name(*v);
    if (!s.model) {
      std::vector<std::string> names;
      for (const auto& m : models()) names.emplace_back(m.name);
      device.error("model", "unknown model '" + *v + "'" + config::did_you_mean(*v, names) + "; valid: " + model_names());
    }
  }
  if (device.has("poll")) {
    auto n = device.node("poll");
    std::optional<std::chrono::milliseconds> d;
    if (n.IsScalar()) d = parse_duration(n.Scalar());
    if (!d || *d < std::chrono::milliseconds(10) || *d > std::chrono::seconds(60))
      device.error("poll", "expected a period from 10ms to 60s, e.g. 100ms or 0.5s");
    else s.poll = *d;
  }
  config::read_reconnect(device, s.reconnect);
  if (device.has("channels")) read_channels(device, s);
  device.finish();
}

}  // namespace

std::optional<MaestroSettings> parse_maestro_settings(config::MapReader& device) {
  return config::read_section(device, maestro_keys(), read_maestro);
}

}  // namespace pb::maestro
