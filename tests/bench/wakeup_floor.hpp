#pragma once
// The machine's floor for a loop that wakes `hz` times a second and does nothing else: a bare
// Asio timer, re-armed at a fixed period, on its own thread; its CPU (CLOCK_THREAD_CPUTIME_ID)
// as % of one core. In a VM a wake-up alone costs tens of microseconds (the timer interrupt,
// epoll_wait, timerfd_settime), so a budget of CPU for a loop with a budget of wake-ups is
// bounded below by this, measured in the same run as what it is compared with.
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <functional>
#include <thread>

#include "thread_cpu.hpp"

inline double wakeup_floor_percent(int hz, double seconds) {
  boost::asio::io_context io;
  boost::asio::steady_timer timer(io);
  const auto period = std::chrono::nanoseconds(1'000'000'000 / hz);
  const int wakeups = static_cast<int>(hz * seconds);
  int n = 0;
  auto next = std::chrono::steady_clock::now();
  std::function<void()> arm = [&] {
    next += period;
    timer.expires_at(next);
    timer.async_wait([&](const boost::system::error_code& ec) {
      if (!ec && ++n < wakeups) arm();
    });
  };
  double cpu = 0, wall = 1;
  std::thread loop([&] {
    const double c0 = thread_cpu_seconds(pthread_self());
    const auto w0 = std::chrono::steady_clock::now();
    arm();
    io.run();
    cpu = thread_cpu_seconds(pthread_self()) - c0;
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  });
  loop.join();
  return 100.0 * cpu / wall;
}
