#pragma once
// The Maestro's serial command set, as bytes (pure: no I/O). Source: Pololu's protocol.h
// (github.com/pololu/pololu-usb-sdk, Maestro/protocol.h, enum uscCommand) and the Maestro
// user's guide section "Command Protocols" (pololu.com/docs/0J40/5.c).
//
// Compact protocol: the command byte (bit 7 set) then 7-bit data bytes, e.g. Set Target
// `0x84, channel, target & 0x7F, (target >> 7) & 0x7F`. Pololu protocol: `0xAA, device number`
// then the same command with bit 7 cleared (0x84 -> 0x04) and the same data; several devices
// can then share one serial line. Get Position and Get Errors answer with 2 bytes, low first.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace pb::maestro {

// protocol.h enum uscCommand.
inline constexpr std::uint8_t kSetTarget = 0x84;        // 3 data bytes
inline constexpr std::uint8_t kSetSpeed = 0x87;         // 3 data bytes
inline constexpr std::uint8_t kSetAcceleration = 0x89;  // 3 data bytes
// Set Multiple Targets: count, first channel, then 2 bytes per target. Mini Maestro 12, 18 and
// 24 only (the user's guide, "Command Protocols"); a Micro Maestro takes one Set Target each.
inline constexpr std::uint8_t kSetMultipleTargets = 0x9F;
inline constexpr std::uint8_t kGetPosition = 0x90;      // 1 data byte (channel), replies 2 bytes
inline constexpr std::uint8_t kGetErrors = 0xA1;        // no data, replies 2 bytes (and clears them)
inline constexpr std::uint8_t kGoHome = 0xA2;           // no data
inline constexpr std::uint8_t kPololuStart = 0xAA;

// Targets are quarter-microseconds in 14 bits; 0 means "no pulses" (the channel is off).
inline constexpr std::uint16_t kMaxTarget = 16383;
// Speed is (0.25 us)/(10 ms) and acceleration (0.25 us)/(10 ms)/(80 ms); 0 means unlimited.
// Speed travels in 14 bits; acceleration is a byte on the device (Usc_protocol.cs ServoStatus).
inline constexpr std::uint16_t kMaxSpeed = 16383;
inline constexpr std::uint16_t kMaxAcceleration = 255;
inline constexpr unsigned kMaxChannels = 24;  // the Mini Maestro 24
inline constexpr std::uint8_t kMaxDeviceNumber = 127;

// Which framing: compact, or Pololu with a device number.
struct Framing {
  std::optional<std::uint8_t> device_number;  // set: Pololu protocol
};

// A pulse width in microseconds as a target (quarter-us), or nullopt when outside 0..kMaxTarget
// (NaN included). 1500 us -> 6000.
std::optional<std::uint16_t> target_from_us(double us);

// Appends one command to `out`. Values must be in range (checked: false and nothing appended
// when channel >= kMaxChannels or the value is too big for the command).
bool append_set_target(std::vector<std::uint8_t>& out, Framing f, std::uint8_t channel, std::uint16_t target);
bool append_set_speed(std::vector<std::uint8_t>& out, Framing f, std::uint8_t channel, std::uint16_t speed);
bool append_set_acceleration(std::vector<std::uint8_t>& out, Framing f, std::uint8_t channel, std::uint16_t accel);
// Targets for channels first, first + 1, ...: one command. False (nothing appended) when empty,
// past the last channel, or a target is out of range.
bool append_set_multiple_targets(std::vector<std::uint8_t>& out, Framing f, std::uint8_t first,
                                 std::span<const std::uint16_t> targets);
bool append_get_position(std::vector<std::uint8_t>& out, Framing f, std::uint8_t channel);
void append_get_errors(std::vector<std::uint8_t>& out, Framing f);
void append_go_home(std::vector<std::uint8_t>& out, Framing f);

// A 2-byte reply (low byte first) as its value.
std::uint16_t reply_value(std::span<const std::uint8_t, 2> bytes);

// The error register's bits (protocol.h ERROR_*; bit 0 .. 8), e.g. "serial_timeout".
// Unnamed bits read "bit 12".
std::vector<std::string> error_names(std::uint16_t errors);
// "serial_timeout, script_stack" or "none".
std::string describe_errors(std::uint16_t errors);

}  // namespace pb::maestro
