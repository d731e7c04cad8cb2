#include "daemon/commands/monitor/live_loop.hpp"

#include <unistd.h>

#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cstdio>

#include "daemon/console/terminal/screen_log.hpp"

namespace pb::daemon {

void run_live(boost::asio::io_context& loop, const LiveMonitor& m, std::optional<double> duration) {
  const bool tty = isatty(STDOUT_FILENO) != 0;
  ScreenLog screen_log(tty && ScreenLog::wanted_for_stdout());
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  auto draw = [&] {
    if (tty) std::fputs("\x1b[H\x1b[J", stdout);
    std::fputs((m.frame(now()) + screen_log.render()).c_str(), stdout);
    std::fflush(stdout);
  };
  boost::asio::steady_timer view(loop), stop(loop);
  boost::asio::signal_set signals(loop, SIGINT, SIGTERM);
  auto finish = [&] {
    view.cancel();
    signals.cancel();
    draw();  // what the link shows now, before stopping it clears it
    m.stop();
    loop.stop();
  };
  signals.async_wait([&](const boost::system::error_code& ec, int) {
    if (!ec) finish();
  });
  if (duration) {
    stop.expires_after(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(*duration)));
    stop.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) finish();
    });
  }
  std::function<void()> tick = [&] {
    if (tty) {
      draw();
    } else {
      std::fputs(m.line(now()).c_str(), stdout);
      std::fflush(stdout);
    }
    view.expires_after(tty ? std::chrono::milliseconds(100) : std::chrono::seconds(1));
    view.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) tick();
    });
  };
  tick();
  loop.run();
}

}  // namespace pb::daemon
