#pragma once
// How `monitor --sim` and `monitor --share` show a link live: on a terminal the whole view
// redrawn ten times a second (log lines in an area of their own); off one a line a second and
// the whole view once at the end. Runs `loop` until SIGINT, SIGTERM or `duration` seconds.
#include <boost/asio/io_context.hpp>
#include <functional>
#include <optional>
#include <string>

namespace pb::daemon {

struct LiveMonitor {
  std::function<std::string(double t)> frame;  // the whole view at t seconds
  std::function<std::string(double t)> line;   // one line (off a terminal)
  std::function<void()> stop;                  // the link stops (after the last frame)
};

void run_live(boost::asio::io_context& loop, const LiveMonitor& m, std::optional<double> duration);

}  // namespace pb::daemon
