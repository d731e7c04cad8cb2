#include "drivers/mobiflight/board_config.hpp"

#include <charconv>

namespace pb::mobiflight {

namespace {

// Fields between the type and the name, per type (the firmware reads these many numbers and
// then skips to ':'; types not listed keep whatever comes as their name).
std::optional<std::size_t> field_count(int type) {
  switch (type) {
    case kTypeButton: return 1;
    case kTypeEncoderSingleDetent: return 2;
    case kTypeOutput: return 1;
    case kTypeLedSegmentDeprecated: return 5;
    case kTypeStepperDeprecated1: return 4;
    case kTypeServo: return 1;
    case kTypeLcdDisplayI2C: return 3;
    case kTypeEncoder: return 3;
    case kTypeStepperDeprecated2: return 5;
    case kTypeOutputShifter: return 4;
    case kTypeAnalogInputDeprecated: return 2;
    case kTypeInputShifter: return 4;
    case kTypeMuxDriver: return 4;
    case kTypeDigInMux: return 6;
    case kTypeStepper: return 8;  // and an optional profile id
    case kTypeLedSegmentMulti: return 6;
    case kTypeCustomDevice: return 3;
    case kTypeAnalogInput: return 2;
    default: return std::nullopt;
  }
}

std::optional<int> to_int(std::string_view s) {
  int v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

bool small_number(std::string_view s) {
  auto v = to_int(s);
  return v && s.size() <= 3 && *v >= 0 && *v <= 255;
}

std::vector<std::string_view> split_dots(std::string_view s) {
  std::vector<std::string_view> out;
  for (;;) {
    const auto dot = s.find('.');
    out.push_back(s.substr(0, dot));
    if (dot == std::string_view::npos) break;
    s.remove_prefix(dot + 1);
  }
  return out;
}

std::string join(const std::vector<std::string_view>& parts, std::size_t from) {
  std::string out;
  for (std::size_t i = from; i < parts.size(); ++i) {
    if (i > from) out += '.';
    out += parts[i];
  }
  return out;
}

}  // namespace

const char* to_string(DeviceKind k) {
  switch (k) {
    case DeviceKind::button: return "button";
    case DeviceKind::encoder: return "encoder";
    case DeviceKind::analog: return "analog";
    case DeviceKind::output: return "output";
    case DeviceKind::servo: return "servo";
    case DeviceKind::stepper: return "stepper";
    case DeviceKind::segment: return "segment";
    case DeviceKind::lcd: return "lcd";
    case DeviceKind::outputshifter: return "outputshifter";
    case DeviceKind::inputshifter: return "inputshifter";
    case DeviceKind::diginmux: return "diginmux";
    case DeviceKind::other: return "other";
  }
  return "other";
}

DeviceKind kind_of(int type) {
  switch (type) {
    case kTypeButton: return DeviceKind::button;
    case kTypeEncoderSingleDetent:
    case kTypeEncoder: return DeviceKind::encoder;
    case kTypeOutput: return DeviceKind::output;
    case kTypeLedSegmentDeprecated:
    case kTypeLedSegmentMulti: return DeviceKind::segment;
    case kTypeStepperDeprecated1:
    case kTypeStepperDeprecated2:
    case kTypeStepper: return DeviceKind::stepper;
    case kTypeServo: return DeviceKind::servo;
    case kTypeLcdDisplayI2C: return DeviceKind::lcd;
    case kTypeOutputShifter: return DeviceKind::outputshifter;
    case kTypeAnalogInputDeprecated:
    case kTypeAnalogInput: return DeviceKind::analog;
    case kTypeInputShifter: return DeviceKind::inputshifter;
    case kTypeDigInMux: return DeviceKind::diginmux;
    default: return DeviceKind::other;
  }
}

std::optional<int> BoardDevice::number(std::size_t i) const {
  if (i >= fields.size()) return std::nullopt;
  return to_int(fields[i]);
}

std::string BoardDevice::text() const {
  std::string out = std::to_string(type);
  for (const auto& f : fields) out += "." + f;
  out += "." + name + ":";
  return out;
}

bool BoardDevice::same_as(const BoardDevice& o) const {
  if (type != o.type || name != o.name) return false;
  if (type == kTypeStepper) {  // the 9th field (profile) is the connector's, not the board's
    auto head = [](const std::vector<std::string>& f) {
      return std::vector<std::string>(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(f.size(), 8)));
    };
    return head(fields) == head(o.fields);
  }
  return fields == o.fields;
}

std::string BoardConfig::text() const {
  std::string out;
  for (const auto& d : devices) out += d.text();
  return out;
}

bool BoardConfig::same_as(const BoardConfig& o) const {
  if (devices.size() != o.devices.size()) return false;
  for (std::size_t i = 0; i < devices.size(); ++i)
    if (!devices[i].same_as(o.devices[i])) return false;
  return true;
}

std::optional<BoardConfig::Found> BoardConfig::find(DeviceKind kind, std::string_view name) const {
  int index = 0;
  for (const auto& d : devices) {
    if (d.kind() != kind) continue;
    if (d.name == name) return Found{&d, index};
    ++index;
  }
  return std::nullopt;
}

std::string BoardConfig::summary() const {
  std::string out;
  for (const auto& d : devices) {
    if (!out.empty()) out += ", ";
    out += d.kind() == DeviceKind::other ? "type " + std::to_string(d.type) : std::string(to_string(d.kind()));
    out += " " + d.name;
  }
  return out.empty() ? "no devices" : out;
}

std::optional<BoardConfig> parse_board_config(std::string_view text, std::string* why) {
  BoardConfig c;
  std::size_t entry = 0;
  while (!text.empty()) {
    const auto colon = text.find(':');
    const std::string_view item = text.substr(0, colon);
    ++entry;
    auto fail = [&](const std::string& w) -> std::optional<BoardConfig> {
      if (why) *why = "entry " + std::to_string(entry) + " '" + std::string(item) + ":': " + w;
      return std::nullopt;
    };
    if (colon == std::string_view::npos) return fail("not ended by ':'");
    text.remove_prefix(colon + 1);
    const auto parts = split_dots(item);
    auto type = to_int(parts[0]);
    if (!type || !small_number(parts[0]) || *type == 0) return fail("the type is not a number 1..255");
    BoardDevice d;
    d.type = *type;
    auto fields = field_count(d.type);
    if (!fields) {  // a type this build does not know: kept, name = everything after the type
      d.name = join(parts, 1);
      c.devices.push_back(std::move(d));
      continue;
    }
    std::size_t n = *fields;
    // A stepper's profile id is there when a number and a name follow the eight fields.
    if (d.type == kTypeStepper && parts.size() >= 1 + n + 2 && small_number(parts[1 + n])) ++n;
    if (parts.size() < 1 + n + 1) return fail("has " + std::to_string(parts.size() - 1) + " fields, expected " + std::to_string(n) + " and a name");
    for (std::size_t i = 1; i <= n; ++i) {
      if (d.type != kTypeCustomDevice && !small_number(parts[i]))
        return fail("field " + std::to_string(i) + " '" + std::string(parts[i]) + "' is not a number 0..255");
      d.fields.emplace_back(parts[i]);
    }
    d.name = join(parts, 1 + n);
    c.devices.push_back(std::move(d));
  }
  return c;
}

std::vector<std::string> config_chunks(const BoardConfig& c, std::size_t max_chunk) {
  std::vector<std::string> out;
  std::string chunk;
  for (const auto& d : c.devices) {
    const auto t = d.text();
    if (!chunk.empty() && chunk.size() + t.size() > max_chunk) {
      out.push_back(std::move(chunk));
      chunk.clear();
    }
    chunk += t;
  }
  if (!chunk.empty()) out.push_back(std::move(chunk));
  return out;
}

bool valid_device_name(std::string_view name, std::string* why) {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (name.empty()) return fail("a device name cannot be empty");
  if (name.size() > 32) return fail("'" + std::string(name) + "' is longer than 32 characters");
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7E) return fail("'" + std::string(name) + "' has a character that is not printable ASCII");
    if (std::string_view(".:,;/|").find(c) != std::string_view::npos)
      return fail("'" + std::string(name) + "' has '" + std::string(1, c) +
                  "': the board's config and protocol use . : , ; / | as separators");
  }
  return true;
}

std::optional<int> analog_pin(std::string_view board_type, int n) {
  if (n < 0) return std::nullopt;
  if (board_type == "MobiFlight Mega" && n <= 15) return 54 + n;
  if ((board_type == "MobiFlight Uno" || board_type == "MobiFlight Nano") && n <= 7) return 14 + n;
  if (board_type == "MobiFlight Micro" && n <= 5) return 18 + n;
  if ((board_type == "MobiFlight RaspiPico" || board_type == "MobiFlight RaspiPico2") && n <= 2) return 26 + n;
  return std::nullopt;
}

std::optional<std::size_t> config_capacity(std::string_view board_type) {
  if (board_type == "MobiFlight Mega" || board_type == "MobiFlight RaspiPico" || board_type == "MobiFlight RaspiPico2")
    return 1496;
  if (board_type == "MobiFlight Micro") return 440;
  if (board_type == "MobiFlight Uno" || board_type == "MobiFlight Nano") return 286;
  return std::nullopt;
}

}  // namespace pb::mobiflight
