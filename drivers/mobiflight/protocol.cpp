#include "drivers/mobiflight/protocol.hpp"

#include <charconv>

namespace pb::mobiflight {

namespace {

void bare(std::string& out, int id) { CommandBuilder(out, id).end(); }

std::optional<int> integer(const std::string& s) {
  int v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

void get_info(std::string& out) { bare(out, kGetInfo); }
void get_config(std::string& out) { bare(out, kGetConfig); }
void reset_config(std::string& out) { bare(out, kResetConfig); }
void set_config(std::string& out, std::string_view chunk) { CommandBuilder(out, kSetConfig).raw(chunk).end(); }
void save_config(std::string& out) { bare(out, kSaveConfig); }
void activate_config(std::string& out) { bare(out, kActivateConfig); }
void trigger(std::string& out) { bare(out, kTrigger); }
void set_power_saving(std::string& out, bool on) { CommandBuilder(out, kSetPowerSavingMode).num(on ? 1 : 0).end(); }
void set_name(std::string& out, std::string_view name) { CommandBuilder(out, kSetName).raw(name).end(); }
void gen_new_serial(std::string& out) { bare(out, kGenNewSerial); }
void reset_board(std::string& out) { bare(out, kResetBoard); }

void set_pin(std::string& out, int index, int value) { CommandBuilder(out, kSetPin).num(index).num(value).end(); }
void set_servo(std::string& out, int index, int degrees) { CommandBuilder(out, kSetServo).num(index).num(degrees).end(); }
void set_stepper(std::string& out, int index, long position) {
  CommandBuilder(out, kSetStepper).num(index).num(position).end();
}
void reset_stepper(std::string& out, int index) { CommandBuilder(out, kResetStepper).num(index).end(); }
void set_zero_stepper(std::string& out, int index) { CommandBuilder(out, kSetZeroStepper).num(index).end(); }
void set_stepper_speed_accel(std::string& out, int index, int speed, int accel) {
  CommandBuilder(out, kSetStepperSpeedAccel).num(index).num(speed).num(accel).end();
}
void set_module(std::string& out, int index, int submodule, std::string_view glyphs, int points, int mask) {
  CommandBuilder(out, kSetModule).num(index).num(submodule).raw(glyphs).num(points).num(mask).end();
}
void set_module_brightness(std::string& out, int index, int submodule, int brightness) {
  CommandBuilder(out, kSetModuleBrightness).num(index).num(submodule).num(brightness).end();
}
void set_module_single_segment(std::string& out, int index, int submodule, std::string_view segments, bool on) {
  CommandBuilder(out, kSetModuleSingleSegment).num(index).num(submodule).raw(segments).num(on ? 1 : 0).end();
}
void set_lcd(std::string& out, int index, std::string_view text) {
  CommandBuilder(out, kSetLcdDisplayI2C).num(index).escaped(text).end();
}
void set_shift_register_pins(std::string& out, int index, std::string_view pins, bool on) {
  CommandBuilder(out, kSetShiftRegisterPins).num(index).raw(pins).num(on ? 1 : 0).end();
}

std::optional<Event> parse_event(const Message& m, std::string* why) {
  auto fail = [&](const std::string& w) -> std::optional<Event> {
    if (why) *why = w;
    return std::nullopt;
  };
  const auto& a = m.args;
  auto need = [&](std::size_t n, const char* shape) -> bool {
    if (a.size() == n) return true;
    if (why)
      *why = "command " + std::to_string(m.id) + " has " + std::to_string(a.size()) + " arguments, expected " +
             std::to_string(n) + " (" + shape + ")";
    return false;
  };
  switch (m.id) {
    case kInfo: return InfoEvent{a};
    case kStatus: return StatusEvent{a.empty() ? std::string() : a.front()};
    case kConfigSaved: return ConfigSavedEvent{};
    case kConfigActivated: return ConfigActivatedEvent{};
    case kRetriggerDone: return RetriggerDoneEvent{};
    case kDebug: return DebugEvent{a.empty() ? std::string() : a.front()};
    case kButtonChange: {
      if (!need(2, "NAME,0|1")) return std::nullopt;
      auto v = integer(a[1]);
      if (!v || (*v != 0 && *v != 1)) return fail("button event: state '" + a[1] + "' is not 0 (pressed) or 1 (released)");
      return ButtonEvent{a[0], *v == 0};
    }
    case kEncoderChange: {
      if (!need(2, "NAME,0..3")) return std::nullopt;
      auto v = integer(a[1]);
      if (!v || *v < 0 || *v > 3) return fail("encoder event: turn '" + a[1] + "' is not 0..3");
      const auto t = static_cast<EncoderTurn>(*v);
      const bool right = t == EncoderTurn::right || t == EncoderTurn::right_fast;
      return EncoderEvent{a[0], right ? 1 : -1, t == EncoderTurn::left_fast || t == EncoderTurn::right_fast};
    }
    case kAnalogChange: {
      if (!need(2, "NAME,0..1023")) return std::nullopt;
      auto v = integer(a[1]);
      if (!v || *v < 0 || *v > 1023) return fail("analog event: value '" + a[1] + "' is not 0..1023");
      return AnalogEvent{a[0], *v};
    }
    case kInputShifterChange:
    case kDigInMuxChange: {
      if (!need(3, "NAME,PIN,0|1")) return std::nullopt;
      auto pin = integer(a[1]);
      auto v = integer(a[2]);
      if (!pin || *pin < 0 || *pin > 255) return fail("input event: pin '" + a[1] + "' is not 0..255");
      if (!v || (*v != 0 && *v != 1)) return fail("input event: state '" + a[2] + "' is not 0 (pressed) or 1 (released)");
      if (m.id == kInputShifterChange) return InputShifterEvent{a[0], *pin, *v == 0};
      return DigInMuxEvent{a[0], *pin, *v == 0};
    }
    default:
      return fail("command " + std::to_string(m.id) + " is not one a MobiFlight board sends");
  }
}

std::optional<BoardInfo> board_info(const InfoEvent& e) {
  if (e.args.size() != 5) return std::nullopt;
  return BoardInfo{e.args[0], e.args[1], e.args[2], e.args[3], e.args[4]};
}

}  // namespace pb::mobiflight
