#pragma once
// The driver contract. A driver owns one device and speaks only in channels and values.
//
// Lifecycle (all calls on the loop thread):
//   1. constructed from its family's typed config (validated before anything opens);
//   2. bind_input()/bind_output() for every channel the panel uses (unknown channel: error text
//      that names the device, the channel and what would be valid);
//   3. start(loop, events): open the device, join the loop; never throws through the loop:
//      failures become state() == offline plus a reason, and the driver reconnects by itself
//      with backoff;
//   4. write() any number of times: writes are coalesced per device (the latest value per
//      channel wins). flush() ends a change set: the daemon calls it once per loop turn in
//      which it wrote to the device, after the last write(); the driver then sends what changed
//      with as few transfers as the device allows (one CAN frame per frame id, one HID output
//      report, one register block), never part of a change set on its own. A driver whose
//      device is offline keeps the latest value per channel and sends it when the device is
//      back (never an older one);
//   5. stop(): the daemon has already written park values; the driver flushes them and closes.
// release(channel) asks an output to stop driving (servo pulse off, stepper coils off) where it
// is; the next write() drives it again. The daemon calls it after a park value was written to
// an output whose panel entry says `off_when_parked: true`.
// Text outputs (a MobiFlight board's 7-segment modules and LCDs; a sim device records them):
// bind_text_output() and write_text(), ids of their own; the latest text per channel wins.
// hand_over() replaces stop() on a reload: a driver may leave its device open for the next
// runtime's driver of the same device (a board that resets whenever its port is opened).
// Samples and state changes are delivered to DriverEvents on the loop thread.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace boost::asio {
class io_context;
}

namespace pb::drivers {

using Clock = std::chrono::steady_clock;
using ChannelId = std::uint32_t;

enum class DeviceState : std::uint8_t { offline, online, degraded };
const char* to_string(DeviceState s);

enum class Direction : std::uint8_t { input, output };

// A channel a device offers, for `devices`, `monitor` and error messages.
struct ChannelInfo {
  std::string name;       // e.g. "axis.X", "button.7", "servo.0", "hr.100"
  Direction direction = Direction::input;
  std::string detail;     // free text: range, type, units
};

struct Counters {
  std::uint64_t samples_in = 0;
  std::uint64_t writes_out = 0;
  std::uint64_t errors = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t dropped = 0;  // malformed or foreign input that was discarded
};

class DriverEvents {
 public:
  virtual ~DriverEvents() = default;
  // A new value of a bound input channel. `t` is when the device produced it.
  virtual void on_sample(ChannelId channel, double value, Clock::time_point t) = 0;
  // A bound input channel has no fresh value (device timeout, signal timeout).
  virtual void on_stale(ChannelId /*channel*/) {}
  virtual void on_state(DeviceState state, std::string_view reason) = 0;
};

// What a driver must remember across a reload of its panel (a reload recreates every driver):
// a stepper's position, so a needle is not homed again. Keys are the driver's own ("device/
// channel"); the daemon keeps one DriverMemory for the life of the process (not across a
// restart: after one, the position is unknown and homing is right).
class DriverMemory {
 public:
  void put(const std::string& key, double value);
  std::optional<double> get(const std::string& key) const;
  void forget(const std::string& key);

 private:
  std::map<std::string, double> values_;
};

// Either a bound channel id or the reason it could not be bound.
using BindResult = std::variant<ChannelId, std::string>;

class Driver {
 public:
  virtual ~Driver() = default;
  Driver() = default;
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  virtual BindResult bind_input(std::string_view channel) = 0;
  virtual BindResult bind_output(std::string_view channel) = 0;
  virtual void start(boost::asio::io_context& loop, DriverEvents& events) = 0;
  virtual void write(ChannelId channel, double value) = 0;
  virtual void flush() {}
  virtual void release(ChannelId /*channel*/) {}
  virtual void stop() = 0;
  virtual BindResult bind_text_output(std::string_view channel) {
    return "has no text channel '" + std::string(channel) +
           "' (text goes to a mobiflight board's segment.NAME or lcd.NAME, or to a sim device)";
  }
  virtual void write_text(ChannelId /*channel*/, std::string_view /*text*/) {}
  virtual void hand_over() { stop(); }

  virtual DeviceState state() const = 0;
  virtual Counters counters() const = 0;
  virtual std::vector<ChannelInfo> channels() const = 0;
};

}  // namespace pb::drivers
