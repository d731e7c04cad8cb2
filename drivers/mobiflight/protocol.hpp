#pragma once
// The MobiFlight firmware's commands (release 3.1.1: the enum of firmware/src/commandmessenger.h)
// as a connector uses them, and the events the board sends, from and to CmdMessenger messages.
//
// Host -> board (devices are addressed by their index among the devices of their kind in the
// board's config, in config order, not by pin):
//   identify       kGetInfo "9;"        -> kInfo "10,TYPE,NAME,SERIAL,FIRMWARE,CORE;"
//   config         kGetConfig "12;"     -> kInfo "10,CONFIG;" (the board sends no input event
//                                          before it was asked for its config)
//                  kResetConfig "13;"   -> kStatus "5,OK;"
//                  kSetConfig "11,CHUNK;" -> kStatus "5,LENGTH;" (or "5,-1;": it does not fit)
//                  kSaveConfig "14;"    -> kConfigSaved "15,OK;"
//                  kActivateConfig "16;" -> kConfigActivated "17,OK;" (also sent once after boot)
//   inputs         kTrigger "23;"       -> every button/shifter/mux state and analog value, then
//                                          kRetriggerDone "34;"
//   outputs        kSetPin "2,I,0..255;", kSetServo "4,I,DEGREES;", kSetStepper "3,I,POS;",
//                  kResetStepper "21,I;", kSetZeroStepper "22,I;",
//                  kSetStepperSpeedAccel "31,I,SPEED,ACCEL;",
//                  kSetModule "1,I,SUB,GLYPHS,POINTS,MASK;", kSetModuleBrightness "26,I,SUB,0..16;",
//                  kSetModuleSingleSegment "33,I,SUB,SEGMENTS,0|1;",
//                  kSetLcdDisplayI2C "25,I,TEXT;", kSetShiftRegisterPins "27,I,PINS,0|1;"
//   other          kSetPowerSavingMode "18,0|1;" (the firmware turns its outputs off 15 minutes
//                  after the last one with 0), kSetName, kGenNewSerial, kResetBoard.
//   unknown id     -> kStatus "5,n/a;" (the '/' is CmdMessenger's escape: it reads "na")
// Board -> host events:
//   kButtonChange "7,NAME,0|1;" (0 pressed, 1 released), kEncoderChange "6,NAME,0..3;" (0 left,
//   1 left fast, 2 right, 3 right fast), kAnalogChange "28,NAME,0..1023;",
//   kInputShifterChange "29,NAME,PIN,0|1;", kDigInMuxChange "30,NAME,CHANNEL,0|1;" (0 pressed),
//   kStatus "5,TEXT;" (also the board's own complaints: "DeviceBuffer Overflow!", ...),
//   kDebug "255,TEXT;".
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "drivers/mobiflight/cmd_messenger.hpp"

namespace pb::mobiflight {

enum Command : int {
  kInitModule = 0,
  kSetModule = 1,
  kSetPin = 2,
  kSetStepper = 3,
  kSetServo = 4,
  kStatus = 5,
  kEncoderChange = 6,
  kButtonChange = 7,
  kStepperChange = 8,
  kGetInfo = 9,
  kInfo = 10,
  kSetConfig = 11,
  kGetConfig = 12,
  kResetConfig = 13,
  kSaveConfig = 14,
  kConfigSaved = 15,
  kActivateConfig = 16,
  kConfigActivated = 17,
  kSetPowerSavingMode = 18,
  kSetName = 19,
  kGenNewSerial = 20,
  kResetStepper = 21,
  kSetZeroStepper = 22,
  kTrigger = 23,
  kResetBoard = 24,
  kSetLcdDisplayI2C = 25,
  kSetModuleBrightness = 26,
  kSetShiftRegisterPins = 27,
  kAnalogChange = 28,
  kInputShifterChange = 29,
  kDigInMuxChange = 30,
  kSetStepperSpeedAccel = 31,
  kSetCustomDevice = 32,
  kSetModuleSingleSegment = 33,
  kRetriggerDone = 34,
  kDebug = 255,
};

// The firmware's receive buffer (MESSENGERBUFFERSIZE 96) keeps at most this many bytes of a
// command before its ';' (a longer one is cut and its tail taken for another command).
inline constexpr std::size_t kMaxCommandBytes = 94;

// ---- host -> board: each appends one command to `out` ----
void get_info(std::string& out);
void get_config(std::string& out);
void reset_config(std::string& out);
void set_config(std::string& out, std::string_view chunk);
void save_config(std::string& out);
void activate_config(std::string& out);
void trigger(std::string& out);
void set_power_saving(std::string& out, bool on);
void set_name(std::string& out, std::string_view name);
void gen_new_serial(std::string& out);
void reset_board(std::string& out);
void set_pin(std::string& out, int index, int value);  // 0..255
void set_servo(std::string& out, int index, int degrees);
void set_stepper(std::string& out, int index, long position);
void reset_stepper(std::string& out, int index);
void set_zero_stepper(std::string& out, int index);
void set_stepper_speed_accel(std::string& out, int index, int speed, int accel);
// glyphs: one character per digit in `mask` (highest digit first); points: bit d = point of digit d.
void set_module(std::string& out, int index, int submodule, std::string_view glyphs, int points, int mask);
void set_module_brightness(std::string& out, int index, int submodule, int brightness);  // 0 off, 1..16
void set_module_single_segment(std::string& out, int index, int submodule, std::string_view segments, bool on);
void set_lcd(std::string& out, int index, std::string_view text);  // escaped
void set_shift_register_pins(std::string& out, int index, std::string_view pins, bool on);

// ---- board -> host ----
struct BoardInfo {
  std::string type, name, serial, firmware, core;
  bool operator==(const BoardInfo&) const = default;
};

enum class EncoderTurn : std::uint8_t { left = 0, left_fast = 1, right = 2, right_fast = 3 };

struct InfoEvent {  // kInfo: the answer to kGetInfo (5 args), kGetConfig (0 or 1) or kGenNewSerial (1)
  std::vector<std::string> args;
};
struct StatusEvent {
  std::string text;  // "OK", a number, "na" (unknown command), or a complaint
};
struct ConfigSavedEvent {};
struct ConfigActivatedEvent {};
struct RetriggerDoneEvent {};
struct ButtonEvent {
  std::string name;
  bool pressed = false;
};
struct EncoderEvent {
  std::string name;
  int detents = 0;  // +1 right (clockwise), -1 left
  bool fast = false;
};
struct AnalogEvent {
  std::string name;
  int value = 0;  // 0..1023
};
struct InputShifterEvent {
  std::string name;
  int pin = 0;
  bool pressed = false;
};
struct DigInMuxEvent {
  std::string name;
  int channel = 0;
  bool pressed = false;
};
struct DebugEvent {
  std::string text;
};

using Event = std::variant<InfoEvent, StatusEvent, ConfigSavedEvent, ConfigActivatedEvent, RetriggerDoneEvent,
                           ButtonEvent, EncoderEvent, AnalogEvent, InputShifterEvent, DigInMuxEvent, DebugEvent>;

// nullopt and *why when the message is not something the board sends, or its arguments are
// not what that event has.
std::optional<Event> parse_event(const Message& m, std::string* why);
// kInfo's five arguments -> BoardInfo.
std::optional<BoardInfo> board_info(const InfoEvent& e);

}  // namespace pb::mobiflight
