#include "drivers/maestro/serial_link.hpp"
#include "core/diag/plural.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cerrno>
#include <cstring>
#include <optional>

namespace pb::maestro {

namespace asio = boost::asio;

struct SerialLink::State : std::enable_shared_from_this<State> {
  asio::io_context& loop;
  std::string port;
  Framing framing;
  std::chrono::milliseconds reply_timeout;
  std::optional<asio::posix::stream_descriptor> stream;
  asio::steady_timer reply_timer;
  std::vector<std::uint8_t> outbox;  // bytes the tty did not take yet
  bool write_waiting = false;
  // The query in flight.
  std::optional<Reply> reply;
  std::vector<std::uint8_t> answer;
  std::size_t expected = 0;
  std::uint64_t dropped = 0;
  Lost* on_lost = nullptr;

  State(asio::io_context& l, std::string p, Framing f, std::chrono::milliseconds t)
      : loop(l), port(std::move(p)), framing(f), reply_timeout(t), reply_timer(l) {}

  bool open(std::string& what) {
    const int fd = ::open(port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      what = "port " + port + ": " + std::strerror(errno);
      return false;
    }
    termios t{};
    if (::tcgetattr(fd, &t) != 0) {
      what = "port " + port + " is not a serial port: " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    // Raw bytes both ways: no echo, no line editing, no CR/LF translation, no flow control.
    ::cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    // VMIN 1: with O_NONBLOCK an empty tty then reads EAGAIN, and 0 only means hangup (with VMIN 0
    // an empty read would return 0 as well, indistinguishable from a vanished device).
    t.c_cc[VMIN] = 1;
    t.c_cc[VTIME] = 0;
    // The Maestro's USB command port ignores the baud rate; a UART adapter needs one: 115200 is
    // within what the Maestro detects (0xAA baud detection or a fixed rate set in its settings).
    ::cfsetispeed(&t, B115200);
    ::cfsetospeed(&t, B115200);
    if (::tcsetattr(fd, TCSANOW, &t) != 0) {
      what = "port " + port + ": cannot set raw mode: " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    ::tcflush(fd, TCIOFLUSH);
    stream.emplace(loop, fd);
    outbox.clear();
    arm_read();
    what = "port " + port;
    return true;
  }

  void close() {
    boost::system::error_code ignored;
    reply_timer.cancel();
    if (stream) stream->close(ignored);
    stream.reset();
    outbox.clear();
    write_waiting = false;
    reply.reset();
    answer.clear();
  }

  void lost(const std::string& why) {
    close();
    if (on_lost && *on_lost) (*on_lost)("port " + port + ": " + why);
  }

  void append(const Command& c) {
    switch (c.kind) {
      case Command::Kind::target: append_set_target(outbox, framing, c.channel, c.value); break;
      case Command::Kind::speed: append_set_speed(outbox, framing, c.channel, c.value); break;
      case Command::Kind::acceleration: append_set_acceleration(outbox, framing, c.channel, c.value); break;
      case Command::Kind::targets: append_set_multiple_targets(outbox, framing, c.channel, c.targets); break;
    }
  }

  // Writes as much of the outbox as the tty takes; waits for writability for the rest.
  void drain() {
    if (!stream || write_waiting) return;
    while (!outbox.empty()) {
      const ssize_t n = ::write(stream->native_handle(), outbox.data(), outbox.size());
      if (n > 0) {
        outbox.erase(outbox.begin(), outbox.begin() + n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        write_waiting = true;
        stream->async_wait(asio::posix::descriptor_base::wait_write,
                           [w = weak_from_this()](const boost::system::error_code& ec) {
                             auto self = w.lock();
                             if (!self || ec == asio::error::operation_aborted || !self->stream) return;
                             self->write_waiting = false;
                             if (ec) return self->lost("wait: " + ec.message());
                             self->drain();
                           });
        return;
      }
      return lost(std::string("write: ") + (n < 0 ? std::strerror(errno) : "nothing written"));
    }
  }

  void arm_read() {
    stream->async_wait(asio::posix::descriptor_base::wait_read, [w = weak_from_this()](const boost::system::error_code& ec) {
      auto self = w.lock();
      if (!self || ec == asio::error::operation_aborted || !self->stream) return;
      if (ec) return self->lost("wait: " + ec.message());
      self->on_readable();
    });
  }

  void on_readable() {
    std::uint8_t buf[256];
    for (;;) {
      const ssize_t n = ::read(stream->native_handle(), buf, sizeof buf);
      if (n > 0) {
        take(buf, static_cast<std::size_t>(n));
        if (!stream) return;
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      // 0: hung up (the USB device went away); EIO: the same on some ttys, or a pty's master closed.
      return lost(n == 0 ? "hung up (device gone)" : std::string("read: ") + std::strerror(errno));
    }
    arm_read();
  }

  void take(const std::uint8_t* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!reply) {
        ++dropped;
        continue;
      }
      answer.push_back(p[i]);
      if (answer.size() == expected) finish();
    }
  }

  void finish() {
    reply_timer.cancel();
    PollResult r;
    const std::size_t count = expected / 2;
    for (std::size_t i = 0; i + 1 < count; ++i)
      r.positions.push_back(reply_value(std::span<const std::uint8_t, 2>(answer.data() + 2 * i, 2)));
    r.errors = reply_value(std::span<const std::uint8_t, 2>(answer.data() + 2 * (count - 1), 2));
    auto cb = std::move(*reply);
    reply.reset();
    answer.clear();
    cb(r, "");
  }

  void query(const std::vector<std::uint8_t>& channels, Reply cb) {
    if (!stream) return cb(std::nullopt, "port " + port + " is not open");
    if (reply) return cb(std::nullopt, "a query is still outstanding");
    // Bytes of an earlier answer that came too late must not be taken for this one.
    ::tcflush(stream->native_handle(), TCIFLUSH);
    for (auto c : channels) append_get_position(outbox, framing, c);
    append_get_errors(outbox, framing);
    reply = std::move(cb);
    answer.clear();
    expected = 2 * (channels.size() + 1);
    reply_timer.expires_after(reply_timeout);
    reply_timer.async_wait([w = weak_from_this()](const boost::system::error_code& ec) {
      auto self = w.lock();
      if (!self || ec || !self->reply) return;
      auto cb = std::move(*self->reply);
      const auto got = self->answer.size();
      self->reply.reset();
      self->answer.clear();
      cb(std::nullopt, "port " + self->port + ": no complete answer to Get Position/Get Errors within " +
                           std::to_string(self->reply_timeout.count()) + " ms (got " + std::to_string(got) + " of " +
                           count_of(self->expected, "byte") + ")");
    });
    drain();
  }
};

SerialLink::SerialLink(asio::io_context& loop, std::string port, Framing framing, std::chrono::milliseconds reply_timeout)
    : state_(std::make_shared<State>(loop, std::move(port), framing, reply_timeout)) {
  state_->on_lost = &on_lost;
}

SerialLink::~SerialLink() {
  state_->on_lost = nullptr;
  state_->close();
}

bool SerialLink::open(std::string& what) { return state_->open(what); }
void SerialLink::close() { state_->close(); }
bool SerialLink::is_open() const { return state_->stream.has_value(); }
std::uint64_t SerialLink::dropped() const { return state_->dropped; }

void SerialLink::send(std::span<const Command> commands) {
  for (const auto& c : commands) state_->append(c);
  state_->drain();
}

void SerialLink::query(const std::vector<std::uint8_t>& channels, Reply reply) { state_->query(channels, std::move(reply)); }

}  // namespace pb::maestro
