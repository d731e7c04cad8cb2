#pragma once
// The channels of a MobiFlight board, named KIND.NAME after the board's devices:
//   inputs   button.N (1 pressed, 0 released), encoder.N (detents, signed, counted from 0),
//            encoder.N.up / encoder.N.down (a 1-then-0 pulse per detent, for an `encoder:
//            { up, down }` input with its steps and acceleration), analog.N (0..1023),
//            inputshifter.N.PIN and diginmux.N.CHANNEL (1 pressed, 0 released)
//   outputs  output.N (0..1: off, PWM, on), servo.N (degrees 0..180), stepper.N (steps),
//            stepper.N.reset / stepper.N.zero (a rise to 1 homes it / makes here 0),
//            segment.N (a number, or text; segment.N.M for module M of a chain, from 0),
//            segment.N.brightness (0..1, 0 = off), lcd.N (text, lines separated by '\n'),
//            lcd.N.L (line L, from 1), outputshifter.N.PIN (0/1)
// Pure: channel names parsed and checked against the panel's `board:` entries, and placed
// on the board's live config (the index each command addresses, the display's size).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/mobiflight/board_config.hpp"
#include "drivers/mobiflight/mobiflight_settings.hpp"

namespace pb::mobiflight {

enum class Role : std::uint8_t { value, up, down, reset, zero, brightness, module, line, pin, text };

struct ChannelSpec {
  DeviceKind kind = DeviceKind::other;
  std::string name;
  Role role = Role::value;
  int sub = 0;  // module, line (0-based), or pin/channel
  bool input = false;
  bool text = false;  // bound as a text output

  std::string channel() const;  // back to "segment.Com1", "lcd.Lcd1.2", ...
  bool operator==(const ChannelSpec&) const = default;
};

enum class Binding : std::uint8_t { input, output, text };

// nullopt and *why (what the board offers) when `channel` is not such a channel.
std::optional<ChannelSpec> parse_channel(std::string_view channel, Binding as, std::string* why);

// With `board:` given: does the entry list have that device (and that module, line, pin)?
// *why names what it has.
bool check_channel(const ChannelSpec& c, const std::vector<BoardEntry>& entries, std::string* why);

// Where the channel lands on the board's live config.
struct Placement {
  int index = 0;    // among the board's devices of its kind
  int digits = 8;   // segment: digits per module (the chip's; `digits:` of the entry if less)
  int modules = 1;  // segment, shifters
  int columns = 0, lines = 0;  // lcd
  int width = 0;    // shifters, mux: pins or channels
};
std::optional<Placement> place(const ChannelSpec& c, const BoardConfig& config,
                               const std::optional<std::vector<BoardEntry>>& entries, std::string* why);

// Every channel a config offers, for `devices --channels` and Driver::channels().
struct OfferedChannel {
  std::string name;
  bool input = false;
  std::string detail;
};
std::vector<OfferedChannel> offered_channels(const BoardConfig& config);

// The config's devices as `board:` entries to paste (pins as the board holds them).
std::string board_entry_yaml(const BoardDevice& d);

}  // namespace pb::mobiflight
