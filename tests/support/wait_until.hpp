#pragma once
// For tests that watch another thread or process (a daemon run as a child, a stand-in's thread):
// poll `done()` every `step` until it holds, or give up after `limit`. The limit is a bound on a
// hang, not a timing check: a test waits for the state it then asserts, never sleeps a fixed
// time and hopes the state is there (a loaded CI machine or a sanitizer build is slower).
// Tests that drive an Asio loop themselves use run_loop_until (run_loop.hpp) instead.
#include <chrono>
#include <functional>
#include <thread>

namespace pb::test {

inline bool wait_until(const std::function<bool()>& done,
                       std::chrono::steady_clock::duration limit = std::chrono::seconds(30),
                       std::chrono::steady_clock::duration step = std::chrono::milliseconds(10)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return done();
    std::this_thread::sleep_for(step);
  }
  return true;
}

}  // namespace pb::test
