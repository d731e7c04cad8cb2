#pragma once
// What the Maestro driver needs from a transport: the serial command port (SerialLink) or the
// native USB interface (UsbLink). Both run on the loop thread; callbacks arrive there too.
//
// Lifecycle: open() -> send()/query() any number of times -> close() (also after a loss).
// A link that finds its device gone calls `on_lost` once, closes itself and expects open() again.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace pb::maestro {

struct Command {
  // targets: Set Multiple Targets, `targets` for channel, channel + 1, ... (serial, Mini only).
  enum class Kind : std::uint8_t { target, speed, acceleration, targets };
  Kind kind = Kind::target;
  std::uint8_t channel = 0;
  std::uint16_t value = 0;
  std::vector<std::uint16_t> targets;
  bool operator==(const Command&) const = default;
};

struct PollResult {
  std::uint16_t errors = 0;
  std::vector<std::uint16_t> positions;  // quarter-us, one per requested channel, same order
};

class Link {
 public:
  using Lost = std::function<void(const std::string& reason)>;
  // nullopt plus the problem (no reply in time, short answer): the device is there but did not
  // answer; a lost device is reported through on_lost instead.
  using Reply = std::function<void(std::optional<PollResult>, const std::string& problem)>;

  virtual ~Link() = default;
  // Opens the device. false and `why` (naming the port or what USB devices were found) on failure;
  // true and `what` describing the device opened ("/dev/ttyACM0", "Micro Maestro 6 serial 0001").
  virtual bool open(std::string& what) = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  // Channels the opened device has (24 when it cannot tell: the serial port).
  virtual unsigned channel_count() const = 0;
  // Sends the commands, in order, as one write (serial) or one control transfer each (USB).
  virtual void send(std::span<const Command> commands) = 0;
  // Reads the positions of `channels` and the error register; one query at a time.
  virtual void query(const std::vector<std::uint8_t>& channels, Reply reply) = 0;
  // Bytes or answers that belonged to no query (counted into the driver's `dropped`).
  virtual std::uint64_t dropped() const { return 0; }

  Lost on_lost;
};

}  // namespace pb::maestro
