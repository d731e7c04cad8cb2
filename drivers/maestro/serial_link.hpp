#pragma once
// The Maestro's command port (/dev/ttyACM0 in "USB Dual Port" mode, or a UART adapter) in the
// Asio loop: the tty in raw mode, non-blocking, through posix::stream_descriptor. Commands go
// out in the compact protocol, or the Pololu protocol with a device number. Queries (Get Position
// per channel, then Get Errors) are answered with 2 bytes each; the answer must be complete within
// `reply_timeout`, else the query fails (the port stays open). Bytes that arrive with no query
// outstanding are dropped. Read EOF/EIO or a write error means the port vanished: on_lost.
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <memory>

#include "drivers/maestro/link.hpp"
#include "drivers/maestro/protocol.hpp"

namespace pb::maestro {

class SerialLink final : public Link {
 public:
  SerialLink(boost::asio::io_context& loop, std::string port, Framing framing,
             std::chrono::milliseconds reply_timeout = std::chrono::milliseconds(250));
  ~SerialLink() override;

  bool open(std::string& what) override;
  void close() override;
  bool is_open() const override;
  unsigned channel_count() const override { return kMaxChannels; }
  void send(std::span<const Command> commands) override;
  void query(const std::vector<std::uint8_t>& channels, Reply reply) override;

  std::uint64_t dropped() const override;

 private:
  struct State;
  std::shared_ptr<State> state_;  // shared with pending handlers, which check it is alive
};

}  // namespace pb::maestro
