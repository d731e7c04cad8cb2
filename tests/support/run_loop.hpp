#pragma once
// For tests that drive an Asio loop themselves: run it in slices of `step` until `done()` holds,
// or give up after `limit` (a broken driver or kernel fails the test instead of hanging it).
#include <boost/asio/io_context.hpp>
#include <chrono>
#include <functional>

namespace pb::test {

inline bool run_loop_until(boost::asio::io_context& loop, const std::function<bool()>& done,
                           std::chrono::steady_clock::duration limit, std::chrono::steady_clock::duration step) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    loop.restart();  // run_for() leaves the loop stopped once it ran out of work
    loop.run_for(step);
  }
  return true;
}

}  // namespace pb::test
