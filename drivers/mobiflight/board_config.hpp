#pragma once
// A MobiFlight board's config: the text the firmware keeps in EEPROM, one `TYPE.FIELD...NAME:`
// entry per device, in the order that gives each device its index (firmware/src/Config.cpp
// readConfigFromMemory() is the reference). The entries, by the firmware's type ids:
//   1  button            1.PIN.NAME:
//   2  encoder (1 det.)  2.PIN1.PIN2.NAME:                 (old form, still read)
//   3  output            3.PIN.NAME:
//   4  7-segment (old)   4.DATA.CS.CLK.BRIGHTNESS.MODULES.NAME:
//   5  stepper (old)     5.PIN1.PIN2.PIN3.PIN4.NAME:
//   6  servo             6.PIN.NAME:
//   7  LCD (I2C)         7.ADDRESS.COLUMNS.LINES.NAME:
//   8  encoder           8.PIN1.PIN2.TYPE.NAME:            TYPE 0..4 (detents per cycle)
//   9  stepper (old)     9.PIN1.PIN2.PIN3.PIN4.HOME.NAME:
//   10 output shifter    10.LATCH.CLOCK.DATA.MODULES.NAME:
//   11 analog (pull-up)  11.PIN.SENSITIVITY.NAME:
//   12 input shifter     12.LATCH.CLOCK.DATA.MODULES.NAME:
//   13 mux driver        13.SEL0.SEL1.SEL2.SEL3.NAME:      (read past by 3.1.1)
//   14 digital in mux    14.DATA.SEL0.SEL1.SEL2.SEL3.REGISTERS.NAME:   REGISTERS 1 (8) or 2 (16 channels)
//   15 stepper           15.PIN1.PIN2.PIN3.PIN4.HOME.MODE.BACKLASH.DEACTIVATE[.PROFILE].NAME:
//   16 7-segment         16.CHIP.DATA.CS.CLK.BRIGHTNESS.MODULES.NAME:  CHIP 0 MAX72xx, 253/254 TM1637
//   17 custom device     17.TYPE.PINS.CONFIG.NAME:         (text fields; kept as they are)
//   18 analog            18.PIN.SENSITIVITY.NAME:
// Numbers are 0..255 (the firmware reads at most three digits). Other types are kept as text.
// Pure: parse, build, compare, split into kSetConfig chunks.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pb::mobiflight {

enum DeviceType : int {
  kTypeButton = 1,
  kTypeEncoderSingleDetent = 2,
  kTypeOutput = 3,
  kTypeLedSegmentDeprecated = 4,
  kTypeStepperDeprecated1 = 5,
  kTypeServo = 6,
  kTypeLcdDisplayI2C = 7,
  kTypeEncoder = 8,
  kTypeStepperDeprecated2 = 9,
  kTypeOutputShifter = 10,
  kTypeAnalogInputDeprecated = 11,
  kTypeInputShifter = 12,
  kTypeMuxDriver = 13,
  kTypeDigInMux = 14,
  kTypeStepper = 15,
  kTypeLedSegmentMulti = 16,
  kTypeCustomDevice = 17,
  kTypeAnalogInput = 18,
};

// The channel kind a device type belongs to (devices of one kind share an index sequence on
// the board: a segment of type 4 and one of type 16 are modules 0 and 1).
enum class DeviceKind : std::uint8_t {
  button, encoder, analog, output, servo, stepper, segment, lcd, outputshifter, inputshifter, diginmux, other
};
const char* to_string(DeviceKind k);  // "button", "encoder", ... ("other" for the rest)
DeviceKind kind_of(int type);

struct BoardDevice {
  int type = 0;
  std::vector<std::string> fields;  // between the type and the name (numbers, or a custom device's text)
  std::string name;

  DeviceKind kind() const { return kind_of(type); }
  // Field i as a number (nullopt when it is not one).
  std::optional<int> number(std::size_t i) const;
  // The entry as the board keeps it: "TYPE.FIELD...NAME:".
  std::string text() const;
  // The same device (a stepper's profile id, which the firmware does not use, is ignored).
  bool same_as(const BoardDevice& o) const;
};

struct BoardConfig {
  std::vector<BoardDevice> devices;

  std::string text() const;
  bool same_as(const BoardConfig& o) const;
  // The device of `kind` named `name`, and its index among the devices of its kind.
  struct Found {
    const BoardDevice* device = nullptr;
    int index = 0;
  };
  std::optional<Found> find(DeviceKind kind, std::string_view name) const;
  // "button Btn1, encoder Enc1, ..." for messages and `devices`.
  std::string summary() const;
};

// nullopt and *why (naming the entry) when the text is not a config the firmware would read.
std::optional<BoardConfig> parse_board_config(std::string_view text, std::string* why);

// Splits the text into kSetConfig chunks of whole entries of at most `max_chunk` characters
// (an entry longer than that is its own chunk; the caller checked the entries' length).
std::vector<std::string> config_chunks(const BoardConfig& c, std::size_t max_chunk);

// Whether `name` can be a device name on the board: 1..32 printable ASCII characters without
// '.', ':', ',', ';', '/' and '|' (the config's and CmdMessenger's separators). *why otherwise.
bool valid_device_name(std::string_view name, std::string* why);

// The board type kInfo reports ("MobiFlight Mega", "MobiFlight Uno", ...) -> the digital pin
// number of analog pin An (A0 = 54 on a Mega, 14 on an Uno or Nano, 18 on a Pro Micro, 26 on
// a Pico); nullopt for other boards or pins beyond the board's.
std::optional<int> analog_pin(std::string_view board_type, int n);
// The config's size limit on that board type (MEMLEN_CONFIG), nullopt when unknown.
std::optional<std::size_t> config_capacity(std::string_view board_type);

}  // namespace pb::mobiflight
