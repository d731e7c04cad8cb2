#include "drivers/mobiflight/mobiflight_settings.hpp"

#include <charconv>
#include <map>
#include <set>

#include "config/device_section.hpp"
#include "config/reconnect_setting.hpp"
#include "config/yaml_reader.hpp"
#include "drivers/mobiflight/protocol.hpp"

namespace pb::mobiflight {

namespace {

const std::vector<std::string> kKinds = {"button", "encoder", "analog", "output", "servo", "stepper",
                                         "segment", "lcd", "outputshifter", "inputshifter", "diginmux"};

std::string kinds_text() {
  std::string out;
  for (const auto& k : kKinds) out += (out.empty() ? "" : ", ") + k;
  return out;
}

// A pin: 0..255, or A0..A15 (a board's analog pins, numbered per board type).
std::optional<EntryField> read_pin(const YAML::Node& n, config::MapReader& r, const std::string& what) {
  if (!n.IsScalar()) {
    r.error_at(n, what + ": expected a pin number 0..255 or A0..A15");
    return std::nullopt;
  }
  const std::string s = n.Scalar();
  if (!s.empty() && (s[0] == 'A' || s[0] == 'a')) {
    int v = -1;
    auto [end, ec] = std::from_chars(s.data() + 1, s.data() + s.size(), v);
    if (s.size() > 1 && ec == std::errc() && end == s.data() + s.size() && v >= 0 && v <= 15) return EntryField{0, v};
  } else {
    int v = -1;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (!s.empty() && ec == std::errc() && end == s.data() + s.size() && v >= 0 && v <= 255) return EntryField{v, -1};
  }
  r.error_at(n, what + ": expected a pin number 0..255 or A0..A15, got '" + s + "'");
  return std::nullopt;
}

std::optional<EntryField> pin_key(config::MapReader& r, std::string_view key, config::Need need = config::Need::required) {
  auto n = r.node(key, need);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  return read_pin(n, r, r.key_path(key));
}

// `pins: [a, b, ...]` with exactly one of `counts` entries.
std::optional<std::vector<EntryField>> pin_list(config::MapReader& r, std::initializer_list<std::size_t> counts,
                                                const std::string& shape) {
  auto n = r.node("pins", config::Need::required);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  bool size_ok = false;
  if (n.IsSequence())
    for (auto c : counts) size_ok = size_ok || n.size() == c;
  if (!size_ok) {
    r.error("pins", "expected " + shape);
    return std::nullopt;
  }
  std::vector<EntryField> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    auto p = read_pin(n[i], r, r.key_path("pins") + "[" + std::to_string(i) + "]");
    if (!p) return std::nullopt;
    out.push_back(*p);
  }
  return out;
}

EntryField num(long long v) { return EntryField{static_cast<int>(v), -1}; }

std::optional<BoardEntry> read_entry(const YAML::Node& node, std::size_t index, config::MapReader& device) {
  const std::string path = device.key_path("board") + "[" + std::to_string(index) + "]";
  config::MapReader r(node, device.file(), device.diags(), path);
  if (!r.valid()) return std::nullopt;
  std::vector<std::string> present;
  for (const auto& k : kKinds)
    if (r.has(k)) present.push_back(k);
  if (present.empty()) {
    // An unknown first key is likely a typo of a kind: say which.
    std::string first;
    if (node.IsMap() && node.begin() != node.end() && node.begin()->first.IsScalar()) first = node.begin()->first.Scalar();
    r.error_at(node, path + ": a board entry starts with its kind and name, e.g. { button: Btn1, pin: 22 }; kinds: " +
                         kinds_text() + (first.empty() ? "" : config::did_you_mean(first, kKinds)));
    return std::nullopt;
  }
  if (present.size() > 1) {
    auto scalar = [&](const std::string& k) { return node[k].IsScalar() ? " " + node[k].Scalar() : std::string(); };
    r.error(present[1], "an entry is one device, but it names " + present[0] + scalar(present[0]) + " and " + present[1] +
                            scalar(present[1]) + " (give each its own entry)");
    return std::nullopt;
  }
  const std::string kind = present[0];
  BoardEntry e;
  e.pos = r.where();
  if (auto name = r.string(kind, config::Need::required)) {
    std::string why;
    if (!valid_device_name(*name, &why)) r.error(kind, why);
    e.name = *name;
  }
  const auto errors = r.diags().error_count();
  auto take = [&](std::optional<EntryField> f) {
    e.fields.push_back(f.value_or(EntryField{}));
  };
  if (kind == "button") {
    e.type = kTypeButton;
    take(pin_key(r, "pin"));
  } else if (kind == "output") {
    e.type = kTypeOutput;
    take(pin_key(r, "pin"));
  } else if (kind == "servo") {
    e.type = kTypeServo;
    take(pin_key(r, "pin"));
  } else if (kind == "encoder") {
    e.type = kTypeEncoder;
    auto pins = pin_list(r, {2}, "the two pins [a, b]");
    e.fields = pins.value_or(std::vector<EntryField>(2));
    e.fields.push_back(num(r.integer("type", config::Need::optional, 0, 4).value_or(0)));
  } else if (kind == "analog") {
    const bool pullup = r.boolean("pullup").value_or(false);
    e.type = pullup ? kTypeAnalogInputDeprecated : kTypeAnalogInput;
    take(pin_key(r, "pin"));
    e.fields.push_back(num(r.integer("sensitivity", config::Need::optional, 0, 255).value_or(5)));
  } else if (kind == "stepper") {
    e.type = kTypeStepper;
    auto pins = pin_list(r, {2, 4}, "[pin1, pin2, pin3, pin4] (a 4-wire motor) or [step, dir] (a driver)");
    const std::size_t count = pins ? pins->size() : 4;
    std::string mode = count == 2 ? "driver" : "full";
    if (auto m = r.choice("mode", {"full", "half", "driver"})) mode = *m;
    if (pins && ((mode == "driver") != (count == 2)))
      r.error("mode", mode == "driver" ? "mode driver takes two pins: [step, dir]" : "mode " + mode + " takes four pins");
    std::vector<EntryField> p = pins.value_or(std::vector<EntryField>(4));
    p.resize(4);  // a driver's pins 3 and 4 are unused (0)
    e.fields = p;
    take(r.has("home") ? pin_key(r, "home") : std::optional<EntryField>(EntryField{}));
    e.fields.push_back(num(mode == "full" ? 0 : mode == "half" ? 1 : 2));
    e.fields.push_back(num(r.integer("backlash", config::Need::optional, 0, 127).value_or(0)));
    e.fields.push_back(num(r.boolean("idle_off").value_or(false) ? 1 : 0));
    e.fields.push_back(num(0));  // the connector's profile id (unused by the firmware)
    if (auto v = r.integer("speed", config::Need::optional, 1, 65535)) e.speed = static_cast<int>(*v);
    if (auto v = r.integer("accel", config::Need::optional, 1, 65535)) e.accel = static_cast<int>(*v);
  } else if (kind == "segment") {
    e.type = kTypeLedSegmentMulti;
    const std::string chip = r.choice("chip", {"max7219", "tm1637"}).value_or("max7219");
    e.modules = static_cast<int>(r.integer("modules", config::Need::optional, 1, 8).value_or(1));
    const int most = chip == "max7219" ? 8 : 6;
    e.digits = static_cast<int>(r.integer("digits", config::Need::optional, 1, most).value_or(chip == "max7219" ? 8 : 4));
    if (chip == "tm1637" && e.modules != 1) r.error("modules", "a TM1637 is one module (4 or 6 digits)");
    int chip_type = 0;
    if (chip == "tm1637") chip_type = e.digits <= 4 ? 253 : 254;
    auto pins = r.map("pins", config::Need::required);
    std::optional<EntryField> data, clk, cs;
    if (pins.valid()) {
      data = pin_key(pins, "data");
      clk = pin_key(pins, "clk");
      cs = chip == "max7219" ? pin_key(pins, "cs") : pin_key(pins, "cs", config::Need::optional);
      pins.finish();
    }
    e.fields = {num(chip_type), data.value_or(EntryField{}), cs.value_or(EntryField{}), clk.value_or(EntryField{}),
                num(r.integer("brightness", config::Need::optional, 0, 16).value_or(15)), num(e.modules)};
  } else if (kind == "lcd") {
    e.type = kTypeLcdDisplayI2C;
    const auto address = r.integer("address", config::Need::required, 0x03, 0x77).value_or(0x27);
    const auto columns = r.integer("columns", config::Need::required, 1, 40).value_or(16);
    const auto lines = r.integer("lines", config::Need::required, 1, 4).value_or(2);
    // The firmware takes the whole screen in one command of at most kMaxCommandBytes.
    const long long room = static_cast<long long>(kMaxCommandBytes) - 5;  // "25,N," before the text
    if (columns * lines > room)
      r.error("columns", "a " + std::to_string(columns) + "x" + std::to_string(lines) + " LCD takes " +
                             std::to_string(columns * lines) + " characters per update; the firmware's 96-byte command buffer takes at most " +
                             std::to_string(room) + " (e.g. 20x4)");
    e.fields = {num(address), num(columns), num(lines)};
  } else if (kind == "outputshifter" || kind == "inputshifter") {
    e.type = kind == "outputshifter" ? kTypeOutputShifter : kTypeInputShifter;
    auto pins = r.map("pins", config::Need::required);
    std::optional<EntryField> latch, clock, data;
    if (pins.valid()) {
      latch = pin_key(pins, "latch");
      clock = pin_key(pins, "clock");
      data = pin_key(pins, "data");
      pins.finish();
    }
    e.modules = static_cast<int>(r.integer("modules", config::Need::optional, 1, 8).value_or(1));
    e.fields = {latch.value_or(EntryField{}), clock.value_or(EntryField{}), data.value_or(EntryField{}), num(e.modules)};
  } else if (kind == "diginmux") {
    e.type = kTypeDigInMux;
    auto pins = r.map("pins", config::Need::required);
    std::optional<EntryField> data;
    std::vector<EntryField> select(4);
    if (pins.valid()) {
      data = pin_key(pins, "data");
      auto sel = pins.node("select", config::Need::required);
      if (sel.IsDefined() && !(sel.IsSequence() && sel.size() == 4)) {
        pins.error("select", "expected the four select pins [s0, s1, s2, s3]");
      } else if (sel.IsDefined()) {
        for (std::size_t i = 0; i < 4; ++i)
          select[i] = read_pin(sel[i], pins, pins.key_path("select") + "[" + std::to_string(i) + "]").value_or(EntryField{});
      }
      pins.finish();
    }
    const auto channels = r.integer("channels", config::Need::optional, 8, 16).value_or(16);
    if (channels != 8 && channels != 16) r.error("channels", "a digital input multiplexer has 8 or 16 channels");
    e.fields = {data.value_or(EntryField{}), select[0], select[1], select[2], select[3], num(channels == 8 ? 1 : 2)};
  }
  r.finish();
  if (r.diags().error_count() != errors) return std::nullopt;
  return e;
}

std::string pin_text(const EntryField& f) { return f.analog >= 0 ? "A" + std::to_string(f.analog) : std::to_string(f.number); }

// The fields of an entry that are pins (the others are counts, types, brightness...).
std::vector<std::size_t> pin_fields(const BoardEntry& e) {
  switch (e.type) {
    case kTypeButton:
    case kTypeOutput:
    case kTypeServo:
    case kTypeAnalogInput:
    case kTypeAnalogInputDeprecated: return {0};
    case kTypeEncoder: return {0, 1};
    case kTypeStepper: {
      std::vector<std::size_t> out = {0, 1};
      if (e.fields.size() > 5 && e.fields[5].number != 2) out.insert(out.end(), {2, 3});
      if (e.fields.size() > 4 && (e.fields[4].number != 0 || e.fields[4].analog >= 0)) out.push_back(4);
      return out;
    }
    case kTypeLedSegmentMulti: return e.fields.size() > 0 && e.fields[0].number == 0 ? std::vector<std::size_t>{1, 2, 3}
                                                                                      : std::vector<std::size_t>{1, 3};
    case kTypeOutputShifter:
    case kTypeInputShifter: return {0, 1, 2};
    case kTypeDigInMux: return {0};  // select pins are shared by every multiplexer
    default: return {};
  }
}

void check_entries(const std::vector<BoardEntry>& entries, config::MapReader& device) {
  std::map<std::pair<std::string, std::string>, const BoardEntry*> names;  // (kind, name)
  std::map<std::string, std::string> pins;                                   // "22" -> "button Btn1"
  for (const auto& e : entries) {
    const std::string kind = to_string(kind_of(e.type));
    auto [it, fresh] = names.emplace(std::make_pair(kind, e.name), &e);
    if (!fresh)
      device.diags().error(e.pos, device.key_path("board") + ": two " + kind + " devices named '" + e.name +
                                      "' (line " + std::to_string(it->second->pos.line) + "); channels name them by kind and name");
    for (auto f : pin_fields(e)) {
      if (f >= e.fields.size()) continue;
      const std::string p = pin_text(e.fields[f]);
      const std::string who = kind + " " + e.name;
      auto [pit, free] = pins.emplace(p, who);
      if (!free && pit->second != who)
        device.diags().error(e.pos, device.key_path("board") + ": pin " + p + " of " + who + " is already used by " + pit->second);
    }
  }
}

const config::KeyTable& match_keys() {
  static const config::KeyTable t{
      .id = "mobiflight_match",
      .doc = "which board, by the serial its firmware reports",
      .keys = {{.name = "serial", .type = config::KeyType::string,
                .doc = "the board's MobiFlight serial, e.g. SN-CB1-568 (`panelbridge devices` lists it)",
                .required = true}}};
  return t;
}

}  // namespace

const config::KeyTable& mobiflight_keys() {
  static const config::KeyTable t{
      .id = "mobiflight_device",
      .family = "mobiflight",
      .doc = "an Arduino board running the MobiFlight firmware (USB serial, CmdMessenger)",
      .keys = {
          {.name = "port", .type = config::KeyType::string,
           .doc = "its serial port (/dev/serial/by-id/usb-Arduino_...-if00 or /dev/ttyACM0)"},
          {.name = "match", .type = config::KeyType::table, .doc = "or the board by its serial (instead of port)",
           .sub = &match_keys()},
          {.name = "board", .type = config::KeyType::custom,
           .doc = "the devices on the board ({ button: N, pin }, { encoder: N, pins: [a, b] }, ...; see "
                  "drivers/mobiflight/README.md); uploaded when it differs; absent: the board's own config",
           .schema = R"j({"type": "array", "items": {"type": "object"}})j"},
          config::reconnect_key(),
          config::reconnect_ms_key(),
      }};
  return t;
}

namespace {

// Every key of the section into `s`, and the checks across keys; read_section() keeps `s`
// only if this said no error.
void read_mobiflight(config::MapReader& device, MobiFlightSettings& s) {
  auto& diags = device.diags();
  if (auto v = device.string("port")) {
    if (v->empty() || v->front() != '/')
      device.error("port", "expected a device path, e.g. /dev/serial/by-id/usb-Arduino_...-if00 or /dev/ttyACM0");
    s.port = *v;
  }
  if (device.has("match")) {
    auto m = device.map("match");
    if (m.valid()) {
      if (auto serial = m.string("serial", config::Need::required)) {
        if (serial->empty()) m.error("serial", "expected the board's MobiFlight serial, e.g. SN-CB1-568 (`panelbridge devices` lists it)");
        s.match_serial = *serial;
      }
      m.finish();
    }
    if (s.port) device.error("match", "names the board by its serial; with `port:` the port names it (keep one of them)");
  }
  if (!s.port && !device.has("match"))
    diags.error(device.where(), device.path() + ": a mobiflight device needs `port:` (its /dev/serial/by-id path) or "
                                                 "`match: { serial: SN-... }`; `panelbridge devices` lists both");
  config::read_reconnect(device, s.reconnect);
  if (device.has("board")) {
    auto list = device.node("board");
    if (!list.IsSequence()) {
      device.error("board", "expected a list of devices, e.g. - { button: Btn1, pin: 22 }");
    } else {
      std::vector<BoardEntry> entries;
      bool ok = true;
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (auto e = read_entry(list[i], i, device)) entries.push_back(std::move(*e));
        else ok = false;
      }
      if (ok) check_entries(entries, device);
      s.board = std::move(entries);
    }
  }
  device.finish();
}

}  // namespace

std::optional<MobiFlightSettings> parse_mobiflight_settings(config::MapReader& device) {
  return config::read_section(device, mobiflight_keys(), read_mobiflight);
}

std::optional<BoardConfig> desired_config(const std::vector<BoardEntry>& entries, std::string_view board_type,
                                          std::string* why) {
  BoardConfig c;
  for (const auto& e : entries) {
    BoardDevice d;
    d.type = e.type;
    d.name = e.name;
    for (const auto& f : e.fields) {
      int n = f.number;
      if (f.analog >= 0) {
        auto p = analog_pin(board_type, f.analog);
        if (!p) {
          if (why)
            *why = std::string(to_string(kind_of(e.type))) + " " + e.name + " (line " + std::to_string(e.pos.line) +
                   "): pin A" + std::to_string(f.analog) + " is not on a '" + std::string(board_type) +
                   "' board; give its pin number";
          return std::nullopt;
        }
        n = *p;
      }
      d.fields.push_back(std::to_string(n));
    }
    c.devices.push_back(std::move(d));
  }
  if (auto cap = config_capacity(board_type); cap && c.text().size() + 1 >= *cap) {
    if (why)
      *why = "the board: entries make a config of " + std::to_string(c.text().size()) + " characters; a '" +
             std::string(board_type) + "' keeps at most " + std::to_string(*cap - 2);
    return std::nullopt;
  }
  return c;
}

}  // namespace pb::mobiflight
