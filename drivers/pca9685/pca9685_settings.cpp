#include "drivers/pca9685/pca9685_settings.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>

#include "config/device_section.hpp"
#include "config/reconnect_setting.hpp"
#include "config/yaml_reader.hpp"
#include "drivers/pca9685/pca9685_registers.hpp"

namespace pb::i2c {

namespace {

using config::KeyType;

constexpr std::string_view kPrefix = "servo.";

std::string hex(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%02X", v);
  return b;
}

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::optional<unsigned> channel_number(std::string_view s) {
  if (!s.starts_with(kPrefix)) return std::nullopt;
  s.remove_prefix(kPrefix.size());
  unsigned n = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
  if (ec != std::errc() || p != s.data() + s.size() || s.empty() || n >= pca9685::kChannels) return std::nullopt;
  return n;
}

void read_outputs(config::MapReader& device, Pca9685Settings& s) {
  auto list = device.node("outputs");
  const std::string what = device.key_path("outputs");
  const std::string valid = "servo.0 .. servo.15, or a range like servo.0..servo.7";
  if (!list.IsSequence()) {
    device.error("outputs", "expected a list of channels, e.g. [servo.0, servo.1] or [servo.0..servo.15]");
    return;
  }
  for (const auto& item : list) {
    auto text = config::to_string(item, device.file(), device.diags(), what);
    if (!text) continue;
    const auto dots = text->find("..");
    std::optional<unsigned> a, b;
    if (dots == std::string::npos) a = b = channel_number(*text);
    else {
      a = channel_number(std::string_view(*text).substr(0, dots));
      b = channel_number(std::string_view(*text).substr(dots + 2));
    }
    if (!a || !b) {
      device.error_at(item, what + ": '" + *text + "' is not a PCA9685 channel; valid: " + valid);
      continue;
    }
    if (*b < *a) {
      device.error_at(item, what + ": the range '" + *text + "' runs backwards; write the lower channel first");
      continue;
    }
    for (unsigned c = *a; c <= *b; ++c) {
      if (std::find(s.outputs.begin(), s.outputs.end(), c) != s.outputs.end()) {
        device.error_at(item, what + ": servo." + std::to_string(c) + " is listed twice");
        continue;
      }
      s.outputs.push_back(c);
    }
  }
  std::sort(s.outputs.begin(), s.outputs.end());
}

}  // namespace

std::string servo_channel_name(unsigned channel) { return std::string(kPrefix) + std::to_string(channel); }

const config::KeyTable& pca9685_keys() {
  static const config::KeyTable t{
      .id = "pca9685_device",
      .family = "pca9685",
      .doc = "a PCA9685 16-channel servo/PWM controller on a Linux I2C bus (i2c-dev)",
      .keys = {
          {.name = "bus", .type = KeyType::custom, .doc = "/dev/i2c-1 or its bus number (1)", .required = true,
           .schema = R"j({"oneOf": [{"type": "string", "pattern": "^/dev/"}, {"type": "integer", "minimum": 0}]})j"},
          {.name = "address", .type = KeyType::custom,
           .doc = "the 7-bit address in hex as i2cdetect shows it: 0x40..0x7F (0x40 + the A5..A0 pins)", .min = 0x40,
           .max = 0x7F, .default_text = "0x40",
           .schema = R"j({"allOf": [{"$ref": "#/definitions/hex_id"}], "minimum": 64, "maximum": 127})j"},
          {.name = "frequency", .type = KeyType::number, .doc = "PWM frequency in Hz (servos: 50)", .min = 1.0,
           .max = 10000.0, .default_text = "50"},
          {.name = "oscillator", .type = KeyType::number,
           .doc = "the board's oscillator in Hz (measure it: 25 MHz nominal, 27 MHz is common)", .min = 1e6,
           .max = 50e6, .default_text = "25000000"},
          {.name = "output_drive", .type = KeyType::choice, .doc = "the outputs' driver stage",
           .options = {"totem_pole", "open_drain"}, .default_text = "totem_pole"},
          {.name = "invert", .type = KeyType::boolean, .doc = "invert the outputs (an external inverting driver)",
           .default_text = "false"},
          {.name = "outputs", .type = KeyType::custom,
           .doc = "the channels used: servo.0, or ranges servo.2..servo.5 (default all 16)",
           .schema = R"j({"type": "array", "items": {"type": "string", "pattern": "^servo\\.[0-9]+(\\.\\.servo\\.[0-9]+)?$"}})j"},
          {.name = "on_stop", .type = KeyType::choice, .doc = "at stop: hold the last pulses, or release (no pulse)",
           .options = {"hold", "release"}, .default_text = "hold"},
          config::reconnect_key(),
          config::reconnect_ms_key(),
      }};
  return t;
}

namespace {

// Every key of the section into `s`, and the checks across keys; read_section() keeps `s`
// only if this said no error.
void read_pca9685(config::MapReader& device, Pca9685Settings& s) {
  if (device.has("bus")) {
    auto n = device.node("bus");
    const std::string& text = n.IsScalar() ? n.Scalar() : std::string();
    unsigned number = 0;
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), number);
    if (!text.empty() && ec == std::errc() && p == text.data() + text.size()) s.bus = "/dev/i2c-" + std::to_string(number);
    else if (text.starts_with("/dev/")) s.bus = text;
    else device.error("bus", "expected an i2c-dev node like /dev/i2c-1 or its bus number (1), got '" + text + "'");
  } else {
    device.node("bus");  // reports it missing, with the section's position
  }
  // i2cdetect shows 40: a bare `address: 40` would be decimal 40 = 0x28.
  if (auto v = device.hex_id("address", "as i2cdetect shows them", config::Need::optional, 0xFF)) {
    if (*v < 0x40 || *v > 0x7F)
      device.error("address", "PCA9685 addresses are 0x40..0x7F (0x40 + the A5..A0 pins), got " +
                                  hex(static_cast<unsigned>(*v)));
    else s.address = static_cast<unsigned>(*v);
  }
  if (auto v = device.number("oscillator")) s.oscillator_hz = *v;
  if (auto v = device.number("frequency")) s.frequency_hz = *v;
  const auto pre = pca9685::prescale_for(s.frequency_hz, s.oscillator_hz);
  if (pre.clamped)
    device.error(device.has("frequency") ? "frequency" : "oscillator",
                 "frequency " + number_text(s.frequency_hz) + " Hz at oscillator " + number_text(s.oscillator_hz) +
                     " Hz is out of range: PRE_SCALE must be 3..255, which allows " +
                     pca9685::frequency_range_text(s.oscillator_hz));
  s.prescale = pre.value;
  if (auto v = device.choice("output_drive")) s.totem_pole = *v == "totem_pole";
  if (auto v = device.boolean("invert")) s.invert = *v;
  if (device.has("outputs")) read_outputs(device, s);
  else
    for (unsigned c = 0; c < pca9685::kChannels; ++c) s.outputs.push_back(c);
  if (auto v = device.choice("on_stop")) s.on_stop = *v == "release" ? StopAction::release : StopAction::hold;
  config::read_reconnect(device, s.reconnect);
  device.finish();
}

}  // namespace

std::optional<Pca9685Settings> parse_pca9685_settings(config::MapReader& device) {
  return config::read_section(device, pca9685_keys(), read_pca9685);
}

}  // namespace pb::i2c
