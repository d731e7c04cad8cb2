#include "drivers/maestro/protocol.hpp"

#include <cmath>

namespace pb::maestro {

namespace {

void start(std::vector<std::uint8_t>& out, Framing f, std::uint8_t command) {
  if (f.device_number) {
    out.push_back(kPololuStart);
    out.push_back(*f.device_number & 0x7F);
    out.push_back(command & 0x7F);
  } else {
    out.push_back(command);
  }
}

bool channel_value(std::vector<std::uint8_t>& out, Framing f, std::uint8_t command, std::uint8_t channel,
                   std::uint16_t value, std::uint16_t max) {
  if (channel >= kMaxChannels || value > max) return false;
  start(out, f, command);
  out.push_back(channel);
  out.push_back(value & 0x7F);
  out.push_back((value >> 7) & 0x7F);
  return true;
}

}  // namespace

std::optional<std::uint16_t> target_from_us(double us) {
  if (!std::isfinite(us)) return std::nullopt;
  const double q = std::round(us * 4.0);
  if (q < 0 || q > kMaxTarget) return std::nullopt;
  return static_cast<std::uint16_t>(q);
}

bool append_set_target(std::vector<std::uint8_t>& out, Framing f, std::uint8_t channel, std::uint16_t target) {
  return channel_value(out, f, kSetTarget, channel, target, kMaxTarget);
}
bool append_set_speed(std::vector<std::uint8_t>& out, Framing f, std::uint8_t channel, std::uint16_t speed) {
  return channel_value(out, f, kSetSpeed, channel, speed, kMaxSpeed);
}
bool append_set_acceleration(std::vector<std::uint8_t>& out, Framing f, std::uint8_t channel, std::uint16_t accel) {
  return channel_value(out, f, kSetAcceleration, channel, accel, kMaxAcceleration);
}

bool append_set_multiple_targets(std::vector<std::uint8_t>& out, Framing f, std::uint8_t first,
                                 std::span<const std::uint16_t> targets) {
  if (targets.empty() || first + targets.size() > kMaxChannels) return false;
  for (auto t : targets)
    if (t > kMaxTarget) return false;
  start(out, f, kSetMultipleTargets);
  out.push_back(static_cast<std::uint8_t>(targets.size()));
  out.push_back(first);
  for (auto t : targets) {
    out.push_back(t & 0x7F);
    out.push_back((t >> 7) & 0x7F);
  }
  return true;
}

bool append_get_position(std::vector<std::uint8_t>& out, Framing f, std::uint8_t channel) {
  if (channel >= kMaxChannels) return false;
  start(out, f, kGetPosition);
  out.push_back(channel);
  return true;
}

void append_get_errors(std::vector<std::uint8_t>& out, Framing f) { start(out, f, kGetErrors); }
void append_go_home(std::vector<std::uint8_t>& out, Framing f) { start(out, f, kGoHome); }

std::uint16_t reply_value(std::span<const std::uint8_t, 2> b) {
  return static_cast<std::uint16_t>(b[0] | (b[1] << 8));
}

std::vector<std::string> error_names(std::uint16_t errors) {
  // protocol.h: ERROR_SERIAL_SIGNAL 0 ... ERROR_SCRIPT_PROGRAM_COUNTER 8.
  static const char* const kNames[] = {"serial_signal",  "serial_overrun", "serial_buffer_full",
                                       "serial_crc",     "serial_protocol", "serial_timeout",
                                       "script_stack",   "script_call_stack", "script_program_counter"};
  std::vector<std::string> out;
  for (unsigned bit = 0; bit < 16; ++bit)
    if (errors & (1u << bit))
      out.push_back(bit < std::size(kNames) ? kNames[bit] : "bit " + std::to_string(bit));
  return out;
}

std::string describe_errors(std::uint16_t errors) {
  std::string out;
  for (const auto& n : error_names(errors)) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

}  // namespace pb::maestro
