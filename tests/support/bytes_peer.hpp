#pragma once
// For drivers that write a byte protocol to a serial line: the far end of the line (a pty's
// master, a USB gadget's tty), reading what the driver wrote while the test's loop runs, and
// handing it out a message at a time.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <cstdint>
#include <vector>

namespace pb::test {

struct BytesPeer {
  using Bytes = std::vector<std::uint8_t>;

  boost::asio::io_context& loop;
  const int& fd;                     // read at each turn: a test closes and reopens its end
  std::chrono::milliseconds step;    // the loop runs this long between two reads
  std::chrono::milliseconds patience;  // take()'s limit
  Bytes got = {};                    // read, not taken yet

  // Runs the loop and collects the driver's bytes until `n` have come (or the time is up).
  bool read_bytes(std::size_t n, std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (got.size() < n && std::chrono::steady_clock::now() < end) {
      loop.restart();
      loop.run_for(step);
      std::uint8_t buf[256];
      for (ssize_t r; fd >= 0 && (r = ::read(fd, buf, sizeof buf)) > 0;) got.insert(got.end(), buf, buf + r);
    }
    return got.size() >= n;
  }
  bool read_bytes(std::size_t n) { return read_bytes(n, patience); }
  // The next `n` bytes (fewer, and a failure, when they do not come).
  Bytes take(std::size_t n) {
    EXPECT_TRUE(read_bytes(n)) << "got only " << got.size() << " of " << n << " bytes";
    Bytes out(got.begin(), got.begin() + std::min(n, got.size()));
    got.erase(got.begin(), got.begin() + out.size());
    return out;
  }
};

}  // namespace pb::test
