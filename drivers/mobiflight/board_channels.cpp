#include "drivers/mobiflight/board_channels.hpp"

#include <charconv>
#include <cstdio>

#include "drivers/mobiflight/protocol.hpp"

namespace pb::mobiflight {

namespace {

std::optional<int> small_int(std::string_view s) {
  int v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || v < 0 || v > 255) return std::nullopt;
  return v;
}

std::optional<DeviceKind> kind_named(std::string_view k) {
  for (auto kind : {DeviceKind::button, DeviceKind::encoder, DeviceKind::analog, DeviceKind::output, DeviceKind::servo,
                    DeviceKind::stepper, DeviceKind::segment, DeviceKind::lcd, DeviceKind::outputshifter,
                    DeviceKind::inputshifter, DeviceKind::diginmux})
    if (k == to_string(kind)) return kind;
  return std::nullopt;
}

const char* kInputs = "inputs: button.NAME, encoder.NAME, encoder.NAME.up|down, analog.NAME, inputshifter.NAME.PIN, diginmux.NAME.CHANNEL";
const char* kOutputs =
    "outputs: output.NAME, servo.NAME, stepper.NAME, stepper.NAME.reset|zero, segment.NAME, segment.NAME.MODULE, "
    "segment.NAME.brightness, outputshifter.NAME.PIN";
const char* kTexts = "text outputs: segment.NAME, segment.NAME.MODULE, lcd.NAME, lcd.NAME.LINE";

// Digits a 7-segment device of this config entry has per module.
int chip_digits(const BoardDevice& d) {
  if (d.type == kTypeLedSegmentMulti) {
    const int chip = d.number(0).value_or(0);
    return chip == 253 ? 4 : chip == 254 ? 6 : 8;
  }
  return 8;
}

int segment_modules(const BoardDevice& d) {
  return d.type == kTypeLedSegmentMulti ? d.number(5).value_or(1) : d.number(4).value_or(1);
}

}  // namespace

std::string ChannelSpec::channel() const {
  std::string out = std::string(to_string(kind)) + "." + name;
  switch (role) {
    case Role::up: return out + ".up";
    case Role::down: return out + ".down";
    case Role::reset: return out + ".reset";
    case Role::zero: return out + ".zero";
    case Role::brightness: return out + ".brightness";
    case Role::module:
    case Role::pin: return out + "." + std::to_string(sub);
    case Role::line: return out + "." + std::to_string(sub + 1);
    default: return out;
  }
}

std::optional<ChannelSpec> parse_channel(std::string_view channel, Binding as, std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<ChannelSpec> {
    if (why) *why = w + "; " + (as == Binding::input ? kInputs : as == Binding::output ? kOutputs : kTexts);
    return std::nullopt;
  };
  const auto dot = channel.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 >= channel.size()) return fail("expected KIND.NAME");
  auto kind = kind_named(channel.substr(0, dot));
  if (!kind) return fail("unknown kind '" + std::string(channel.substr(0, dot)) + "'");
  std::string_view rest = channel.substr(dot + 1);
  std::string_view suffix;
  if (auto d2 = rest.find('.'); d2 != std::string_view::npos) {
    suffix = rest.substr(d2 + 1);
    rest = rest.substr(0, d2);
    if (suffix.empty() || suffix.find('.') != std::string_view::npos) return fail("expected KIND.NAME or KIND.NAME.PART");
  }
  if (rest.empty()) return fail("expected KIND.NAME");
  ChannelSpec c;
  c.kind = *kind;
  c.name = std::string(rest);
  c.input = as == Binding::input;
  c.text = as == Binding::text;
  const std::string whole(channel);
  const auto k = *kind;
  auto number_suffix = [&](Role role, int offset) -> bool {
    auto n = small_int(suffix);
    if (!n || *n < offset) return false;
    c.role = role;
    c.sub = *n - offset;
    return true;
  };
  if (as == Binding::input) {
    if (k == DeviceKind::button || k == DeviceKind::analog) {
      if (suffix.empty()) return c;
    } else if (k == DeviceKind::encoder) {
      if (suffix.empty()) return c;
      if (suffix == "up" || suffix == "down") {
        c.role = suffix == "up" ? Role::up : Role::down;
        return c;
      }
    } else if (k == DeviceKind::inputshifter || k == DeviceKind::diginmux) {
      if (number_suffix(Role::pin, 0)) return c;
      return fail("'" + whole + "' needs the pin: " + std::string(to_string(k)) + "." + c.name + ".0 ..");
    }
    return fail("'" + whole + "' is not an input");
  }
  if (as == Binding::text) {
    if (k == DeviceKind::segment) {
      if (suffix.empty() || number_suffix(Role::module, 0)) {
        if (c.role == Role::value) c.role = Role::module;
        return c;
      }
    } else if (k == DeviceKind::lcd) {
      if (suffix.empty()) {
        c.role = Role::text;
        return c;
      }
      if (number_suffix(Role::line, 1)) return c;
      return fail("'" + whole + "': LCD lines are numbered from 1");
    }
    return fail("'" + whole + "' does not show text");
  }
  switch (k) {
    case DeviceKind::output:
    case DeviceKind::servo:
      if (suffix.empty()) return c;
      break;
    case DeviceKind::stepper:
      if (suffix.empty()) return c;
      if (suffix == "reset" || suffix == "zero") {
        c.role = suffix == "reset" ? Role::reset : Role::zero;
        return c;
      }
      break;
    case DeviceKind::segment:
      if (suffix.empty()) {
        c.role = Role::module;
        return c;
      }
      if (suffix == "brightness") {
        c.role = Role::brightness;
        return c;
      }
      if (number_suffix(Role::module, 0)) return c;
      break;
    case DeviceKind::outputshifter:
      if (number_suffix(Role::pin, 0)) return c;
      return fail("'" + whole + "' needs the pin: outputshifter." + c.name + ".0 ..");
    case DeviceKind::lcd: return fail("'" + whole + "' takes text: give the output a format: (or text:)");
    default: break;
  }
  return fail("'" + whole + "' is not an output");
}

bool check_channel(const ChannelSpec& c, const std::vector<BoardEntry>& entries, std::string* why) {
  std::string same_kind;
  for (const auto& e : entries) {
    if (kind_of(e.type) != c.kind) continue;
    same_kind += (same_kind.empty() ? "" : ", ") + e.name;
    if (e.name != c.name) continue;
    auto limit = [&](int n, const char* what) {
      if (c.sub < n) return true;
      if (why) *why = std::string(to_string(c.kind)) + " " + c.name + " has " + std::to_string(n) + " " + what;
      return false;
    };
    switch (c.kind) {
      case DeviceKind::segment: return c.role != Role::module || limit(e.modules, "modules (numbered from 0)");
      case DeviceKind::lcd: return c.role != Role::line || limit(e.fields.size() > 2 ? e.fields[2].number : 0, "lines (numbered from 1)");
      case DeviceKind::outputshifter:
      case DeviceKind::inputshifter: return limit(e.modules * 8, "pins (numbered from 0)");
      case DeviceKind::diginmux: return limit(e.fields.size() > 5 && e.fields[5].number == 1 ? 8 : 16, "channels (numbered from 0)");
      default: return true;
    }
  }
  if (why)
    *why = "board: has no " + std::string(to_string(c.kind)) + " named '" + c.name + "'" +
           (same_kind.empty() ? " (it has no " + std::string(to_string(c.kind)) + " at all)" : " (its " + std::string(to_string(c.kind)) + "s: " + same_kind + ")");
  return false;
}

std::optional<Placement> place(const ChannelSpec& c, const BoardConfig& config,
                               const std::optional<std::vector<BoardEntry>>& entries, std::string* why) {
  auto found = config.find(c.kind, c.name);
  if (!found) {
    if (why) *why = "the board has no " + std::string(to_string(c.kind)) + " named '" + c.name + "' (it has: " + config.summary() + ")";
    return std::nullopt;
  }
  const BoardDevice& d = *found->device;
  Placement p;
  p.index = found->index;
  switch (c.kind) {
    case DeviceKind::segment: {
      p.digits = chip_digits(d);
      p.modules = segment_modules(d);
      if (entries)
        for (const auto& e : *entries)
          if (kind_of(e.type) == DeviceKind::segment && e.name == c.name && e.digits > 0 && e.digits < p.digits) p.digits = e.digits;
      if (c.role == Role::module && c.sub >= p.modules) {
        if (why) *why = "segment " + c.name + " has " + std::to_string(p.modules) + " modules on the board";
        return std::nullopt;
      }
      break;
    }
    case DeviceKind::lcd:
      p.columns = d.number(1).value_or(0);
      p.lines = d.number(2).value_or(0);
      if (c.role == Role::line && c.sub >= p.lines) {
        if (why) *why = "lcd " + c.name + " has " + std::to_string(p.lines) + " lines on the board";
        return std::nullopt;
      }
      if (static_cast<std::size_t>(p.columns * p.lines) + 5 > kMaxCommandBytes) {
        if (why) *why = "lcd " + c.name + " (" + std::to_string(p.columns) + "x" + std::to_string(p.lines) +
                        ") needs more characters per update than the firmware's command buffer takes";
        return std::nullopt;
      }
      break;
    case DeviceKind::outputshifter:
    case DeviceKind::inputshifter:
      p.modules = d.number(3).value_or(1);
      p.width = p.modules * 8;
      break;
    case DeviceKind::diginmux: p.width = d.number(5).value_or(2) == 1 ? 8 : 16; break;
    default: break;
  }
  if ((c.kind == DeviceKind::outputshifter || c.kind == DeviceKind::inputshifter || c.kind == DeviceKind::diginmux) &&
      c.sub >= p.width) {
    if (why) *why = std::string(to_string(c.kind)) + " " + c.name + " has " + std::to_string(p.width) + " pins on the board";
    return std::nullopt;
  }
  return p;
}

std::vector<OfferedChannel> offered_channels(const BoardConfig& config) {
  std::vector<OfferedChannel> out;
  for (const auto& d : config.devices) {
    const std::string n = d.name;
    switch (d.kind()) {
      case DeviceKind::button: out.push_back({"button." + n, true, "1 pressed, 0 released"}); break;
      case DeviceKind::encoder:
        out.push_back({"encoder." + n, true, "detents, signed"});
        out.push_back({"encoder." + n + ".up", true, "pulse per detent"});
        out.push_back({"encoder." + n + ".down", true, "pulse per detent"});
        break;
      case DeviceKind::analog: out.push_back({"analog." + n, true, "0..1023"}); break;
      case DeviceKind::output: out.push_back({"output." + n, false, "0..1 (PWM between)"}); break;
      case DeviceKind::servo: out.push_back({"servo." + n, false, "degrees 0..180"}); break;
      case DeviceKind::stepper:
        out.push_back({"stepper." + n, false, "steps"});
        out.push_back({"stepper." + n + ".reset", false, "rise to 1: home"});
        out.push_back({"stepper." + n + ".zero", false, "rise to 1: here is 0"});
        break;
      case DeviceKind::segment:
        out.push_back({"segment." + n, false, std::to_string(chip_digits(d)) + " digits: a number or text"});
        out.push_back({"segment." + n + ".brightness", false, "0..1 (0 off)"});
        break;
      case DeviceKind::lcd:
        out.push_back({"lcd." + n, false, std::to_string(d.number(1).value_or(0)) + "x" + std::to_string(d.number(2).value_or(0)) + " text"});
        break;
      case DeviceKind::outputshifter:
        out.push_back({"outputshifter." + n + ".0.." + std::to_string(d.number(3).value_or(1) * 8 - 1), false, "0/1"});
        break;
      case DeviceKind::inputshifter:
        out.push_back({"inputshifter." + n + ".0.." + std::to_string(d.number(3).value_or(1) * 8 - 1), true, "1 pressed"});
        break;
      case DeviceKind::diginmux:
        out.push_back({"diginmux." + n + ".0.." + std::to_string(d.number(5).value_or(2) == 1 ? 7 : 15), true, "1 pressed"});
        break;
      case DeviceKind::other: break;
    }
  }
  return out;
}

std::string board_entry_yaml(const BoardDevice& d) {
  auto f = [&](std::size_t i) { return i < d.fields.size() ? d.fields[i] : std::string("0"); };
  const std::string n = d.name;
  switch (d.type) {
    case kTypeButton: return "{ button: " + n + ", pin: " + f(0) + " }";
    case kTypeOutput: return "{ output: " + n + ", pin: " + f(0) + " }";
    case kTypeServo: return "{ servo: " + n + ", pin: " + f(0) + " }";
    case kTypeEncoder: return "{ encoder: " + n + ", pins: [" + f(0) + ", " + f(1) + "], type: " + f(2) + " }";
    case kTypeEncoderSingleDetent: return "{ encoder: " + n + ", pins: [" + f(0) + ", " + f(1) + "] }";
    case kTypeAnalogInput: return "{ analog: " + n + ", pin: " + f(0) + ", sensitivity: " + f(1) + " }";
    case kTypeAnalogInputDeprecated: return "{ analog: " + n + ", pin: " + f(0) + ", sensitivity: " + f(1) + ", pullup: true }";
    case kTypeStepper: {
      const std::string mode = f(5) == "1" ? "half" : f(5) == "2" ? "driver" : "full";
      std::string s = "{ stepper: " + n + ", pins: [" + f(0) + ", " + f(1) + (mode == "driver" ? "" : ", " + f(2) + ", " + f(3)) + "]";
      if (f(4) != "0") s += ", home: " + f(4);
      if (mode == "half") s += ", mode: half";
      if (f(6) != "0") s += ", backlash: " + f(6);
      if (f(7) == "1") s += ", idle_off: true";
      return s + " }";
    }
    case kTypeStepperDeprecated1:
    case kTypeStepperDeprecated2:
      return "{ stepper: " + n + ", pins: [" + f(0) + ", " + f(1) + ", " + f(2) + ", " + f(3) + "]" +
             (d.type == kTypeStepperDeprecated2 && f(4) != "0" ? ", home: " + f(4) : "") + " }";
    case kTypeLedSegmentMulti:
    case kTypeLedSegmentDeprecated: {
      const std::size_t o = d.type == kTypeLedSegmentMulti ? 1 : 0;
      const bool tm = d.type == kTypeLedSegmentMulti && f(0) != "0";
      std::string s = "{ segment: " + n + ", pins: { data: " + f(o) + ", clk: " + f(o + 2) + (tm ? "" : ", cs: " + f(o + 1)) + " }";
      if (tm) s += ", chip: tm1637, digits: " + std::string(f(0) == "253" ? "4" : "6");
      s += ", brightness: " + f(o + 3);
      if (f(o + 4) != "1") s += ", modules: " + f(o + 4);
      return s + " }";
    }
    case kTypeLcdDisplayI2C: {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(d.number(0).value_or(0)));
      return "{ lcd: " + n + ", address: " + hex + ", columns: " + f(1) + ", lines: " + f(2) + " }";
    }
    case kTypeOutputShifter:
    case kTypeInputShifter:
      return std::string("{ ") + (d.type == kTypeOutputShifter ? "outputshifter: " : "inputshifter: ") + n +
             ", pins: { latch: " + f(0) + ", clock: " + f(1) + ", data: " + f(2) + " }, modules: " + f(3) + " }";
    case kTypeDigInMux:
      return "{ diginmux: " + n + ", pins: { data: " + f(0) + ", select: [" + f(1) + ", " + f(2) + ", " + f(3) + ", " + f(4) +
             "] }, channels: " + (f(5) == "1" ? "8" : "16") + " }";
    default: return "# type " + std::to_string(d.type) + " '" + d.text() + "' (no board: form; keep the board's config)";
  }
}

}  // namespace pb::mobiflight
