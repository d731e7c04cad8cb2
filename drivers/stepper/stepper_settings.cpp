#include "drivers/stepper/stepper_settings.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "config/device_section.hpp"
#include "config/yaml_reader.hpp"

namespace pb::stepper {

namespace {

using config::KeyType;

constexpr std::string_view kLine = R"j({"$ref": "#/definitions/gpio_line"})j";

const config::KeyTable& motor_keys() {
  static const config::KeyTable t{
      .id = "stepper_motor",
      .doc = "a gauge stepper: its lines and mechanics; its channel is its name, in degrees 0..range",
      .keys = {
          {.name = "step", .type = KeyType::custom, .doc = "the driver's STEP line (offset or name)", .required = true,
           .schema = kLine},
          {.name = "dir", .type = KeyType::custom, .doc = "the driver's DIR line", .required = true, .schema = kLine},
          {.name = "enable", .type = KeyType::custom, .doc = "the driver's enable (or /RESET) line, if wired",
           .schema = kLine},
          {.name = "enable_active", .type = KeyType::choice, .doc = "the enable line's active level",
           .options = {"high", "low"}, .default_text = "high"},
          {.name = "preset", .type = KeyType::choice,
           .doc = "the mechanics of a known motor (315 degrees in 1/3 degree steps); keys below override it",
           .options = {"x27.168", "x25.168"}},
          {.name = "steps_per_degree", .type = KeyType::number, .doc = "steps per degree (required without preset)",
           .min = 0.001, .max = 1000.0},
          {.name = "range", .type = KeyType::number,
           .doc = "degrees from the zero stop to full scale (required without preset)", .min = 0.001, .max = 36000.0},
          {.name = "max_speed", .type = KeyType::number, .doc = "degrees per second (required without preset)",
           .min = 0.001, .max = 1e6},
          {.name = "accel", .type = KeyType::number, .doc = "degrees per second squared (required without preset)",
           .min = 0.001, .max = 1e8},
          {.name = "home_speed", .type = KeyType::number, .doc = "degrees per second while homing against the stop",
           .min = 0.001, .max = 1e6},
          {.name = "backlash", .type = KeyType::number, .doc = "degrees of slack taken up on each reversal",
           .min = 0.0, .max = 36000.0, .default_text = "0"},
          {.name = "home", .type = KeyType::choice, .doc = "at-start: drive against the zero stop at start",
           .options = {"at-start", "never"}, .default_text = "at-start"},
          {.name = "idle_off", .type = KeyType::custom,
           .doc = "coils off this long after the last step (needs enable): 2s, 500ms or seconds",
           .schema = R"j({"oneOf": [{"type": "number", "minimum": 0}, {"type": "string", "pattern": "^[0-9.]+(ms|s)$"}]})j"},
          {.name = "reverse", .type = KeyType::boolean, .doc = "turn the other way", .default_text = "false"},
      }};
  return t;
}

// X27.168 and Switec X25.168 are the same mechanism: 315 degrees in 1/3 degree steps. Speed
// and acceleration follow the SwitecX25 library's ramp (333 -> 1667 steps/s over 300 steps,
// about 4500 steps/s^2), kept under its top speed.
void apply_preset(MotorSettings& m) {
  m.steps_per_degree = 3;
  m.range = 315;
  m.max_speed = 500;
  m.accel = 1500;
  m.home_speed = 200;
}

// "1s", "500ms", "2.5s" or a plain number of seconds.
std::optional<std::chrono::nanoseconds> read_duration(config::MapReader& r, std::string_view key) {
  auto n = r.node(key);  // known even when absent: listed among the valid keys
  if (!r.has(key)) return std::nullopt;
  const std::string text = n.IsScalar() ? n.Scalar() : std::string();
  double scale = 1.0;
  std::string number = text;
  if (text.size() > 2 && text.ends_with("ms")) {
    scale = 1e-3;
    number = text.substr(0, text.size() - 2);
  } else if (text.size() > 1 && text.ends_with("s")) {
    number = text.substr(0, text.size() - 1);
  }
  char* end = nullptr;
  const double v = number.empty() ? NAN : std::strtod(number.c_str(), &end);
  if (!std::isfinite(v) || end != number.c_str() + number.size() || v < 0 || v * scale > 86400) {
    r.error(key, "expected a duration such as 1s, 500ms or 2.5 (seconds), from 0 to 86400 s, got '" + text + "'");
    return std::nullopt;
  }
  return std::chrono::nanoseconds(std::llround(v * scale * 1e9));
}

std::optional<std::string> read_line(config::MapReader& r, std::string_view key, config::Need need) {
  auto v = r.string(key, need);
  if (v && v->empty()) {
    r.error(key, "expected a line offset (17) or a line name (GPIO17)");
    return std::nullopt;
  }
  return v;
}

std::optional<MotorSettings> read_motor(config::MapReader& r, const std::string& name) {
  const auto errors = r.diags().error_count();
  MotorSettings m;
  m.name = name;
  if (auto v = read_line(r, "step", config::Need::required)) m.step = *v;
  if (auto v = read_line(r, "dir", config::Need::required)) m.dir = *v;
  m.enable = read_line(r, "enable", config::Need::optional);
  if (auto v = r.choice("enable_active")) m.enable_active_low = *v == "low";
  const bool preset = r.has("preset");
  if (auto v = r.choice("preset")) apply_preset(m);
  const auto need = preset ? config::Need::optional : config::Need::required;
  if (auto v = r.number("steps_per_degree", need)) m.steps_per_degree = *v;
  if (auto v = r.number("range", need)) m.range = *v;
  if (auto v = r.number("max_speed", need)) m.max_speed = *v;
  if (auto v = r.number("accel", need)) m.accel = *v;
  if (auto v = r.number("home_speed")) m.home_speed = *v;
  else m.home_speed = std::min(m.home_speed, m.max_speed);
  if (auto v = r.number("backlash")) m.backlash = *v;
  if (auto v = r.choice("home")) m.home = *v == "never" ? HomeMode::never : HomeMode::at_start;
  m.idle_off = read_duration(r, "idle_off");
  if (auto v = r.boolean("reverse")) m.reverse = *v;
  if (r.diags().error_count() == errors) {
    if (m.range_steps() < 1)
      r.error("range", "range x steps_per_degree must be at least one step, got " +
                           std::to_string(m.range * m.steps_per_degree));
    if (m.backlash > m.range) r.error("backlash", "must not exceed range (" + std::to_string(m.range) + " degrees)");
    if (m.idle_off && !m.enable)
      r.error("idle_off", "turning the coils off needs an enable line: add enable: <line> to motor '" + name + "'");
    if (auto why = StepperMotion::validate(m.motion())) r.error("max_speed", *why);
  }
  r.finish();
  if (r.diags().error_count() != errors) return std::nullopt;
  return m;
}

}  // namespace

int MotorSettings::range_steps() const { return static_cast<int>(std::lround(range * steps_per_degree)); }

int MotorSettings::to_steps(double degrees) const {
  const double d = std::clamp(degrees, 0.0, range);
  return std::clamp(static_cast<int>(std::lround(d * steps_per_degree)), 0, range_steps());
}

StepperParams MotorSettings::motion() const {
  StepperParams p;
  p.max_speed = max_speed * steps_per_degree;
  p.accel = accel * steps_per_degree;
  p.range = range_steps();
  p.backlash = static_cast<int>(std::lround(backlash * steps_per_degree));
  p.home_speed = home_speed * steps_per_degree;
  p.home_margin = std::max(3, (p.range + 9) / 10);
  p.idle_off = idle_off;
  return p;
}

const config::KeyTable& stepper_keys() {
  static const config::KeyTable t{
      .id = "stepper_device",
      .family = "stepper",
      .doc = "gauge steppers (X27.168 / Switec X25) on step/dir drivers (VID6606) over GPIO lines",
      .keys = {
          {.name = "chip", .type = KeyType::custom, .doc = "gpiochip0, /dev/gpiochip0, 0, or the chip's label",
           .required = true, .schema = R"j({"oneOf": [{"type": "string"}, {"type": "integer", "minimum": 0}]})j"},
          {.name = "motors", .type = KeyType::table_map,
           .doc = "MOTOR: { step, dir, enable, preset, ... }; the channel is the motor's name", .required = true,
           .sub = &motor_keys()},
          config::reconnect_key(),
          config::reconnect_ms_key(),
      }};
  return t;
}

namespace {

// Every key of the section into `s`, and the checks across keys; read_section() keeps `s`
// only if this said no error.
void read_stepper(config::MapReader& device, StepperSettings& s) {
  auto& diags = device.diags();
  if (auto v = device.string("chip")) {
    if (v->empty()) device.error("chip", "expected a chip: gpiochip0, /dev/gpiochip0, 0 or the chip's label");
    s.chip = *v;
  }
  const bool have_motors = device.has("motors");
  auto motors = device.node("motors");
  if (have_motors && !motors.IsMap()) {
    device.error("motors", "expected a mapping of motor name -> { step, dir, enable, preset, ... }");
  } else if (have_motors) {
    if (motors.size() == 0) device.error("motors", "expected at least one motor, e.g. asi: { step: 17, dir: 27, preset: x27.168 }");
    config::check_unique_keys(motors, device.file(), diags, device.key_path("motors"));
    for (const auto& kv : motors) {
      const std::string name = kv.first.Scalar();
      if (name.empty() || name.find('/') != std::string::npos) {
        device.error_at(kv.first, device.key_path("motors") + ": motor name '" + name +
                                      "' is a channel name: non-empty, without '/'");
        continue;
      }
      config::MapReader r(kv.second, device.file(), diags, device.key_path("motors") + "." + name, &motor_keys());
      if (!r.valid()) continue;
      if (auto m = read_motor(r, name)) s.motors.push_back(std::move(*m));
    }
  }
  config::read_reconnect(device, s.reconnect);
  device.finish();

  // One line drives one thing: a line named twice would step two motors at once.
  std::map<std::string, std::string> used;  // line -> "motor.key"
  for (const auto& m : s.motors) {
    std::vector<std::pair<std::string, std::string>> lines = {{"step", m.step}, {"dir", m.dir}};
    if (m.enable) lines.emplace_back("enable", *m.enable);
    for (const auto& [key, line] : lines) {
      const std::string who = m.name + "." + key;
      auto [it, fresh] = used.emplace(line, who);
      if (!fresh) {
        const YAML::Node& all = motors;
        device.error_at(all[m.name][key], device.key_path("motors") + "." + who + ": line " + line +
                                              " is already used by " + it->second + "; each line drives one signal");
      }
    }
  }
}

}  // namespace

std::optional<StepperSettings> parse_stepper_settings(config::MapReader& device) {
  return config::read_section(device, stepper_keys(), read_stepper);
}

}  // namespace pb::stepper
