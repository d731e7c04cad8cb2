#pragma once
// How `monitor --sim` and `monitor --share` show a link live: on a terminal the whole view
// redrawn ten times a second (log lines in an area of their own); off one a line a second and
// the whole view once at the end. Runs `loop` until SIGINT, SIGTERM or `duration` seconds.
#include <boost/asio/io_context.hpp>
#include <functional>
#include <optional>
#include <string>

#include "daemon/service/log.hpp"

namespace pb::daemon {

struct LiveMonitor {
  std::function<std::string(double t)> frame;  // the whole view at t seconds
  std::function<std::string(double t)> line;   // one line (off a terminal)
  std::function<void()> stop;                  // the link stops (after the last frame)
};

void run_live(boost::asio::io_context& loop, const LiveMonitor& m, std::optional<double> duration);

// A link's monitor (SimMonitor, ShareMonitor: start(), frame(title, t), line(t), stop()) shown
// live. A link that does not start is logged as "LINK: why" and shown all the same: its view
// says what it is missing.
template <class Monitor>
void run_link_monitor(boost::asio::io_context& loop, Monitor& monitor, const std::string& link,
                      const std::string& title, std::optional<double> duration) {
  if (auto err = monitor.start()) log::error(link + ": " + *err);
  run_live(loop,
           {[&](double t) { return monitor.frame(title, t); }, [&](double t) { return monitor.line(t); },
            [&] { monitor.stop(); }},
           duration);
}

}  // namespace pb::daemon
